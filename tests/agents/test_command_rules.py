"""The command agent's rules on the embedded backend: targets, gaze words, categories, kinds, repeats."""

from __future__ import annotations

import pytest


def summary(analysis):
    """(word, category, kind, same_as) per entry."""
    return [(t.word, t.category, t.kind, t.same_as) for t in analysis.targets]


def test_named_targets_in_order_with_their_word_windows(analyse):
    a = analyse("please put the ripe mango on the plate")
    assert summary(a) == [("mango", "fruit", "object", None), ("plate", "plate", "object", None)]
    mango = a.targets[0]
    assert (mango.index, mango.noun) == (4, "mango")
    assert (mango.start, mango.end) == pytest.approx((0.4 + 4 * 0.3, 0.4 + 4 * 0.3 + 0.25))


def test_bare_pronouns_are_stuff_and_places_are_table_positions(analyse):
    assert summary(analyse("put this there")) == [("this", "stuff", "object", None), ("there", "table", "position", None)]
    assert summary(analyse("put that here on the table")) == [("that", "stuff", "object", None),
                                                              ("here", "table", "position", None)]
    a = analyse("put the cup down on the table")
    assert summary(a) == [("cup", "cup", "object", None), ("table", "table", "position", None)]
    assert a.targets[0].noun == "cup" and a.targets[1].noun == "table"


def test_it_after_a_put_is_the_object_that_was_put(analyse):
    a = analyse("put the fruit on the plate then pour the cup on it")
    assert summary(a) == [("fruit", "fruit", "object", None), ("plate", "plate", "object", None),
                          ("cup", "cup", "object", None), ("it", "fruit", "object", 0)]
    assert a.targets[3].noun is None


def test_it_and_them_repeat_the_earlier_patient(analyse):
    a = analyse("grab this and lift it up 5 cm then turn it 30 degrees")
    assert [t.same_as for t in a.targets] == [None, 0, 0]
    b = analyse("pick up the mango and the apple and put them on the plate")
    assert summary(b)[2:4] == [("them", "fruit", "object", 0), ("them", "fruit", "object", 1)]


def test_repeated_nouns_merge_unless_other(analyse):
    a = analyse("put the mango on the plate then put the apple on the plate")
    assert [t.same_as for t in a.targets] == [None, None, None, 1]
    b = analyse("put the mango on the plate then the apple on the other plate")
    assert [t.same_as for t in b.targets] == [None, None, None, None]
    c = analyse("put the mango on the plate then pour the cup on the fruit")
    assert c.targets[-1].same_as == 0


def test_plural_mentions_give_one_entry_per_object_on_one_word(analyse):
    a = analyse("put these two on the plate")
    assert summary(a) == [("these", "stuff", "object", None), ("these", "stuff", "object", None),
                          ("plate", "plate", "object", None)]
    b = analyse("the fruits are in the wrong places")
    assert summary(b) == [("fruits", "fruit", "object", None)] * 2


def test_an_indefinite_antecedent_gives_its_category_to_this(analyse):
    a = analyse("I'm hungry, I want some fruit, I think this is better, I want to eat with the plate")
    assert summary(a) == [("this", "fruit", "object", None), ("plate", "plate", "object", None)]
    assert a.targets[0].noun == "fruit"


def test_the_other_one_takes_the_category_of_the_named_object(analyse):
    a = analyse("put this fruit on the plate and the other one on the other plate")
    assert summary(a) == [("fruit", "fruit", "object", None), ("plate", "plate", "object", None),
                          ("one", "fruit", "object", None), ("plate", "plate", "object", None)]


@pytest.mark.parametrize("noun,category", [("mug", "cup"), ("glass", "cup"), ("mango", "fruit"), ("apple", "fruit"),
                                           ("dish", "plate"), ("tumbler", "cup"), ("pineapple", "fruit"),
                                           ("strawberry", "fruit"), ("platter", "plate"), ("rook", "pawn")])
def test_nouns_ground_into_scene_categories(analyse, noun, category):
    a = analyse(f"pick up the {noun}")
    assert summary(a) == [(noun, category, "object", None)]


def test_compound_names_and_embedding_only_names(analyse):
    a = analyse("could you place the dragon fruit on the dish please")
    assert (a.targets[0].noun, a.targets[0].category) == ("dragon fruit", "fruit")
    b = analyse("pick up the chess piece")
    assert b.targets[0].category == "pawn"


@pytest.mark.parametrize("text", ["pick up the spoon", "give me the phone", "thank you", "it is a nice day"])
def test_things_that_are_no_scene_object_are_no_target(analyse, text):
    assert analyse(text).targets == []


def test_liquids_are_not_targets_but_their_cup_is(analyse):
    a = analyse("I want to eat this using the plate, some cream from the cup on it would be better")
    assert summary(a) == [("this", "stuff", "object", None), ("plate", "plate", "object", None),
                          ("cup", "cup", "object", None), ("it", "stuff", "object", 0)]


def test_only_scene_categories_are_grounded(analyse):
    a = analyse("put the mango on the plate", categories=["cup", "plate"])
    assert summary(a) == [("plate", "plate", "object", None)]


def test_non_referential_words_are_skipped(analyse):
    assert summary(analyse("I think that this is the one")) == [("this", "stuff", "object", None)]
    assert summary(analyse("there is a mug, pick it up")) == [("mug", "cup", "object", None), ("it", "cup", "object", 0)]


def test_there_after_a_destination_locates_it_and_is_no_second_place(analyse):
    assert summary(analyse("move this one onto the plate over there")) == [("one", "stuff", "object", None),
                                                                          ("plate", "plate", "object", None)]
    assert summary(analyse("put it over there")) == [("it", "stuff", "object", None), ("there", "table", "position", None)]
