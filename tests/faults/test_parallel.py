"""The shared runner of ``famhri eval`` and ``famhri faults``: order kept, Ray's shipped package importable.

The Ray path ships the project as one ``py_modules`` folder; the staged
``famhri_rt`` must import on its own (``dsl``, ``safety``, ``sim`` inside it)
from nothing but ``PYTHONPATH``, as on a worker of a remote cluster.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from famhri_rt.parallel import RAY_HINT, run_tasks, runtime_env, stage_project


def test_results_come_back_in_task_order_with_every_result_seen() -> None:
    seen: list[dict[str, object]] = []
    out = run_tasks(dict, [{"i": 2}, {"i": 0}, {"i": 1}], jobs=1, on_result=seen.append)
    assert out == [{"i": 2}, {"i": 0}, {"i": 1}] and len(seen) == 3


def test_the_staged_project_imports_on_its_own(tmp_path: Path) -> None:
    root = stage_project(tmp_path)
    env = runtime_env(root)
    assert env["py_modules"] == [str(root)] and env["env_vars"]["MUJOCO_GL"] == "egl"
    assert (root / "dsl" / "__init__.py").is_file() and (root / "sim" / "user").is_dir()
    assert not list(root.rglob("__pycache__"))
    code = ("import famhri_rt.dsl, famhri_rt.safety.faults, famhri_rt.sim.faults, famhri_rt.faults.run_case; "
            "print(famhri_rt.dsl.__file__)")
    res = subprocess.run([sys.executable, "-c", code], env={"PYTHONPATH": str(tmp_path), "PATH": os.environ["PATH"]},
                         capture_output=True, text=True, cwd="/", timeout=120)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip().startswith(str(root))


def test_the_ray_hint_names_the_extra() -> None:
    assert "famhri-rt[scale]" in RAY_HINT
