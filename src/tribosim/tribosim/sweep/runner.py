"""Run the points of a sweep, in worker processes, with a progress bar.

Every point is independent and deterministic, so the envelopes do not depend on
the number of workers nor on which worker ran which point (tested bit for bit).
Workers are separate processes (``concurrent.futures.ProcessPoolExecutor``,
``spawn`` context, so nothing of the parent -- threads, an rclpy context -- is
inherited); each loads the numba kernels from the disk cache once, in its
initializer (a tiny run of each model), and then serves many points. Points are
submitted in decreasing order of their estimated cost (steps of a window, doubled
for the lubricated model's film iterations: low speeds first), so the last points
to finish are short ones and the load stays balanced.

Workers run single-threaded BLAS/OpenMP (``OPENBLAS_NUM_THREADS`` etc. = 1 in their
environment, unless set by the user): the points are already parallel, and a
multi-threaded BLAS in every worker oversubscribes the cores during each point's
set-up (dense factorisations of the integrator and the static solve).

ROS transport: each point is one ``run_ros`` (:func:`.point.run_point_ros`); with
several workers each worker runs its nodes in its own ROS domain
(``ROS_DOMAIN_ID`` = the parent's + worker number, wrapped into 1..100).

``workers = 0`` runs the points one after the other in this process (debugging).

:class:`PointPool` is the pool itself, the one place where the backend is chosen:
the sweep's points, a parameter study's (value, point) pairs and a calibration's
evaluations are all submitted to it as independent tasks (``run_configs``), and a
pool stays open across the batches of a study or calibration (workers warm up once).

Where the tasks run is the backend's business (:mod:`.backends`): the process pool
above (``scheduler="process"``, the default), a Dask LocalCluster (``"local"``) or
a running Dask cluster (its address); the points, their order and the results are
the same with each (tested). Dask backends run the embedded transport only.
"""
from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import time as _time
from concurrent.futures import Future
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from tqdm import tqdm
from tribo_common.numba_cache import compile_lock

from ..config import RPM, as_config
from ..kernels import ensure_kernels
from .backends import check_scheduler, open_backend
from .steady_state import SteadyStateCriterion
from .point import (MODELS, PointResult, PointSettings, SweepPoint, point_config,
                    run_point_embedded, run_point_ros)

TRANSPORTS = ("embedded", "ros")

# per-worker state, set by the initializer
_WORKER: dict[str, Any] = {}


def _init_worker(domains, warm_raw: dict[str, Any] | None) -> None:
    """Worker initializer: own ROS domain (if given), then warm the numba kernels."""
    if domains is not None:
        os.environ["ROS_DOMAIN_ID"] = str(domains.get())
    if warm_raw is not None:
        warm_up(warm_raw)


def warm_up(raw: dict[str, Any]) -> None:
    """Load the fused loop and the bearing kernels (both models) from the numba cache,
    under the host's compile lock: on a host whose cache is cold, the workers compile one
    after the other, the later ones loading what the first wrote."""


    tiny = PointSettings(criterion=SteadyStateCriterion(min_window=1e-4, max_time=1e-4,
                                                        consecutive=1))
    with compile_lock():
        for model in MODELS:
            run_point_embedded(raw, SweepPoint(model, 21000.0 * RPM), tiny)


def _run_task(task: tuple) -> PointResult:
    raw, point, settings, transport, base_dir, config_path, run_root = task
    if transport == "ros":
        return run_point_ros(raw, point, settings, config_path=config_path, run_root=run_root)
    return run_point_embedded(raw, point, settings, base_dir=base_dir)


def estimated_cost(raw: dict[str, Any], point: SweepPoint, settings: PointSettings) -> float:
    """Relative cost of a point (steps of its window, x2 for the lubricated model)."""
    _, chunk, _, _ = point_config(raw, point, settings)
    return chunk * (2.0 if point.model == "lubricated" else 1.0)


def domain_ids(workers: int, base: int | None = None) -> list[int]:
    """ROS domains of ``workers`` workers: the base domain, then the next ones (1..100).

    Examples
    --------
    >>> domain_ids(3, base=99)
    [99, 100, 1]
    """
    b = int(os.environ.get("ROS_DOMAIN_ID", "0")) if base is None else int(base)
    return [b] + [1 + (b + i - 1) % 100 for i in range(1, workers)]


def run_points(raw: dict[str, Any], points: Sequence[SweepPoint],
               settings: PointSettings | None = None, workers: int = 1,
               transport: str = "embedded", progress: bool = True,
               base_dir: str | Path | None = None, config_path: str | Path | None = None,
               run_root: str | Path = "out/ros_runs", scheduler: str = "process",
               info: dict[str, Any] | None = None) -> list[PointResult]:
    """Run every point; results in the order of ``points``.

    Parameters
    ----------
    raw : dict
        Configuration sections.
    points : sequence of SweepPoint
    settings : PointSettings
    workers : int
        Worker processes (0: in this process).
    transport : {"embedded", "ros"}
    progress : bool
        tqdm bar: points done, simulated steps per second, ETA.
    base_dir, config_path : path, optional
        Directory and path of the configuration file.
    run_root : path
        ROS transport: where the nodes' run folders go.
    scheduler : str
        Where the points run: ``"process"`` (pool of ``workers``), ``"local"`` (Dask
        LocalCluster of ``workers``) or a Dask scheduler address (:mod:`.backends`).
    info : dict, optional
        Filled with ``scheduler``, ``workers`` (processes that served the points) and
        ``retried_points`` (points run again because their worker died).
    """
    return run_sweep(raw, points, settings, workers, transport, progress, base_dir,
                     config_path, run_root, scheduler=scheduler, info=info)[0]


def check_pool_options(workers: int, transport: str, scheduler: str) -> None:
    """ValueError naming the option unless workers, transport and scheduler go together.

    Examples
    --------
    >>> check_pool_options(2, "ros", "local")
    Traceback (most recent call last):
    ...
    ValueError: transport = 'ros' with scheduler = 'local': Dask backends run the embedded transport only
    """
    if transport not in TRANSPORTS:
        raise ValueError(f"transport = {transport!r}: expected one of {list(TRANSPORTS)}")
    if not isinstance(workers, int) or workers < 0:
        raise ValueError(f"workers = {workers!r}: expected an integer >= 0")
    check_scheduler(scheduler)
    if scheduler != "process" and transport != "embedded":
        raise ValueError(f"transport = {transport!r} with scheduler = {scheduler!r}: Dask "
                         f"backends run the embedded transport only")


def run_sweep(raw: dict[str, Any], points: Sequence[SweepPoint],
              settings: PointSettings | None = None, workers: int = 1,
              transport: str = "embedded", progress: bool = True,
              base_dir: str | Path | None = None, config_path: str | Path | None = None,
              run_root: str | Path = "out/ros_runs",
              jobs: Mapping[str, tuple[Callable, tuple]] | None = None,
              scheduler: str = "process", info: dict[str, Any] | None = None
              ) -> tuple[list[PointResult], dict[str, Any]]:
    """:func:`run_points`, plus side ``jobs`` run by the same workers.

    Parameters
    ----------
    jobs : mapping of name -> (function, args), optional
        Picklable top-level functions (e.g. the Campbell prediction of each model),
        submitted before the points so that they overlap with them; in this process
        after the points when ``workers`` is 0.

    Returns
    -------
    (list of PointResult, dict of name -> job result)
    """
    check_pool_options(workers, transport, scheduler)
    settings = settings or PointSettings()
    points = list(points)
    if not points:
        raise ValueError("points = []: expected at least one sweep point")
    # absolute, so that a worker with another current directory finds the same files
    base = None if base_dir is None else str(Path(base_dir).resolve())
    cfg = None if config_path is None else str(config_path)
    config = as_config(raw)    # validated once, before any point (a Config pickles)
    tasks = [(config, p, settings, transport, base, cfg, str(run_root)) for p in points]
    order = sorted(range(len(points)), key=lambda i: -estimated_cost(config, points[i],
                                                                     settings))
    results: list[PointResult | None] = [None] * len(points)
    job_results: dict[str, Any] = {}
    jobs = dict(jobs or {})
    bar = _Progress(len(points), transport, progress)
    stats = {"scheduler": scheduler, "workers": workers, "retried_points": 0}
    try:
        if workers == 0 and scheduler == "process":
            for i in order:
                results[i] = _run_task(tasks[i])
                bar.done(results[i])
            job_results = {name: fn(*args) for name, (fn, args) in jobs.items()}
        else:
            if scheduler in ("process", "local"):
                # on this machine: compile once here, before the workers start, so that
                # they load the kernels instead of each compiling the same ones at once
                ensure_kernels(config, ("embedded",) if transport == "embedded" else ("run",),
                               quiet=not progress)
            with PointPool(workers, transport, raw, scheduler=scheduler) as pool:
                stats["workers"] = pool.workers
                pool.run_tasks(tasks, order, results, jobs, job_results, bar)
                stats["retried_points"] = pool.retried_points
    finally:
        bar.close()
    if info is not None:
        info.update(stats)
    return [r for r in results if r is not None], job_results


#: Thread-count variables set to 1 for the worker processes (see the module notes).
SINGLE_THREAD_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


@contextlib.contextmanager
def _worker_environment():
    """Single-threaded BLAS for the processes spawned inside (unless the user set it)."""
    saved = {k: os.environ.get(k) for k in SINGLE_THREAD_ENV}
    for k in SINGLE_THREAD_ENV:
        os.environ.setdefault(k, "1")
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _open(scheduler: str, workers: int, transport: str, raw: dict[str, Any] | None):
    """The backend, its workers set up by :func:`_init_worker` (own ROS domain, warm-up)."""
    domains = None
    if transport == "ros":
        domains = mp.get_context("spawn").Queue()
        for d in domain_ids(workers):
            domains.put(d)
    warm = raw if transport == "embedded" else None
    return open_backend(scheduler, workers, setup=(_init_worker, (domains, warm)))


class PointPool:
    """The workers that run sweep points: the one place where the backend is chosen.

    ``scheduler`` (:mod:`.backends`): ``"process"`` -- ``workers`` > 0 spawned processes
    (module notes), ``workers`` = 0 tasks run in this process at submission; ``"local"``
    -- a Dask LocalCluster of ``workers``; an address -- a running Dask cluster. The
    workers are kept for every batch submitted while the pool is open (parameter
    studies and calibrations submit many batches; the workers warm up once). Every
    task is independent (one point of one configuration, or a side job).

    Examples
    --------
    >>> with PointPool(0) as pool:
    ...     pool.submit(sum, [1, 2]).result()
    3
    """

    def __init__(self, workers: int, transport: str = "embedded",
                 warm_raw: dict[str, Any] | None = None, scheduler: str = "process"):
        check_pool_options(workers, transport, scheduler)
        self.workers = workers
        self.transport = transport
        self.scheduler = scheduler
        self.warm_raw = warm_raw if transport == "embedded" else None
        self.backend = None
        self.retried_points = 0
        self._env = None
        self._count = 0

    @property
    def inline(self) -> bool:
        """Tasks run in this process at submission (``workers`` = 0, no Dask)."""
        return self.workers == 0 and self.scheduler == "process"

    def __enter__(self) -> "PointPool":
        if not self.inline:
            self._env = _worker_environment()
            self._env.__enter__()
            try:
                self.backend = _open(self.scheduler, self.workers, self.transport,
                                     self.warm_raw)
            except BaseException:
                self._env.__exit__(None, None, None)
                self._env = None
                raise
            self.workers = self.backend.workers
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            if self.backend is not None:
                self.backend.shutdown(cancel=exc_type is not None)
        finally:
            self.backend = None
            if self._env is not None:
                self._env.__exit__(None, None, None)
                self._env = None

    def submit(self, fn: Callable, *args, name: str | None = None, priority: int = 0):
        """Run ``fn(*args)`` on a worker (now, in this process, when inline); a future."""
        self._count += 1
        if self.backend is not None:
            return self.backend.submit(fn, *args, name=name or f"task-{self._count}",
                                       priority=priority)
        f: Future = Future()
        try:
            f.set_result(fn(*args))
        except BaseException as exc:      # delivered by result(), as from a worker
            f.set_exception(exc)
        return f

    def collect(self, futures: Mapping[Any, tuple[str, Any]], results, job_results,
                bar) -> None:
        """Wait for ``futures`` (future -> ("job" | "point", key)), filling the results;
        adds the points run again because their worker died to :attr:`retried_points`."""
        batches = ([list(futures)] if self.backend is None
                   else self.backend.as_completed(futures))
        try:
            for done in batches:
                for f in done:
                    kind, key = futures[f]
                    if kind == "job":
                        job_results[key] = f.result()
                    else:
                        results[key] = f.result()
                        bar.done(results[key])
                bar.refresh()
        except BaseException:
            for f in futures:
                f.cancel()
            raise
        if self.backend is not None:
            self.retried_points += self.backend.retried(
                [f for f, (kind, _) in futures.items() if kind == "point"])

    def run_tasks(self, tasks: Sequence[tuple], order: Sequence[int], results, jobs,
                  job_results, bar) -> None:
        """Side ``jobs`` first, then ``tasks[i]`` for i in ``order`` (decreasing cost)."""
        futures: dict[Any, tuple[str, Any]] = {}
        top = len(order) + 1
        for name, (fn, args) in jobs.items():
            futures[self.submit(fn, *args, name=f"job-{name}", priority=top)] = ("job", name)
        for rank, i in enumerate(order):
            p = tasks[i][1]
            f = self.submit(_run_task, tasks[i], name=f"point-{i}-{p.model}-{p.rpm:.0f}rpm",
                            priority=top - 1 - rank)
            futures[f] = ("point", i)
        self.collect(futures, results, job_results, bar)

    def run_configs(self, raws: Sequence[dict[str, Any]],
                    points: Sequence[Sequence[SweepPoint]],
                    settings: PointSettings | None = None, progress: bool = True,
                    base_dir: str | Path | None = None, config_path: str | Path | None = None,
                    run_root: str | Path = "out/ros_runs", desc: str | None = None
                    ) -> list[list[PointResult]]:
        """The points ``points[k]`` of every configuration ``raws[k]``, one task each.

        Every (configuration, point) pair is submitted as an independent task, all of
        them at once, in decreasing order of estimated cost. Returns the results per
        configuration, in the order of its points.
        """
        settings = settings or PointSettings()
        if len(raws) != len(points):
            raise ValueError(f"raws: {len(raws)} configurations but points for "
                             f"{len(points)}: expected one list of points per configuration")
        base = None if base_dir is None else str(Path(base_dir).resolve())
        cfg = None if config_path is None else str(config_path)
        keys = [(k, j) for k, pts in enumerate(points) for j in range(len(pts))]
        tasks = [(raws[k], points[k][j], settings, self.transport, base, cfg, str(run_root))
                 for k, j in keys]
        if not tasks:
            return [[] for _ in raws]
        order = sorted(range(len(tasks)),
                       key=lambda i: -estimated_cost(tasks[i][0], tasks[i][1], settings))
        flat: list[PointResult | None] = [None] * len(tasks)
        bar = _Progress(len(tasks), desc or self.transport, progress)
        try:
            self.run_tasks(tasks, order, flat, {}, {}, bar)
        finally:
            bar.close()
        out: list[list[PointResult]] = [[None] * len(pts) for pts in points]  # type: ignore
        for (k, j), r in zip(keys, flat):
            out[k][j] = r
        return out


class _Progress:
    """tqdm bar of a sweep: points done, steps/s (simulated steps per wall second), ETA."""

    def __init__(self, total: int, transport: str, enabled: bool):
        self.t0 = _time.perf_counter()
        self.steps = 0
        self.steady = 0
        self.n = 0
        self.bar = None
        if enabled:
            self.bar = tqdm(total=total, unit="point", desc=f"sweep ({transport})"
                            if transport in TRANSPORTS else transport,
                            mininterval=0.5, dynamic_ncols=True)

    def done(self, res: PointResult) -> None:
        self.n += 1
        self.steps += res.steps
        self.steady += int(res.steady)
        if self.bar is not None:
            self.bar.update(1)
            self.refresh()

    def refresh(self) -> None:
        if self.bar is not None:
            el = max(_time.perf_counter() - self.t0, 1e-9)
            self.bar.set_postfix_str(f"{self.steps / el:,.0f} steps/s, steady "
                                     f"{self.steady}/{self.n}", refresh=False)
            self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()

    @property
    def wall_time(self) -> float:
        return _time.perf_counter() - self.t0


def default_workers() -> int:
    """CPU count (at least 1)."""
    return max(1, os.cpu_count() or 1)

