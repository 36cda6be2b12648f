"""What the bearing response's messages cost one exchange in Python, with and without
the per-roller states (ros_protocol.md 14.13).

The preset's real answer (2 bearings x 17 rollers, lubricated) goes the way it goes in
a run, in this process and without a transport:

- bearing side: ``forces_to_msg`` into the reused response, then ``serialize_message``
  (what rclpy's ``send_response`` does with it);
- master side: ``deserialize_message`` of those bytes into a new
  ``ComputeBearingForces.Response`` (what rclpy's client does when it takes the answer),
  then ``forces_from_msg``.

The baseline is the same answer without roller states, in the same process (what
9 of 10 lockstep exchanges carry at ``roller_decimation`` 10, and none of the steps
between exchanges). Printed: us per exchange for each side and both, the roller states'
extra cost and its ratio to the baseline. Best of 9 rounds of 2,000 calls each, so scheduling
noise shows as a slower round, not a slower figure; the rounds of every step and answer
are interleaved.

    .venv/bin/python benchmarks/bench_messages.py [--rounds N] [--n N]

The script uses only the conversions' public functions, so it also measures a checkout
of the nested layout (one RollerStates per bearing) for an A/B.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _answers():
    """(with roller states, without) of the preset at 12,500 rpm, a loaded state."""
    import numpy as np

    from tribo_bearing_node.bearing import BearingModel
    from tribo_bearing_node.parameters import BearingParameters
    from tribo_common.bearing_exchange import BearingKinematicsSample
    from tribosim.config import load_config

    cfg = load_config(ROOT / "config" / "paper.yaml")
    model = BearingModel(BearingParameters.from_config(cfg.raw), model="lubricated")
    omega = np.full(2, 12500 * 2 * np.pi / 60)
    kin = BearingKinematicsSample(7, 7e-6, np.array([1e-6, 2e-6]), np.array([-1e-6, 3e-6]),
                                  np.zeros(2), np.zeros(2), omega, np.zeros(2))
    return model.compute(kin, want_rollers=True), model.compute(kin)


def _time(fn, n: int) -> float:
    """Mean time of ``fn()`` over ``n`` calls, us."""
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n * 1e6


def _steps(sample):
    """The four steps of the response's way for one answer (module docstring)."""
    from rclpy.serialization import deserialize_message, serialize_message
    from tribo_interfaces.srv import ComputeBearingForces

    from tribo_common.ros.conversions import forces_from_msg, forces_to_msg

    response = ComputeBearingForces.Response()
    forces_to_msg(sample, msg=response.forces)
    data = serialize_message(response)
    taken = deserialize_message(data, ComputeBearingForces.Response)
    return len(data), {
        "forces_to_msg": lambda: forces_to_msg(sample, msg=response.forces),
        "serialize": lambda: serialize_message(response),
        "deserialize": lambda: deserialize_message(data, ComputeBearingForces.Response),
        "forces_from_msg": lambda: forces_from_msg(taken.forces),
    }


def measure(samples: dict, rounds: int, n: int) -> dict[str, dict[str, float]]:
    """us per exchange of each step, per answer of ``samples``: the best of ``rounds``
    rounds, the rounds of every step and answer interleaved (a slow spell of the
    machine then costs each of them a round, not one of them its figure)."""
    steps = {}
    out = {}
    for name, sample in samples.items():
        size, steps[name] = _steps(sample)
        out[name] = {"bytes": float(size)}
        for fn in steps[name].values():
            _time(fn, min(n, 200))                      # warm-up
    for _ in range(rounds):
        for name, fns in steps.items():
            for key, fn in fns.items():
                t = _time(fn, n)
                out[name][key] = min(out[name].get(key, float("inf")), t)
    for o in out.values():
        o["bearing"] = o["forces_to_msg"] + o["serialize"]
        o["master"] = o["deserialize"] + o["forces_from_msg"]
        o["total"] = o["bearing"] + o["master"]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--n", type=int, default=2000, help="calls per round")
    a = ap.parse_args(argv)
    with_rollers, without = _answers()
    got = measure({"without": without, "with": with_rollers}, a.rounds, a.n)
    base, full = got["without"], got["with"]
    print(f"response of the preset (2 bearings x {len(with_rollers.rollers[0].angle)} rollers), "
          f"us per exchange, best of {a.rounds} x {a.n}:")
    print(f"{'':24s}{'without rollers':>18s}{'with rollers':>15s}{'roller part':>14s}")
    for key in ("forces_to_msg", "serialize", "deserialize", "forces_from_msg", "bearing",
                "master", "total", "bytes"):
        unit = "" if key == "bytes" else " us"
        print(f"  {key:22s}{base[key]:15.1f}{unit:3s}{full[key]:12.1f}{unit:3s}"
              f"{full[key] - base[key]:11.1f}{unit:3s}")
    print(f"roller states: {full['total'] - base['total']:.1f} us more per exchange "
          f"({(full['total'] - base['total']) / base['total']:.2f} of the answer without them; "
          f"bearing {full['bearing'] - base['bearing']:.1f} us, master "
          f"{full['master'] - base['master']:.1f} us)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
