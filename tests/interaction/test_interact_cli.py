"""``famhri interact`` on bad input: exit 2, one line on stderr naming the problem, and nothing else.

Every case fails before the synthetic user or the arm does anything: the
trial's simulation step (``famhri_rt.trial._attempt``) is replaced by one that
fails the test if it is ever reached. The agents (the embedded model, about
5 s to load) are built once for the session; one test builds them through
the CLI itself. A recording whose words file cannot be read raises a
:class:`~famhri_rt.gaze.errors.GazeFormatError` naming the file.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from famhri_rt.cli import main
from famhri_rt.gaze.errors import GazeFormatError
from famhri_rt.interaction import load_recording

S3_IDS = "cup_1, cup_2, fruit_1, fruit_2, plate_1, plate_2"
SAY = "put this on that plate"


def _guard(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    """Make the trial's simulation step fail the test if it is ever reached; returns its calls."""
    import famhri_rt.trial as trial

    reached: list[object] = []

    def attempt(*args: object, **kwargs: object) -> None:
        reached.append(args)
        raise AssertionError("the simulation started on bad input")

    monkeypatch.setattr(trial, "_attempt", attempt)
    return reached


@pytest.fixture
def no_simulation(monkeypatch: pytest.MonkeyPatch, agents) -> list[object]:
    """The session's agents for the CLI, and a trial that must never reach its simulation step."""
    import famhri_rt.trial as trial

    monkeypatch.setattr(trial, "Agents", lambda *a, **k: agents)
    return _guard(monkeypatch)


def _interact(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(["interact", "--scenario", "S3", "--seed", "4", *args])
    out, err = capsys.readouterr()
    return code, out, err


def _bad(capsys: pytest.CaptureFixture[str], reached: list[object], args: list[str], *words: str) -> str:
    code, out, err = _interact(capsys, *args)
    assert code == 2, (out, err)
    assert out == ""  # nothing else: no stages, no result
    assert err.startswith("famhri interact: ") and err.count("\n") == 1, err
    for w in words:
        assert w in err, err
    assert reached == []
    return err


def test_an_unknown_object_in_look_is_named_with_the_scenes_ids(capsys: pytest.CaptureFixture[str],
                                                                monkeypatch: pytest.MonkeyPatch,
                                                                tmp_path: Path) -> None:
    """Through the real agents' construction (the model load), and with --out: no episode appears."""
    reached = _guard(monkeypatch)
    out_dir = tmp_path / "episodes"
    _bad(capsys, reached, ["--say", SAY, "--look", "fruit_9", "--look", "plate_2", "--out", str(out_dir)],
         "--look 1: unknown object 'fruit_9'", f"the scene has {S3_IDS}")
    assert not out_dir.exists() or not any(out_dir.iterdir())


@pytest.mark.parametrize("looks, words", [
    (["fruit_1", "plate_9"], ["--look 2: unknown object 'plate_9'"]),
    (["fruit_1", "table:0.5"], ["'table:0.5'", "table:X,Y in metres"]),
    (["fruit_1", "table:a,b"], ["table:X,Y in metres"]),
    ([], ["give one --look per target"]),
])
def test_bad_looks(capsys: pytest.CaptureFixture[str], no_simulation: list[object], looks: list[str],
                   words: list[str]) -> None:
    args = ["--say", SAY]
    for lk in looks:
        args += ["--look", lk]
    _bad(capsys, no_simulation, args, *words)


@pytest.mark.parametrize("say, looks, words", [
    (SAY, ["fruit_1"], ["names 2 target(s) ('this', 'plate')", "give one --look for each", "(got 1)"]),
    (SAY, ["fruit_1", "plate_2", "cup_1"], ["names 2 target(s)", "(got 3)"]),
    # "it" is the fruit again (same_as): three looks, not four
    ("put the fruit on the plate then pour something from the cup on it", ["fruit_1", "plate_2", "cup_1", "fruit_1"],
     ["names 3 target(s) ('fruit', 'plate', 'cup')", "(got 4)"]),
    ("pick up that cup", ["cup_1", "cup_2"], ["names 1 target(s) ('cup')", "(got 2)"]),
])
def test_more_or_fewer_looks_than_targets(capsys: pytest.CaptureFixture[str], no_simulation: list[object], say: str,
                                          looks: list[str], words: list[str]) -> None:
    args = ["--say", say]
    for lk in looks:
        args += ["--look", lk]
    _bad(capsys, no_simulation, args, *words)


@pytest.mark.parametrize("expect, words", [
    ("onto:fruit_1,plate_2", ["expectation 'onto:fruit_1,plate_2'", "KIND one of on, at"]),
    ("on:fruit_1", ["on takes 2 object id(s)"]),
    ("on:fruit_1,plate_9", ["unknown object 'plate_9'", f"the scene has {S3_IDS}"]),
    ("at:fruit_1,0.5,far", ["0.5, far must be numbers"]),
])
def test_a_bad_expectation(capsys: pytest.CaptureFixture[str], no_simulation: list[object], expect: str,
                           words: list[str]) -> None:
    _bad(capsys, no_simulation, ["--say", SAY, "--look", "fruit_1", "--look", "plate_2", "--expect", expect], *words)


def test_bad_user_options(capsys: pytest.CaptureFixture[str], no_simulation: list[object]) -> None:
    _bad(capsys, no_simulation, ["--say", SAY, "--look", "fruit_1", "--look", "plate_2", "--rate", "0"],
         "rate_hz 0.0 must be in (0, 1000]")


def test_a_conflict_index_outside_the_looks_stops_before_the_interaction(capsys: pytest.CaptureFixture[str],
                                                                        monkeypatch: pytest.MonkeyPatch, agents) -> None:
    """``--neighbour 5`` with two looks: the synthetic user refuses it before anything runs."""
    import famhri_rt.trial as trial
    from famhri_rt.interaction import Interaction

    ran: list[object] = []
    monkeypatch.setattr(trial, "Agents", lambda *a, **k: agents)
    monkeypatch.setattr(Interaction, "run", lambda self, *a: ran.append(a))
    _bad(capsys, ran, ["--say", SAY, "--look", "fruit_1", "--look", "plate_2", "--neighbour", "5"],
         "C4 look index 5 is outside the 2 looks")


def test_an_unknown_scenario_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["interact", "--scenario", "S9", "--say", SAY, "--look", "fruit_1"])
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    assert out == "" and "invalid choice: 'S9'" in err


# --- a recording that cannot be read ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def recording_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """The text of a synthetic user's four recording files (S3 seed 4, no rendering)."""
    from famhri_rt.sim.user.options import FILES
    from famhri_rt.sim.user.user import make_user, write_recording
    from famhri_rt.sim.world import build_world

    folder = tmp_path_factory.mktemp("rec")
    write_recording(make_user(build_world("S3", 4), SAY, ["fruit_1", "plate_2"], [1, 4], seed=0), folder)
    return {k: (folder / FILES[k]).read_text(encoding="utf-8") for k in ("gaze", "trajectory", "calibration", "words")}


def _folder(tmp_path: Path, files: dict[str, str], **replace: str) -> Path:
    from famhri_rt.sim.user.options import FILES

    for kind, text in {**files, **replace}.items():
        (tmp_path / FILES[kind]).write_text(text, encoding="utf-8")
    return tmp_path


def test_the_recording_reads_back(tmp_path: Path, recording_files: dict[str, str]) -> None:
    rec = load_recording(_folder(tmp_path, recording_files))
    assert [w.text for w in rec.words] == SAY.split() and len(rec.gaze) > 0


@pytest.mark.parametrize("words, line, message", [
    ("word,start,end\nput,0.3,0.5\nthis,soon,0.8\n", 3, "start"),
    ("word,start,end\nput,0.3,0.5\nthis,0.6\n", 3, None),
    ("put;0.3\n", 1, "word,start,end"),
])
def test_a_corrupt_words_file_raises_naming_the_file(tmp_path: Path, recording_files: dict[str, str], words: str,
                                                     line: int, message: str | None) -> None:
    folder = _folder(tmp_path, recording_files, words=words)
    with pytest.raises(GazeFormatError) as err:
        load_recording(folder)
    path = str(folder / "words.csv")
    assert err.value.path == path
    assert str(err.value).startswith(f"{path}:{line}:")
    if message:
        assert message in str(err.value)


def test_a_corrupt_gaze_file_raises_naming_the_file(tmp_path: Path, recording_files: dict[str, str]) -> None:
    lines = recording_files["gaze"].splitlines(keepends=True)
    folder = _folder(tmp_path, recording_files, gaze="".join(lines[:2]) + "garbage\n" + "".join(lines[3:]))
    with pytest.raises(GazeFormatError) as err:
        load_recording(folder)
    assert err.value.path == str(folder / "eye_gaze.csv") and str(err.value).startswith(f"{folder / 'eye_gaze.csv'}:3:")


def test_a_missing_words_file_names_the_folder_and_the_names_looked_for(tmp_path: Path,
                                                                       recording_files: dict[str, str]) -> None:
    folder = _folder(tmp_path, recording_files)
    (folder / "words.csv").unlink()
    with pytest.raises(FileNotFoundError) as err:
        load_recording(folder)
    assert str(folder) in str(err.value) and "words.csv" in str(err.value) and "words.json" in str(err.value)
