"""One co-simulation run of the shaft with bearing and excitation providers.

:class:`CoSimDriver` holds what both transports share: the shaft model (full or
Craig-Bampton), the integrator, the initial state, the per-step loop and the
time-history buffers. The in-process co-simulation (``tribosim.cosim``,
``tribosim.composition``) drives it with the bearing model and the excitation model
directly -- through the providers (:meth:`CoSimDriver.run`) or the fused numba loop
(``tribosim.composition.fused_loop``), bit-identical -- and the ROS shaft node drives
:meth:`CoSimDriver.run` with ROS-backed providers. The local models the driver needs
(a bearing model for the static solve and the exchange's contact rule, the configured
excitation for the mean load and the steps between exchanges) are given to it by
whoever composes the run; nothing here imports another node package, nor ROS (the
roller-states message is built by ``tribo_common.ros.conversions.roller_states_message``
on the ROS side).

Per step n -> n+1 (t = (n+1) h):
  1. excitation = excitation_provider.sample(n+1, t);
  2. kin = integrator.begin_step()             (Newmark predictor at the seats);
  3. on an exchange step (every ``simulation.exchange_every`` = K steps, or early by
     the adaptive rule, ``.exchange``): forces = bearing_provider.compute(kin,
     want_rollers on roller-output exchanges); otherwise the bearing's tangent
     model about the last exchange, F0 - K0 (q - q0) - C0 (v - v0);
  4. integrator.finish_step(excitation, forces) (Woodbury solve, update) -- in the
     Newton mode 3-4 repeat until converged;
  5. record; after_step(n+1, t, forces).

Initial state (``integrator.initial_state``): ``static`` -- the static equilibrium
under the weight and the mean excitation (mean over one shaft revolution), solved
with the local bearing model given to the driver (or the provider passed as
``static_bearings``), at shaft angle 0; ``rest`` -- undeformed. Then one evaluation of the
run's bearing provider at the initial state (step 0) gives a consistent initial
acceleration.
"""
from __future__ import annotations

import dataclasses
import time as _time
from collections import deque
from pathlib import Path
from typing import Any, Callable

import numpy as np
from tqdm import tqdm

from tribo_common.bearing_exchange import (BearingForceProvider, BearingForcesSample, RollerTable,
                                           result, submit)
from tribo_common.roller_set import RS_TRIG, RS_Z, roller_set as roller_set_vector
from tribo_common.simulation import SimulationParameters

from .assembly import ShaftModel
from .condensation import craig_bampton
from .exchange import (ExchangeState, ExchangeTangents, kernel_contact_force_store_all,
                       kernel_exchange_due, kernel_exchange_store, kernel_extrapolate)
from .extrapolated_steps import run_extrapolated
from .history import ARRAY_NAMES, I_OUT_DEC, I_ROW, N_INTS, HistoryBuffers, kernel_record
from .history_file import save_history
from .kernel_binding import BoundKernel
from .integrator import ShaftIntegrator, step_count
from .step_kernels import W_EQ, W_EV, S_ITER
from .structural_system import StructuralSystem
from .parameters import IntegratorParameters, ShaftParameters
from .static import StaticSolution, mean_excitation, static_equilibrium

class CoSimDriver:
    """Shaft, integrator and recorder of one run (see the module notes).

    Parameters
    ----------
    run : SimulationParameters
        The validated ``simulation`` section with its overrides (model, speed,
        time step, duration, output and exchange control).
    shaft : ShaftParameters
        Sections ``shaft``/``gear.pinion``.
    integrator : IntegratorParameters, optional
        Section ``integrator`` (default: its defaults).
    bearing_model : BearingForceProvider, optional
        The run's local bearing model (``tribo_bearing_node.bearing.BearingModel``): the
        static solve, the exchange's contact rule (its ``roller_set``) and the
        tracked-roller check (its ``roller_count``).
    roller_set : ndarray, optional
        The roller-set vector (``tribo_common.roller_set``, layout ``RS_*``) of the
        bearing that serves the run, when it is not ``bearing_model``'s (the ROS
        master reads it from the bearing node: :meth:`use_roller_set`).
    excitation_model : ExcitationProvider, optional
        The configured excitation at ``run.speed`` (``tribo_common.excitation.excitation_model.
        Excitation``): the mean load of the static solve and the steps between exchanges.

    :func:`build_driver` builds the parameter objects from a dict of sections (the ROS
    shaft node's parameters); ``tribosim.composition.local_models`` builds the two
    models from the same sections.
    """

    def __init__(self, run: SimulationParameters, shaft: ShaftParameters,
                 integrator: IntegratorParameters | None = None, *,
                 bearing_model=None, excitation_model=None, roller_set=None):
        self.run_params = run
        self.model = run.model
        self.speed = run.speed
        self.time_step = run.time_step
        self.duration = run.duration
        self.n_steps = step_count(self.duration, self.time_step)
        self.roller_decimation = run.roller_decimation
        self.shaft_params = shaft
        self.integ_params = integrator or IntegratorParameters()
        self.shaft = ShaftModel.from_parameters(self.shaft_params)
        self.structure = (craig_bampton(self.shaft, self.integ_params.interior_modes)
                          if self.integ_params.reduction == "craig_bampton" else self.shaft)
        self.system = StructuralSystem.from_shaft(self.structure, self.speed)
        self.integrator = ShaftIntegrator(self.system, self.integ_params, self.time_step,
                                          self.speed)
        nb = self.system.n_bearings
        if self.integ_params.tracked_bearing >= nb:
            raise ValueError(f"integrator.tracked_bearing = {self.integ_params.tracked_bearing}"
                             f": expected 0..{nb - 1}")
        self._roller_set = None
        if roller_set is not None:
            self.use_roller_set(roller_set)
        elif bearing_model is not None:
            self.use_roller_set(bearing_model.roller_set)
        if run.exchange_delay > 0 and self.integ_params.mode == "newton":
            raise ValueError(f"simulation.exchange_delay = {run.exchange_delay}: expected 0 "
                             f"with integrator.mode = 'newton' (a delayed answer cannot be "
                             f"iterated on; use the linearly implicit mode)")
        self.history: HistoryBuffers | None = None
        self.static_solution: StaticSolution | None = None
        self.not_converged_steps = 0
        self.wall_time = 0.0
        #: wall-time breakdown of the last run, s: excitation (fused: precompute),
        #: initialize (static solve + step 0), loop
        self.timing: dict[str, float] = {}
        self._local_bearing = bearing_model
        self._excitation_model = excitation_model
        self.exchange: ExchangeState | None = None
        self._exc_block: np.ndarray | None = None
        self._exc_table: np.ndarray | None = None   # excitation of every step (K > 1)
        self._film = np.zeros((self.n_bearings, 4))
        self._record_row = BoundKernel(kernel_record)
        self._run_block = BoundKernel(run_extrapolated)
        self._block_ints = np.zeros(N_INTS, dtype=np.int64)
        self._mean_exc: np.ndarray | None = None

    # -- building blocks --------------------------------------------------------------
    @property
    def n_bearings(self) -> int:
        return self.system.n_bearings

    def local_bearing_model(self):
        """The run's local bearing model (given to the driver)."""
        if self._local_bearing is None:
            raise ValueError("bearing_model: no local bearing model given to the driver "
                             "(needed for the static solve and the exchange's contact rule)")
        return self._local_bearing

    def use_roller_set(self, roller_set) -> None:
        """Take the served bearing's roller set (``tribo_common.roller_set``): the
        exchange's contact rule reads it, and ``integrator.tracked_roller`` must name
        one of its rollers."""
        rs = np.ascontiguousarray(roller_set, dtype=np.float64)
        z = int(rs[RS_Z]) if rs.size > RS_TRIG else 0
        if z < 1 or rs.size != RS_TRIG + 2 * z:
            raise ValueError(f"roller_set: {rs.size} values with roller count "
                             f"{rs[RS_Z] if rs.size else 'missing'}: expected "
                             f"{RS_TRIG} + 2 Z values (tribo_common.roller_set layout)")
        if self.integ_params.tracked_roller >= z:
            raise ValueError(f"integrator.tracked_roller = {self.integ_params.tracked_roller}: "
                             f"expected 0..{z - 1} (bearing.roller_count = {z})")
        self._roller_set = rs

    @property
    def roller_set(self) -> np.ndarray | None:
        """The serving bearing's roller-set vector, or None when unknown."""
        return self._roller_set

    def configured_excitation(self):
        """The configured excitation model at the run's speed (given to the driver)."""
        if self._excitation_model is None:
            raise ValueError("excitation_model: no excitation model given to the driver "
                             "(needed for the mean load and the steps between exchanges)")
        return self._excitation_model

    def mean_excitation(self, excitation=None) -> np.ndarray:
        """Mean [F_y, F_z, M_x] of ``excitation`` (default: the configured model)."""
        if excitation is not None:
            return mean_excitation(excitation, self.speed)
        if self._mean_exc is None:
            self._mean_exc = mean_excitation(self.configured_excitation(), self.speed)
        return self._mean_exc

    def static_load(self, mean_exc: np.ndarray) -> np.ndarray:
        """Weight + mean excitation as a load vector, N."""
        return self.system.constant_load + self.system.excitation_load(*mean_exc)

    def initial_state(self, static_bearings: BearingForceProvider | None = None,
                      mean_exc: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(q0, v0) per ``integrator.initial_state`` (m / rad, m/s / rad/s)."""
        n = self.system.n_dof
        if self.integ_params.initial_state == "rest":
            return np.zeros(n), np.zeros(n)
        load = self.static_load(self.mean_excitation() if mean_exc is None else mean_exc)
        provider = static_bearings or self.local_bearing_model()
        integ = self.integrator

        def kin(qs, vs):
            return integ.kinematics(0, qs, vs)

        self.static_solution = static_equilibrium(self.system, load, provider, self.speed,
                                                  integ.angle_of(0.0), make_kinematics=kin)
        return self.static_solution.q.copy(), np.zeros(n)

    @property
    def exchange_every(self) -> int:
        """K, structural steps per exchange with the bearing."""
        return self.run_params.exchange_every

    def exchange_state(self, roller_set: np.ndarray | None = None) -> ExchangeState:
        """Exchange bookkeeping of the run (``simulation.exchange_*``); the contact rule
        takes the roller geometry from ``roller_set`` (``tribo_common.roller_set``;
        default: the serving bearing's, :attr:`roller_set`)."""
        rp = self.run_params
        if roller_set is None:
            roller_set = self.roller_set
            if roller_set is None and rp.exchange_contact_rule:
                raise ValueError("simulation.exchange_contact_rule = true: the serving "
                                 "bearing's roller set is unknown (no local bearing model, "
                                 "and none given: a bearing node states it in its "
                                 "roller_set parameter)")
        if roller_set is None:
            roller_set = np.zeros(1)
        return ExchangeState(rp.exchange_every, self.n_bearings, rp.exchange_tolerance,
                             rp.exchange_contact_rule, roller_set, self.roller_decimation,
                             rp.exchange_delay, rp.exchange_angle_tangent)

    def allocate(self) -> HistoryBuffers:
        return HistoryBuffers.allocate(self.n_steps, self.n_bearings,
                                       self.integ_params.output_decimation,
                                       self.roller_decimation)

    def initialize(self, bearings: BearingForceProvider, excitation,
                   static_bearings: BearingForceProvider | None = None,
                   mean_exc: np.ndarray | None = None,
                   q0: np.ndarray | None = None, v0: np.ndarray | None = None) -> BearingForcesSample:
        """Initial state, its bearing evaluation (step 0) and history row 0."""
        if q0 is None:
            q0, v0 = self.initial_state(static_bearings, mean_exc)
        integ = self.integrator
        forces0 = bearings.compute(integ.initial_kinematics(q0, v0))
        exc0 = excitation.sample(0, integ.time_of(0))
        integ.initialize(q0, v0, forces0, exc0)
        if self.exchange is None:
            self.exchange = self.exchange_state()
        self.exchange.reset(0, forces0, integ.seat_values(q0), integ.seat_values(v0),
                            integ.angle_of(integ.time_of(0)))
        self.history = self.allocate()
        self._record(0, forces0, np.array([exc0.force_y, exc0.force_z, exc0.torque_x]))
        self.not_converged_steps = 0
        return forces0

    def film_of(self, forces: BearingForcesSample) -> np.ndarray:
        """Film columns (FILM_COLUMNS) of a bearing answer (a reused buffer)."""
        film = self._film
        film[:, 0] = forces.film_iterations          # int -> float, as the fused loop
        film[:, 1] = forces.film_converged           # bool -> 1.0 / 0.0
        film[:, 2] = forces.min_film_thickness
        film[:, 3] = forces.max_contact_force
        return film

    def _record(self, step: int, forces: BearingForcesSample, fexc: np.ndarray) -> None:
        hb = self.history
        integ = self.integrator
        film = self.film_of(forces)
        self._record_row(hb.n_out, step, integ.time_of(step), integ.ops, integ.state,
                         np.ascontiguousarray(forces.stiffness, dtype=np.float64),
                         np.ascontiguousarray(forces.damping, dtype=np.float64), film, fexc,
                         int(integ.status[S_ITER]), hb.arrays)
        hb.n_out += 1

    # -- provider path ----------------------------------------------------------------
    def run(self, bearings: BearingForceProvider, excitation,
            after_step: Callable[[int, float, BearingForcesSample], None] | None = None,
            progress: bool = False, static_bearings: BearingForceProvider | None = None,
            mean_exc: np.ndarray | None = None, initialize: bool = True) -> HistoryBuffers:
        """Run all steps with the providers (the transport-independent path).

        Parameters
        ----------
        bearings : BearingForceProvider
        excitation : ExcitationProvider
            ``sample(step, time)``.
        after_step : callable (step, time, forces), optional
            Called after every committed step (the ROS node publishes /clock here);
            ``forces`` is the step's bearing answer (between exchanges the
            extrapolated one, without roller states); ``self.exchange.last_step ==
            step`` on an exchange step. Between exchanges (K > 1) the steps run
            in one numba block and ``after_step`` is not called for them, except
            once with ``forces = None`` when such a block ends the run.
        progress : bool
            tqdm progress bar.
        static_bearings, mean_exc
            For the static initial state (defaults: local bearing model, configured
            excitation's mean).
        initialize : bool
            False to continue from the current state (history must exist).

        Returns
        -------
        HistoryBuffers
            Trimmed to the filled rows.
        """
        t0 = _time.perf_counter()
        if initialize or self.history is None:
            self.initialize(bearings, excitation, static_bearings, mean_exc)
        t1 = _time.perf_counter()
        integ = self.integrator
        hb = self.history
        tb, tr = self.integ_params.tracked_bearing, self.integ_params.tracked_roller
        m = 2 * self.n_bearings
        xch = self.exchange
        qe, ve = integ.work[W_EQ, :m], integ.work[W_EV, :m]
        bar = progress_bar(progress, self.n_steps - integ.step_index)
        fexc = np.empty(3)
        cache: dict = {}      # excitation samples taken ahead by the extrapolated blocks
        self._exc_table = None if xch.every == 1 else self._excitation_table(excitation)
        # K = 1: every step exchanges and nothing is extrapolated from the stored
        # exchange, so the lockstep skips the decision and the store
        lockstep = xch.every == 1
        forced = lockstep
        delay = xch.delay
        pending: deque = deque()   # (handle, qe, ve, angle, roller row) of a delayed run
        while integ.step_index < self.n_steps:
            n1 = integ.step_index + 1
            t = integ.time_of(n1)
            exc = cache.pop(n1) if n1 in cache else excitation.sample(n1, t)
            kin = integ.begin_step()
            angle = integ.angle_of(t)
            exchange = forced or xch.due(n1, qe, angle)
            want = exchange and xch.wants_rollers(n1)
            if delay and exchange:
                forces = self._delayed_exchange(bearings, pending, n1, kin, want, exc)
                self._after_step(n1, t, exc, forces, fexc, after_step, bar)
                forced = lockstep
                if not lockstep and integ.step_index < self.n_steps:
                    done, forced = self._extrapolated_block(excitation, cache)
                    if bar is not None:
                        bar.update(done)
                    if done and integ.step_index == self.n_steps and after_step is not None:
                        after_step(self.n_steps, integ.time_of(self.n_steps), None)
                continue
            while True:
                forces = bearings.compute(kin, want) if exchange else xch.extrapolated(qe, ve, angle)
                last = kin
                kin = integ.finish_step(exc, forces)
                if kin is None:
                    break
            if not lockstep:
                if exchange:
                    xch.store(n1, forces, qe, ve, angle)
            else:
                xch.mark_lockstep(n1, forces)
            if want:
                r = self._reserve_roller_row(n1, qe, ve, last.shaft_angle)
                if forces.rollers:
                    hb.roller[r] = RollerTable.from_samples(forces.rollers).roller(tb, tr)
            self._after_step(n1, t, exc, forces, fexc, after_step, bar)
            forced = lockstep
            if exchange and not lockstep and integ.step_index < self.n_steps:
                done, forced = self._extrapolated_block(excitation, cache)
                if bar is not None:
                    bar.update(done)
                if done and integ.step_index == self.n_steps and after_step is not None:
                    after_step(self.n_steps, integ.time_of(self.n_steps), None)
        while pending:      # the answers requested last, never applied: their roller rows
            self._apply_pending(bearings, pending.popleft(), apply=False)
        if bar is not None:
            bar.close()
        self.count_not_converged()
        t2 = _time.perf_counter()
        self.wall_time = t2 - t0
        self.timing = {"excitation": 0.0, "initialize": t1 - t0, "loop": t2 - t1}
        return self.history.trimmed()

    def _after_step(self, n1, t, exc, forces, fexc, after_step, bar) -> None:
        """Record the output row of a committed step, call ``after_step``, count it."""
        if n1 % self.integ_params.output_decimation == 0:
            fexc[:] = (exc.force_y, exc.force_z, exc.torque_x)
            self._record(n1, forces, fexc)
        if after_step is not None:
            after_step(n1, t, forces)
        if bar is not None:
            bar.update(1)

    def _delayed_exchange(self, bearings, pending: deque, n1: int, kin, want: bool, exc):
        """An exchange step of a run with exchange delay d > 0 (``exchange`` module,
        "Delayed answers"): request the answer for this step's predictor, apply the one
        requested d exchanges ago (once d are outstanding), and solve the step with it
        extrapolated (E1)/(E2). The roller row of a request is reserved now and filled
        when its answer arrives. Returns the step's bearing answer (the extrapolated
        one, with the roller states of the answer applied, if any)."""
        integ, xch = self.integrator, self.exchange
        m = 2 * self.n_bearings
        qe, ve = integ.work[W_EQ, :m], integ.work[W_EV, :m]
        angle = float(kin.shaft_angle[0])
        handle = submit(bearings, kin, want)
        xch.request(n1, qe, angle)
        row = self._reserve_roller_row(n1, qe, ve, kin.shaft_angle) if want else -1
        applied = None
        if len(pending) == xch.delay:
            applied = self._apply_pending(bearings, pending.popleft())
        pending.append((handle, qe.copy(), ve.copy(), angle, row))
        forces = xch.extrapolated(qe, ve, angle)
        if applied is not None and applied.rollers:
            forces = dataclasses.replace(forces, rollers=applied.rollers)
        if integ.finish_step(exc, forces) is not None:
            raise RuntimeError("a delayed exchange needs the linearly implicit mode")
        return forces

    def _reserve_roller_row(self, n1: int, qe: np.ndarray, ve: np.ndarray,
                            shaft_angle: np.ndarray) -> int:
        """The roller-output row of the exchange of step ``n1`` (its kinematics now, its
        roller state when the answer arrives); returns its index."""
        hb = self.history
        self.exchange.roller_row(n1)
        r = hb.n_roller
        hb.roller_step[r] = n1
        hb.roller_kin[r, :, 0] = qe[0::2]
        hb.roller_kin[r, :, 1] = qe[1::2]
        hb.roller_kin[r, :, 2] = ve[0::2]
        hb.roller_kin[r, :, 3] = ve[1::2]
        hb.roller_kin[r, :, 4] = shaft_angle
        hb.roller[r] = np.nan
        hb.n_roller = r + 1
        return r

    def _apply_pending(self, bearings, entry, apply: bool = True) -> BearingForcesSample:
        """Receive the answer of a pending request; fill its roller row; with ``apply``
        extrapolate from it from now on."""
        handle, qe, ve, angle, row = entry
        forces = result(bearings, handle)
        if row >= 0 and forces.rollers:
            ip = self.integ_params
            self.history.roller[row] = RollerTable.from_samples(forces.rollers).roller(
                ip.tracked_bearing, ip.tracked_roller)
        if apply:
            self.exchange.apply(forces, qe, ve, angle)
        return forces

    def warm_up_exchange(self) -> None:
        """Load (or compile) the communication-step kernels with this run's array types,
        changing nothing (the ROS master calls it before it announces ready, and before
        it knows the served bearing's roller set: a one-roller stand-in has its types)."""
        xch = self.exchange_state(self.roller_set if self.roller_set is not None
                                  else roller_set_vector(1, 0.0, 0.0, 0.0))
        m, nb = 2 * self.n_bearings, self.n_bearings
        z, F = np.zeros(m), np.zeros(m)
        K, C = np.zeros((nb, 2, 2)), np.zeros((nb, 2, 2))
        kernel_exchange_due(1, z, 0.0, xch.arrays)
        kernel_exchange_store(0, z, z, z, 0.0, xch.arrays)
        kernel_extrapolate(xch.xs, K, C, z, z, F)
        kernel_contact_force_store_all(xch.xq.copy(), np.zeros(nb), np.zeros((nb, 3)), 0.0)
        if xch.every == 1:
            return
        integ = self.integrator
        hb = HistoryBuffers.allocate(1, nb, 1, 1)
        ints = np.zeros(N_INTS, dtype=np.int64)
        ints[0] = 1
        run_extrapolated(0, 0, integ.speed, integ.angle_offset, integ.ops, integ.state.copy(),
                         np.zeros((1, 3)), ints, hb.arrays, xch.arrays,
                         ExchangeTangents(K, C, np.zeros((nb, 4)), np.zeros((nb, 2))))

    def _extrapolated_block(self, excitation, cache: dict) -> tuple[int, bool]:
        """The steps after an exchange up to the next one, in one numba call
        (``fused.run_extrapolated``: the kernels of the per-step path, bit-identical).

        The excitation of the next K - 1 steps is sampled ahead into ``cache`` (what
        the block does not use is consumed by the following steps). Returns (steps
        done, whether the next step must exchange).
        """
        integ, xch, hb = self.integrator, self.exchange, self.history
        first = integ.step_index
        n = min(xch.every - 1, self.n_steps - first)
        table = self._exc_table
        if table is not None:
            block = table[first + 1:first + 1 + n]
        else:
            block = self._exc_block
            if block is None or block.shape[0] < n:
                block = self._exc_block = np.empty((max(n, 1), 3))
            for i in range(n):
                k = first + 1 + i
                e = cache.pop(k) if k in cache else excitation.sample(k, integ.time_of(k))
                cache[k] = e
                block[i] = (e.force_y, e.force_z, e.torque_x)
        last = xch.last
        tangents = ExchangeTangents(np.ascontiguousarray(last.stiffness, dtype=np.float64),
                                    np.ascontiguousarray(last.damping, dtype=np.float64),
                                    self.film_of(last), xch.angle_gradient(last))
        ints = self._block_ints
        ints[I_OUT_DEC] = self.integ_params.output_decimation
        ints[I_ROW] = hb.n_out
        done, due = self._run_block(first, n, integ.speed, integ.angle_offset, integ.ops,
                                    integ.state, block, ints, hb.arrays, xch.arrays, tangents)
        if table is None:
            for k in range(first + 1, first + 1 + done):
                del cache[k]
        else:
            _verify_block(excitation, first + 1, first + 1 + done, integ.time_of)
        integ.step_index = first + done
        hb.n_out = int(ints[I_ROW])
        return int(done), bool(due)

    def _excitation_table(self, excitation) -> np.ndarray | None:
        """[force_y, force_z, torque_x] of every step (row = step; N, N, N m) from the
        provider's vectorised ``evaluate`` (bit-identical to its ``sample``, as the
        fused loop uses it), or None when it has none (then sampled per step)."""
        if not hasattr(excitation, "evaluate"):
            return None
        steps = np.arange(self.n_steps + 1)
        ser = excitation.evaluate(steps * self.time_step, steps)
        return np.ascontiguousarray(np.column_stack([ser.force_y, ser.force_z, ser.torque_x]))

    def count_not_converged(self) -> None:
        """Recorded steps whose last evaluation had a film iteration at its cap."""
        hb = self.history
        self.not_converged_steps = int(np.sum(np.any(hb.film[:hb.n_out, :, 1] == 0.0, axis=1)))

    # -- output -----------------------------------------------------------------------
    def metadata(self) -> dict[str, Any]:
        """Run description (SI)."""
        am, af, beta, gamma = self.integ_params.coefficients()
        return dict(model=self.model, speed=self.speed, time_step=self.time_step,
                    duration=self.duration, n_steps=self.n_steps,
                    scheme=self.integ_params.scheme, mode=self.integ_params.mode,
                    alpha_m=am, alpha_f=af, beta=beta, gamma=gamma,
                    reduction=self.integ_params.reduction, n_dof=self.system.n_dof,
                    n_bearings=self.n_bearings,
                    tracked_bearing=self.integ_params.tracked_bearing,
                    tracked_roller=self.integ_params.tracked_roller,
                    output_decimation=self.integ_params.output_decimation,
                    roller_decimation=self.roller_decimation,
                    exchange_every=self.exchange_every,
                    exchange_tolerance=self.run_params.exchange_tolerance,
                    exchange_contact_rule=self.run_params.exchange_contact_rule,
                    exchange_delay=self.run_params.exchange_delay,
                    exchange_angle_tangent=self.run_params.exchange_angle_tangent,
                    exchanges=self.exchange.exchanges if self.exchange else 0,
                    early_exchanges=self.exchange.early_exchanges if self.exchange else 0,
                    newton_failures=self.integrator.newton_failures,
                    static_evaluations=(self.static_solution.evaluations
                                        if self.static_solution else 0),
                    film_not_converged_steps=self.not_converged_steps,
                    wall_time=self.wall_time,
                    **{f"wall_time_{k}": v for k, v in self.timing.items()})

    def save(self, path: str | Path) -> Path:
        """Write the history and metadata to an ``.npz`` file (:mod:`.history_file`)."""
        if self.history is None:
            raise RuntimeError("nothing to save: run() first")
        h = self.history.trimmed()
        return save_history(path, {k: getattr(h, k) for k in ARRAY_NAMES}, self.metadata())


def _verify_block(excitation, first: int, stop: int, time_of) -> None:
    """Let a provider that checks some steps against a remote source (``verify_steps``,
    ``communication_step_excitation.CommunicationStepExcitation``) see steps ``first .. stop - 1`` taken from
    the excitation table."""
    verify = getattr(excitation, "verify_steps", None)
    if verify is not None and stop > first:
        verify(first, stop, time_of)


def build_driver(raw: dict[str, Any], model: str | None = None, *,
                 speed: float | None = None, time_step: float | None = None,
                 duration: float | None = None, **kwargs: Any) -> CoSimDriver:
    """The driver of a run from a dict of sections (what the ROS shaft node calls).

    Validates the sections the driver itself uses: ``simulation`` (with the overrides
    ``model``, ``speed`` rad/s, ``time_step`` s, ``duration`` s, when not None),
    ``shaft``/``gear.pinion`` and ``integrator``. ``kwargs`` go to :class:`CoSimDriver`
    (``integrator``, ``bearing_model``, ``excitation_model``).
    """
    run = SimulationParameters.from_config(raw, model=model, speed=speed, time_step=time_step,
                                           duration=duration)
    kwargs.setdefault("integrator", IntegratorParameters.from_config(raw))
    return CoSimDriver(run, ShaftParameters.from_config(raw), **kwargs)


def progress_bar(enabled: bool, total: int):
    """A tqdm progress bar of ``total`` steps, or None when not ``enabled``."""
    if not enabled:
        return None
    return tqdm(total=total, unit="step", mininterval=0.5)
