"""Run many independent tasks: in this process, over worker processes, or as Ray tasks.

One runner for every campaign of the project (``famhri eval`` trials,
``famhri faults`` cases). A task is any picklable value; ``fn(task)`` is a
module-level function that returns a small JSON-ready dict and never raises
(each campaign turns its own exceptions into failed results). Results come
back in the order of the tasks, however they ran, so a campaign's outcome
does not depend on how it was spread.

- ``jobs <= 1``: a plain loop in this process.
- ``jobs > 1``: a ``forkserver`` pool of ``jobs`` processes (no fork of a
  process holding MuJoCo or torch state), each warmed once by ``warm(*warm_args)``.
- Ray (``use_ray``): one Ray task per task. Without an address a local cluster
  of ``jobs`` CPUs is started for the run and shut down after it; with
  ``ray://HOST:PORT`` (Ray client) or a cluster address the tasks go there.
  The project's code reaches the workers through ``runtime_env``: the
  ``famhri_rt`` package, with ``dsl``, ``safety`` and ``sim`` staged inside it
  as they are installed, ships as one ``py_modules`` entry; its third-party
  dependencies must already be installed on the workers (the same install
  step as here).

Progress goes to stderr (tqdm when installed, else one line per result).
"""

from __future__ import annotations

import importlib
import multiprocessing as mp
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any

Result = dict[str, Any]
Task = Any

RAY_HINT = "the Ray path needs ray: pip install 'famhri-rt[scale]'"

#: The project's import packages, staged under one ``famhri_rt`` folder for Ray workers.
PROJECT_PACKAGES: tuple[str, ...] = ("famhri_rt", "famhri_rt.dsl", "famhri_rt.safety", "famhri_rt.sim")

#: Environment of every worker: headless MuJoCo, one BLAS thread per process.
WORKER_ENV: dict[str, str] = {"MUJOCO_GL": "egl", "OMP_NUM_THREADS": "1"}


def _no_warm() -> None:
    """Default pool initializer: only the worker environment."""


def _init_worker(warm: Callable[..., None], args: tuple[Any, ...]) -> None:
    for k, v in WORKER_ENV.items():
        os.environ.setdefault(k, v)
    warm(*args)


def _indexed(item: tuple[Callable[[Task], Result], int, Task]) -> tuple[int, Result]:
    fn, i, task = item
    return i, fn(task)


def ray_module() -> Any:
    """The ``ray`` module; ``RuntimeError`` with the install hint when it is missing."""
    try:
        import ray  # type: ignore[import-not-found]
    except ImportError:
        raise RuntimeError(RAY_HINT) from None
    return ray


def stage_project(dst: Path) -> Path:
    """Copy the project's packages (as imported here) into ``dst/famhri_rt``; returns that folder."""
    root = dst / "famhri_rt"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in PROJECT_PACKAGES:
        src = Path(importlib.import_module(name).__file__ or "").parent
        sub = root.joinpath(*name.split(".")[1:])
        shutil.copytree(src, sub, ignore=ignore, dirs_exist_ok=True)
    return root


def runtime_env(staged: Path) -> dict[str, Any]:
    """The Ray ``runtime_env`` that ships the staged package and the worker environment."""
    return {"py_modules": [str(staged)], "env_vars": dict(WORKER_ENV)}


def _ray_init(ray: Any, address: str | None, jobs: int, env: dict[str, Any], tries: int = 3) -> None:
    """``ray.init`` to ``address`` or a new local cluster of ``jobs`` CPUs; a local start that times out is retried."""
    for attempt in range(tries):
        try:
            if address:
                ray.init(address=address, runtime_env=env, ignore_reinit_error=True, log_to_driver=False)
            else:
                ray.init(num_cpus=max(1, jobs), runtime_env=env, include_dashboard=False, ignore_reinit_error=True,
                         log_to_driver=False)
            return
        except Exception:  # a loaded machine: the raylet did not come up within Ray's 30 s
            ray.shutdown()
            if address or attempt == tries - 1:
                raise


def _ray_results(fn: Callable[[Task], Result], tasks: Sequence[Task], jobs: int,
                 address: str | None) -> Iterator[tuple[int, Result]]:
    ray = ray_module()
    with tempfile.TemporaryDirectory(prefix="famhri-ray-") as tmp:
        env = runtime_env(stage_project(Path(tmp)))
        started = not ray.is_initialized()
        _ray_init(ray, address, jobs, env)
        try:
            remote = ray.remote(num_cpus=1)(_indexed)
            pending = [remote.remote((fn, i, t)) for i, t in enumerate(tasks)]
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                yield ray.get(done[0])
        finally:
            if started:
                ray.shutdown()


def progress_printer(total: int, describe: Callable[[Result], str], unit: str = "task",
                     ok: Callable[[Result], bool] = lambda r: bool(r.get("ok"))) -> Callable[[Result], None]:
    """A callback for each finished result: a tqdm bar on stderr, else one line per result."""
    try:
        from tqdm import tqdm
    except ImportError:
        seen, t0 = [0], time.perf_counter()

        def line(r: Result) -> None:
            seen[0] += 1
            sys.stderr.write(f"[{seen[0]}/{total} {time.perf_counter() - t0:.0f}s] {describe(r)}\n")
        return line
    bar = tqdm(total=total, file=sys.stderr, unit=unit, dynamic_ncols=True)
    good = [0]

    def tick(r: Result) -> None:
        good[0] += ok(r)
        bar.set_postfix_str(f"ok {good[0]} | {describe(r)}")
        bar.update(1)
        if bar.n == total:
            bar.close()
    return tick


def run_tasks(fn: Callable[[Task], Result], tasks: Iterable[Task], jobs: int = 1, use_ray: bool = False,
              ray_address: str | None = None, warm: Callable[..., None] = _no_warm, warm_args: tuple[Any, ...] = (),
              on_result: Callable[[Result], None] | None = None) -> list[Result]:
    """``[fn(t) for t in tasks]``, spread as the module docstring says; ``RuntimeError`` when Ray is missing."""
    todo = list(tasks)
    if use_ray:
        ray_module()  # fail before anything runs
    out: list[Result | None] = [None] * len(todo)
    items = [(fn, i, t) for i, t in enumerate(todo)]

    def collect(stream: Iterable[tuple[int, Result]]) -> None:
        for i, r in stream:
            out[i] = r
            if on_result is not None:
                on_result(r)

    if use_ray:
        collect(_ray_results(fn, todo, jobs, ray_address))
    elif jobs <= 1 or len(todo) <= 1:
        _init_worker(warm, warm_args)
        collect(map(_indexed, items))
    else:
        ctx = mp.get_context("forkserver")
        with ctx.Pool(min(jobs, len(todo)), initializer=_init_worker, initargs=(warm, warm_args)) as pool:
            collect(pool.imap_unordered(_indexed, items))
    return [r for r in out if r is not None]
