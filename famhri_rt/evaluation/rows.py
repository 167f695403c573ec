"""The paper's 21 per-command rows and its 4 scenario protocols as :class:`~.templates.Template` s.

Rows (SPEC.md per-command table, paper success % and interaction time s):
8 with the objects named, 8 with "this"/"that" in their place, 5 fuzzy (no
action verb the robot knows, or "show"). Scenario protocols (the paper's
comparison table: S1 96 % 1.8 s, S2 100 % 1.3 s, S3 94 % 2.2 s, S4 92 % 5.9 s):

- ``S1``: nine similar pawns; the user says "pick up this pawn", "grab this", ...
  and gaze alone tells which;
- ``S2``: pick one object (a cup or a fruit) by name;
- ``S3``: put an object (a cup or a fruit) on a plate;
- ``S4``: put a fruit on a plate, then pour from a cup onto it.

Every instance's looks follow the command agent's distinct targets in order
(checked by ``tests/evaluation/test_templates.py``).
"""

from __future__ import annotations

from .templates import Draw, Instance, Maker, Template


def _pick(d: Draw, say: str) -> Instance:
    x = d.graspable()
    return Instance(say.format(x=d.name(x)), [x], d.expect(f"held:{x}"))


def _pawn(d: Draw, say: str) -> Instance:
    x = d.ids("pawn")[0]
    return Instance(say, [x], d.expect(f"held:{x}"))


def _put(d: Draw, say: str) -> Instance:
    x = d.graspable()
    p = d.ids("plate")[0]
    return Instance(say.format(x=d.name(x), p=d.name(p)), [x, p], d.expect(f"on:{x},{p}"))


def _pour(d: Draw, say: str) -> Instance:
    f, p, c = d.ids("fruit")[0], d.ids("plate")[0], d.ids("cup")[0]
    return Instance(say.format(f=d.name(f), p=d.name(p), c=d.name(c)), [f, p, c],
                    d.expect(f"on:{f},{p}", f"poured:{c},{f}", f"held:{c}"))


def _there(d: Draw, say: str) -> Instance:
    x = d.graspable()
    xy = d.spot(x)
    return Instance(say.format(x=d.name(x)), [x, xy], d.expect(f"at:{x},{xy[0]},{xy[1]}"))


def _two_on_one(d: Draw, say: str) -> Instance:
    a, b = d.ids("fruit", 2)
    p = d.ids("plate")[0]
    na, nb = d.names(a, b)
    return Instance(say.format(a=na, b=nb, p=d.name(p)), [a, b, p], d.expect(f"on:{a},{p}", f"on:{b},{p}"))


def _one_on_each(d: Draw, say: str) -> Instance:
    a, b = d.ids("fruit", 2)
    p, q = d.ids("plate", 2)
    na, nb = d.names(a, b)
    other = f"the other {d.name(q)}"  # a second "the plate" would be a repeat of the first
    return Instance(say.format(a=na, b=nb, p=d.name(p), q=other), [a, p, b, q],
                    d.expect(f"on:{a},{p}", f"on:{b},{q}"))


def _lift_turn(d: Draw, say: str) -> Instance:
    x = d.graspable()
    cm, cm_text = d.number(5, 15)
    deg, deg_text = d.number(30, 90, 5)
    unit = "cm" if cm_text.isdigit() and d.rng.random() < 0.5 else "centimetres"
    text = say.format(x=d.name(x), d=f"{cm_text} {unit}", a=deg_text)
    return Instance(text, [x], d.expect(f"held:{x}", f"moved:{x},{cm / 100},0,0", f"turned:{x},{deg}"))


def _show(d: Draw, say: str, kinds: tuple[str, ...]) -> Instance:
    x = d.pick([o.id for o in d.scene.objects if o.category in kinds])
    return Instance(say.format(x=d.name(x)), [x], d.expect(f"tcp_at:{x}"))


def _eat(d: Draw, say: str) -> Instance:
    f, p = d.ids("fruit")[0], d.ids("plate")[0]
    return Instance(say.format(f=d.name(f), p=d.name(p)), [f, p], d.expect(f"on:{f},{p}"))


def _T(key: str, scenario: str, style: str, text: str, success: float, time_s: float | None,  # noqa: N802
       make: Maker) -> Template:
    """A template: key, scenario, style (rule|fuzzy), the paper's wording, success (%) and time (s), the maker."""
    return Template(key, scenario, style, text, success, time_s, make)  # type: ignore[arg-type]


ROWS: tuple[Template, ...] = (
    # with the referred object named
    _T("pick_named", "S2", "rule", "pick up the <object>", 100, 1.3, lambda d: _pick(d, "pick up the {x}")),
    _T("grab_pieces_S1", "S1", "rule", "grab the pieces (S1)", 96, 1.8,
       lambda d: _pawn(d, "grab the " + d.pick(("piece", "pawn", "chess piece")))),
    _T("put_on_plate", "S3", "rule", "put the <object> on the <plate>", 100, 2.2,
       lambda d: _put(d, "put the {x} on the {p}")),
    _T("put_then_pour", "S4", "rule", "put the <object> on the <plate> then pour something from the <cup> on it", 94, 5.9,
       lambda d: _pour(d, "put the {f} on the {p} then pour something from the {c} on it")),
    _T("put_this_there_named", "S3", "rule", "put this <object> <there>", 89, 2.5,
       lambda d: _there(d, "put this {x} there")),
    _T("two_on_one_plate", "S3", "rule", "put the <object1> and <object2> on the <plate>", 92, 3.8,
       lambda d: _two_on_one(d, "put the {a} and the {b} on the {p}")),
    _T("one_on_each_plate", "S3", "rule", "put the <object1> on the <plate1> then put the <object2> on the <plate2>",
       90, 6.1, lambda d: _one_on_each(d, "put the {a} on the {p} then put the {b} on {q}")),
    _T("lift_and_turn_named", "S2", "rule", "grab the <object> and lift up for <distance> then turn it for <angle> degrees",
       96, 8.3, lambda d: _lift_turn(d, "grab the {x} and lift up for {d} then turn it for {a} degrees")),
    # with "this"/"that" instead of names
    _T("pick_this", "S2", "rule", "pick up this", 100, 1.1, lambda d: _pick(d, "pick up this")),
    _T("grab_this_S1", "S1", "rule", "grab this (S1)", 87, 0.8,
       lambda d: _pawn(d, "grab this")),
    _T("put_this_on_that", "S3", "rule", "put this on that", 98, 1.7, lambda d: _put(d, "put this on that")),
    _T("this_that_pour", "S4", "rule", "put this on that then pour something from this on it", 96, 4.2,
       lambda d: _pour(d, "put this on that then pour something from this on it")),
    _T("put_this_there", "S3", "rule", "put this <there>", 93, 1.9, lambda d: _there(d, "put this there")),
    _T("this_and_this_on_that", "S3", "rule", "put this and this on that", 96, 3.1,
       lambda d: _two_on_one(d, "put this and this on that")),
    _T("this_on_this_then_that", "S3", "rule", "put this on this then put this on that", 92, 4.2,
       lambda d: _one_on_each(d, "put this on this then put this on that")),
    _T("lift_and_turn_this", "S2", "rule", "grab this and lift it up for <distance> then turn it for <angle> degrees",
       95, 7.9, lambda d: _lift_turn(d, "grab this and lift it up for {d} then turn it for {a} degrees")),
    # fuzzy
    _T("show_me_named", "S2", "fuzzy", "show me the <object>", 96, 1.6,
       lambda d: _show(d, "show me the {x}", ("cup", "fruit", "plate"))),
    _T("show_me_that", "S2", "fuzzy", "show me <that>", 94, 1.4,
       lambda d: _show(d, "show me that", ("cup", "fruit", "plate"))),
    _T("eat_this_with_plate", "S3", "fuzzy", "I want to eat <this> with the <plate>", 93, None,
       lambda d: _eat(d, "I want to eat this with the {p}")),
    _T("hungry", "S3", "fuzzy", "I'm hungry, I want some <fruit>, I think this is better, I want to eat with the <plate>",
       91, 8.3, lambda d: _eat(d, "I'm hungry, I want some {f}, I think this is better, I want to eat with the {p}")),
    _T("eat_with_cream", "S4", "fuzzy", "I want to eat this using the <plate>, some cream from the <cup> on it would be better",
       83, 9.2, lambda d: _pour(d, "I want to eat this using the {p}, some cream from the {c} on it would be better")),
)

_S1 = ("pick up this pawn", "grab this", "grab that piece", "pick up the pawn", "grab the chess piece",
       "please pick up this one")
_S2 = ("pick up the {x}", "grab the {x}", "please pick up the {x}", "take the {x}")
_S3 = ("put the {x} on the {p}", "place the {x} on the {p}", "put the {x} onto the {p}", "please put the {x} on the {p}")
_S4 = ("put the {f} on the {p} then pour something from the {c} on it",
       "place the {f} on the {p} then pour something from the {c} over it",
       "put the {f} on the {p} and then pour some cream from the {c} on it")

SCENARIOS: tuple[Template, ...] = (
    _T("S1", "S1", "rule", "pick the pawn the user means among nine", 96, 1.8, lambda d: _pawn(d, d.pick(_S1))),
    _T("S2", "S2", "rule", "pick one object", 100, 1.3, lambda d: _pick(d, d.pick(_S2))),
    _T("S3", "S3", "rule", "put an object on a plate", 94, 2.2, lambda d: _put(d, d.pick(_S3))),
    _T("S4", "S4", "rule", "put a fruit on a plate, then pour from a cup onto it", 92, 5.9,
       lambda d: _pour(d, d.pick(_S4))),
)

#: Every template by key.
TEMPLATES: dict[str, Template] = {t.key: t for t in ROWS + SCENARIOS}
