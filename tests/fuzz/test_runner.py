"""The fuzz runner: deterministic inputs, verdicts, saved failures that replay."""

from __future__ import annotations

import random

from famhri_rt.fuzz import Target, all_targets, feed_one, input_of, run_target
from famhri_rt.fuzz.workspace import Workspace


class FakeReaderError(ValueError):
    """The documented error of the fake reader below."""


def _fake_feed(data: bytes, ws: Workspace) -> str:
    """A fake reader (the runner's own test needs one that fails on purpose): b'E' -> clear error, b'X' -> bug."""
    if data.startswith(b"E"):
        raise FakeReaderError("line 1: bad")
    if data.startswith(b"X"):
        return {}["missing"]  # a KeyError: a traceback
    if data.startswith(b"Q"):
        raise FakeReaderError("")  # a documented type without a message is not a clear error
    return "answer"


FAKE = Target("fake", "a reader that fails on purpose", lambda rng: rng.choice((b"E", b"X", b"ok", b"Q")), _fake_feed,
              errors=(FakeReaderError,), suffix=".in")


def test_the_same_seed_gives_the_same_inputs() -> None:
    t = all_targets()["plan"]
    assert [input_of(t, 3, i) for i in range(20)] == [input_of(t, 3, i) for i in range(20)]
    assert [input_of(t, 3, i) for i in range(20)] != [input_of(t, 4, i) for i in range(20)]


def test_verdicts_answer_error_traceback() -> None:
    ws = Workspace()
    try:
        assert feed_one(FAKE, b"ok", ws).kind == "answer"
        assert feed_one(FAKE, b"E", ws).kind == "error"
        assert feed_one(FAKE, b"X", ws).kind == "traceback"
        assert feed_one(FAKE, b"Q", ws).kind == "traceback"
    finally:
        ws.close()


def test_failing_inputs_are_saved_with_a_replay_note(tmp_path) -> None:
    stats = run_target(FAKE, 40, seed=1, out=tmp_path)
    assert stats.inputs == 40 and stats.tracebacks > 0 and stats.errors > 0 and stats.answers > 0
    assert len(stats.saved) == stats.tracebacks
    saved = tmp_path / "fake"
    first = sorted(saved.glob("*.txt"))[0]
    assert "replay: python benchmarks/fuzz.py --target fake --replay" in first.read_text()
    data = (saved / first.name[: -len(".txt")]).read_bytes()
    ws = Workspace()
    try:
        assert feed_one(FAKE, data, ws).kind == "traceback"
    finally:
        ws.close()


def test_every_target_accepts_its_own_good_seed() -> None:
    """A seed input as is (the first of the mixture's parts) must not be a traceback for any target."""
    ws = Workspace()
    try:
        for name, t in all_targets().items():
            if name == "command":
                continue  # needs the model: covered by the slow 2,000-input test
            for i in range(30):
                v = feed_one(t, t.generate(random.Random(i)), ws, trace_memory=False)
                assert v.kind != "traceback", (name, v.detail)
    finally:
        ws.close()
