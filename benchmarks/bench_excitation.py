"""Benchmark of the excitation model's per-step and array evaluation.

Baselines measured in the same process: building an ExcitationSample from constants
(the floor of any per-step exchange) and a numpy-sin array evaluation.
"""
import math
import time

import numpy as np
from tribosim.config import load_yaml

from tribo_common.excitation.excitation_model import Excitation
from tribo_common.excitation_exchange import ExcitationSample
from tribo_common.excitation.tabulated import ExcitationTable


def per_call(fn, n):
    best = math.inf
    for _ in range(5):
        t0 = time.perf_counter()
        fn(n)
        best = min(best, time.perf_counter() - t0)
    return best / n


def main():
    raw = load_yaml()
    exc = Excitation.from_config(raw)
    dt = 5e-6
    n = 200_000

    def floor(n):
        for i in range(n):
            ExcitationSample(i, i * dt, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)

    def analytic(n):
        s = exc.sample
        for i in range(n):
            s(i, i * dt)

    t_rev = 2 * math.pi / exc.speed
    tt = np.arange(1025) * t_rev / 1024
    series = exc.evaluate(tt)
    table = ExcitationTable(tt, series.force_y, series.force_z, series.torque_x, periodic=True)
    tab = Excitation.tabulated(table, exc.speed)

    def tabulated(n):
        s = tab.sample
        for i in range(n):
            s(i, i * dt)

    base = per_call(floor, n)
    a = per_call(analytic, n)
    b = per_call(tabulated, n)
    print(f"ExcitationSample construction (floor): {base * 1e6:.3f} us/step")
    print(f"Excitation.sample analytic:            {a * 1e6:.3f} us/step  ({a / base:.2f}x floor,"
          f" {1 / a:,.0f} steps/s)")
    print(f"Excitation.sample tabulated (1025 rows): {b * 1e6:.3f} us/step  ({b / base:.2f}x floor,"
          f" {1 / b:,.0f} steps/s)")

    t = np.arange(40_000) * dt  # 0.2 s at 5 us
    def ev(_):
        exc.evaluate(t)
    def ev_np(_):
        ang = exc.speed * t
        tq = 41.25 * (1 + 0.05 * np.sin(24 * ang))
        ft = tq / 0.034 * (1 + 0.1 * np.sin(17 * ang))
        return tq, ft, ft * 0.364
    e = per_call(ev, 1)
    e0 = per_call(ev_np, 1)
    print(f"Excitation.evaluate, 40,000 times:     {e * 1e3:.2f} ms  "
          f"(numpy-sin formula baseline {e0 * 1e3:.2f} ms, ratio {e / e0:.1f}x)")


if __name__ == "__main__":
    main()
