"""Word-timestamp readers: faster-whisper JSON, the paper's CSV, AEA speech.csv."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from famhri_rt.gaze import GazeFormatError, Word, read_whisper_json, read_words, read_words_csv

WHISPER = [
    {"start": 0.0, "end": 1.2, "text": " Put this on that plate.",
     "words": [{"start": 0.0, "end": 0.3, "word": " Put", "probability": 0.98},
               {"start": 0.3, "end": 0.5, "word": " this", "probability": 0.95},
               {"start": 0.5, "end": 0.6, "word": " on", "probability": 0.9},
               {"start": 0.6, "end": 0.8, "word": " that", "probability": 0.9},
               {"start": 0.8, "end": 1.2, "word": " plate.", "probability": 0.7}]},
    {"start": 1.3, "end": 1.9, "text": " I'm hungry!",
     "words": [{"start": 1.3, "end": 1.5, "word": " I'm", "probability": 0.8},
               {"start": 1.5, "end": 1.9, "word": " hungry!", "probability": 0.6}]},
]


def test_whisper_json_words_lose_spaces_and_punctuation(tmp_path: Path) -> None:
    p = tmp_path / "speech.json"
    p.write_text(json.dumps(WHISPER, indent=2))
    words = read_whisper_json(p)
    assert [w.text for w in words] == ["Put", "this", "on", "that", "plate", "I'm", "hungry"]
    assert words[4] == Word(text="plate", start_s=0.8, end_s=1.2, confidence=0.7, raw=" plate.")
    q = tmp_path / "wrapped.json"
    q.write_text(json.dumps({"language": "en", "segments": WHISPER}))
    assert read_words(q) == words


def test_whisper_json_errors_say_where(tmp_path: Path) -> None:
    bad = [dict(WHISPER[0]), {"start": 1.3, "end": 1.9, "text": " x", "words": [{"start": 2.0, "end": 1.0, "word": " x"}]}]
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(bad, indent=2))
    with pytest.raises(GazeFormatError) as err:
        read_whisper_json(p)
    assert "segment 1, word 0" in str(err.value) and err.value.line == p.read_text().splitlines().index("  {", 2) + 1
    no_words = tmp_path / "nowords.json"
    no_words.write_text(json.dumps([{"start": 0, "end": 1, "text": "hi"}]))
    with pytest.raises(GazeFormatError, match="word_timestamps"):
        read_whisper_json(no_words)
    broken = tmp_path / "broken.json"
    broken.write_text('[\n  {"start": 0,\n')
    with pytest.raises(GazeFormatError) as err:
        read_whisper_json(broken)
    assert err.value.line is not None


def test_paper_csv_with_and_without_header(tmp_path: Path) -> None:
    a = tmp_path / "a.csv"
    a.write_text("word,start,end\nput,0.10,0.32\nthis,0.32,0.55\n")
    b = tmp_path / "b.csv"
    b.write_text("put,0.10,0.32\nthis,0.32,0.55\n")
    assert read_words_csv(a) == read_words(b) == [Word("put", 0.10, 0.32, None, "put"), Word("this", 0.32, 0.55, None, "this")]
    c = tmp_path / "c.csv"
    c.write_text("word,start,end\nput,0.10,0.32\nthis,zero,0.55\n")
    with pytest.raises(GazeFormatError) as err:
        read_words(c)
    assert err.value.line == 3
