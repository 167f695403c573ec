"""The composition root picks the robot: nothing under ``famhri_rt/daemon/`` or ``famhri_rt/executor/`` imports
``famhri_rt.sim`` (absolute or relative, at module level or inside a function), and the cells the root hands
the daemon are picklable specs (the loop process is ``spawn``ed)."""

from __future__ import annotations

import ast
import pickle
from pathlib import Path

import pytest

import famhri_rt
from famhri_rt.daemon.cell import RobotCell

PACKAGE = Path(famhri_rt.__file__).resolve().parent
GUARDED = ("daemon", "executor")


def _imported(path: Path, package: list[str] | None = None) -> list[tuple[int, str]]:
    """``(line, module)`` of every import in ``path``, relative ones resolved against its package (by default
    where ``path`` is under ``famhri_rt``)."""
    package = package or ["famhri_rt", *path.relative_to(PACKAGE).parent.parts]
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[: len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            out.append((node.lineno, module))
            out += [(node.lineno, f"{module}.{a.name}") for a in node.names]
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in (
                "import_module", "__import__"):
            out += [(node.lineno, a.value) for a in node.args if isinstance(a, ast.Constant) and isinstance(a.value, str)]
    return out


def _is_sim(module: str) -> bool:
    return module == "famhri_rt.sim" or module.startswith("famhri_rt.sim.") or module == "sim" or module.startswith("sim.")


@pytest.mark.parametrize("folder", GUARDED)
def test_no_module_of_the_daemon_or_the_executor_imports_the_simulation(folder: str) -> None:
    files = sorted((PACKAGE / folder).rglob("*.py"))
    assert files
    found = [f"{p.relative_to(PACKAGE.parent)}:{line}: {m}" for p in files for line, m in _imported(p) if _is_sim(m)]
    assert found == []


def test_the_check_sees_relative_and_function_level_imports(tmp_path: Path) -> None:
    probe = tmp_path / "probe.py"
    probe.write_text("def f():\n    from ..sim import world\n    import importlib\n"
                     "    importlib.import_module('famhri_rt.sim.judge')\n", encoding="utf-8")
    found = [m for _, m in _imported(probe, ["famhri_rt", "daemon"]) if _is_sim(m)]
    assert found == ["famhri_rt.sim", "famhri_rt.sim.world", "famhri_rt.sim.judge"]


def test_both_cells_are_picklable_robot_cells() -> None:
    from famhri_rt.robots.franka_cell import FrankaCell
    from famhri_rt.sim.daemon_cell import SimCell

    for cell in (SimCell("S2", 4), FrankaCell("127.0.0.1", "examples/scene.json")):
        assert isinstance(cell, RobotCell)
        assert pickle.loads(pickle.dumps(cell)) == cell
    assert SimCell().arm == "panda" and not SimCell().loop_children and SimCell().interactive
    franka = FrankaCell("h", "s")
    assert franka.arm == "fr3" and franka.loop_children and not franka.interactive  # a gripper process, no camera
