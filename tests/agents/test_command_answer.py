"""Reading a command agent's answer in both shapes: ours and the authors' released one, converted in one place."""

from __future__ import annotations

import json

import pytest

from famhri_rt.agents.command_answer import read_analysis
from famhri_rt.agents.contracts import DEFAULT_CATEGORIES
from famhri_rt.agents.language.grounding import Grounder
from famhri_rt.agents.text_words import words_from_text

WORDS = words_from_text("please put the apple there on the table then pour the mug on it")
GROUND = Grounder(DEFAULT_CATEGORIES)  # the lexicon alone: no model needed here


def read(value) -> object:
    return read_analysis(json.dumps(value) if not isinstance(value, str) else value, WORDS, DEFAULT_CATEGORIES, GROUND)


def test_ours_fills_the_word_windows_and_fixes_a_wrong_index():
    a = read({"targets": [{"word": "apple", "index": 2, "noun": "apple", "category": "fruit", "kind": "object"},
                          {"word": "there", "index": 4, "noun": None, "category": "table", "kind": "position"},
                          {"word": "it", "index": 12, "noun": None, "category": "fruit", "kind": "object", "same_as": 0}]})
    assert [(t.word, t.index, t.start, t.end, t.same_as) for t in a.targets] == [
        ("apple", 3, 1.3, 1.55, None), ("there", 4, 1.6, 1.85, None), ("it", 13, 4.3, 4.55, 0)]


def test_ours_maps_plurals_names_and_unknowns_into_the_scene_categories():
    a = read({"targets": [{"word": "apple", "category": "apples", "kind": "object"},
                          {"word": "mug", "category": "mug", "kind": "object"},
                          {"word": "there", "category": "other object"}]})
    assert [(t.category, t.kind) for t in a.targets] == [("fruit", "object"), ("cup", "object"), ("stuff", "object")]


@pytest.mark.parametrize("value,why", [
    ({"targets": [{"word": "banana", "category": "fruit", "kind": "object"}]}, "not a word of the command"),
    ({"targets": [{"word": "apple", "category": "fruit", "kind": "object"},
                  {"word": "it", "category": "fruit", "kind": "object", "same_as": 1}]}, "same_as"),
    ({"targets": "apple"}, "must be a list"),
    ({"steps": []}, "expected"),
    ("no JSON at all", "FAM002"),
])
def test_ours_bad_answers_say_what_is_wrong(value, why):
    got = read(value)
    assert isinstance(got, str) and why in got


def test_the_authors_shape_with_their_categories_and_lexemes():
    a = read({"words": ["apple", "there", "mug"], "object_name": ["apple", "table", "other object"],
              "lexeme": ["object", "position", "object"]})
    assert [(t.word, t.index, t.noun, t.category, t.kind, t.same_as) for t in a.targets] == [
        ("apple", 3, "apple", "fruit", "object", None), ("there", 4, None, "table", "position", None),
        ("mug", 11, "mug", "stuff", "object", None)]


def test_the_authors_shape_in_prose_and_its_errors():
    text = 'Sure! {"words": ["it"], "object_name": ["stuff"], "lexeme": ["object"]} Hope it helps.'
    assert read(text).targets[0].index == 13
    bad = read({"words": ["apple", "there"], "object_name": ["apple"], "lexeme": ["object", "position"]})
    assert isinstance(bad, str) and "one item per target" in bad
    bad = read({"words": ["apple"], "object_name": ["apple"], "lexeme": ["thing"]})
    assert isinstance(bad, str) and "lexeme[0]" in bad
