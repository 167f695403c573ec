"""``famhri serve``'s robot options are read as ``famhri run-plan`` reads them, and every usage error exits 2
before anything starts (no loop process, no robot connection)."""

from __future__ import annotations

from pathlib import Path

import pytest

from famhri_rt.cli import main

ROOT = Path(__file__).resolve().parents[2]
SCENE = str(ROOT / "examples" / "scene.json")


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "franka:127.0.0.1", "--arm", "panda", "--scene", SCENE], "cannot drive a Panda"),
    (["--robot", "sim", "--arm", "fr3"], "--arm fr3 needs --robot franka:HOST"),
    (["--robot", "ur5"], "--robot must be sim or franka:HOST"),
    (["--robot", "franka:127.0.0.1"], "needs --scene SCENE.json"),
    (["--robot", "franka:127.0.0.1", "--scene", SCENE, "--scenario", "S1"], "--scenario and --seed"),
    (["--robot", "franka:127.0.0.1", "--scene", "/nonexistent/scene.json"], "cannot read scene"),
    (["--scene", SCENE], "--scene is the Franka's scene file"),
])
def test_a_bad_robot_choice_exits_2_naming_the_option(argv: list[str], message: str, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["serve", "--episodes", str(tmp_path / "episodes"), *argv]) == 2
    assert message in capsys.readouterr().err


def test_the_cells_the_options_name(tmp_path: Path) -> None:
    from famhri_rt.cli import build_parser
    from famhri_rt.commands.serve import robot_cell
    from famhri_rt.robots.franka_cell import FrankaCell
    from famhri_rt.sim.daemon_cell import SimCell

    parse = build_parser().parse_args
    assert robot_cell(parse(["serve"])) == SimCell("S3", 1)
    assert robot_cell(parse(["serve", "--scenario", "S1", "--seed", "7"])) == SimCell("S1", 7)
    cell = robot_cell(parse(["serve", "--robot", "franka:10.0.0.2", "--scene", SCENE, "--realtime-config", "enforce"]))
    assert cell == FrankaCell("10.0.0.2", SCENE, realtime="enforce", arm="fr3")
