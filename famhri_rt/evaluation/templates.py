"""Command templates of the paper's evaluation: what the synthetic user says, looks at and means.

A :class:`Template` is one row of the paper's per-command table (SPEC.md,
appendix: 8 rows by name, 8 with "this"/"that", 5 fuzzy; :data:`ROWS` in
:mod:`.rows`) or one scenario protocol (S1-S4, :data:`SCENARIOS` in
:mod:`.rows`). For a scene and a random generator it gives an
:class:`Instance`:

- ``say``: the text, object names varied (mango/apple/fruit, mug/cup/glass,
  plate/dish, pawn/piece), distances 5-15 cm and angles 30-90 degrees (digits or
  words) for the lift-and-turn rows;
- ``looks``: what the user means, one per target without ``same_as`` in the
  order the command agent lists them: an object id, or a table point (x, y) in
  m (base frame) inside the placing area and clear of every footprint by 5 cm
  (:meth:`Draw.spot`); objects of the right
  category, drawn at random, distinct where the command needs two;
- ``expect``: the effects meant (:mod:`famhri_rt.interaction.expectations`):
  put X on Y -> ``on:X,Y``; pour from C onto X -> ``poured:C,X`` and ``held:C``;
  pick up X -> ``held:X``; show me X -> ``tcp_at:X``; lift by d, turn by a ->
  ``held:X``, ``moved:X,d,0,0`` (up, right, forward m), ``turned:X,a``;
  put this there -> ``at:X,x,y``.

:func:`problems` checks an instance against a command agent (the number of
distinct targets equals the number of looks, and their categories fit).
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np

from famhri_rt.agents import STUFF, TABLE, CommandAgent, request_of
from famhri_rt.agents.text_words import words_from_text
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import initial_state
from famhri_rt.effects import Effect
from famhri_rt.interaction.expectations import parse_expect
from famhri_rt.skills.free_spot import free_spot
from famhri_rt.skills.placement import footprint_radius

Look = str | tuple[float, float]

#: Where table points are drawn (m, base frame): the scenarios' placing area (``sim/table.py``) and reach.
PLACE_X: tuple[float, float] = (0.28, 0.74)
PLACE_Y: tuple[float, float] = (-0.44, 0.44)
REACH: tuple[float, float] = (0.36, 0.70)
Style = Literal["rule", "fuzzy"]

#: Spoken names of each category ("piece" and "chess piece" ground to pawns).
NAMES: dict[str, tuple[str, ...]] = {"fruit": ("mango", "apple", "fruit"), "cup": ("mug", "cup", "glass"),
                                     "plate": ("plate", "dish"), "pawn": ("pawn", "piece", "chess piece")}
#: Names for two objects of one category named in one command: "the fruit" after "the mango" is a repeat.
PAIR_NAMES: dict[str, tuple[str, ...]] = {"fruit": ("mango", "apple", "peach"), "cup": ("mug", "cup", "glass")}

_ONES = ("zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen").split()
_TENS = {3: "thirty", 4: "forty", 5: "fifty", 6: "sixty", 7: "seventy", 8: "eighty", 9: "ninety"}


def number_words(n: int) -> str:
    """``n`` (0-15 or 30-99) in words: ``twelve``, ``forty five``."""
    if n <= 15:
        return _ONES[n]
    tens, ones = divmod(n, 10)
    return _TENS[tens] + (f" {_ONES[ones]}" if ones else "")


@dataclass(frozen=True)
class Instance:
    """One command as the user says it, what it looks at (ids or table points, m) and the effects it means."""

    say: str
    looks: list[Look]
    expect: list[Effect]


class Draw:
    """Random choices of one instance: objects, names, numbers and free table points of ``scene``."""

    def __init__(self, scene: Scene, rng: np.random.Generator) -> None:
        self.scene, self.rng = scene, rng

    def pick(self, options: Sequence[str]) -> str:
        """One of ``options``, uniformly."""
        return str(options[int(self.rng.integers(len(options)))])

    def ids(self, category: str, n: int = 1) -> list[str]:
        """``n`` distinct ids of ``category``, in random order."""
        pool = [o.id for o in self.scene.objects if o.category == category]
        return [str(x) for x in self.rng.permutation(pool)[:n]]

    def graspable(self) -> str:
        """A random graspable object (a cup or a fruit in S2-S4)."""
        return self.pick([o.id for o in self.scene.objects if o.graspable])

    def name(self, object_id: str) -> str:
        """A spoken name of the object's category."""
        return self.pick(NAMES[self.category(object_id)])

    def names(self, a: str, b: str) -> tuple[str, str]:
        """Two different names for two objects of one category (or any names for two categories)."""
        ca, cb = self.category(a), self.category(b)
        if ca != cb:
            return self.name(a), self.name(b)
        first, second = self.rng.permutation(PAIR_NAMES[ca])[:2]
        return str(first), str(second)

    def category(self, object_id: str) -> str:
        """The category of an object of the scene."""
        o = self.scene.object(object_id)
        assert o is not None, object_id
        return o.category

    def number(self, lo: int, hi: int, step: int = 1) -> tuple[int, str]:
        """An integer in ``[lo, hi]`` on a ``step`` grid, and how it is said (digits or words, 50 % each)."""
        n = int(self.rng.choice(np.arange(lo, hi + 1, step)))
        return n, (str(n) if self.rng.random() < 0.5 else number_words(n))

    def spot(self, object_id: str, gap: float = 0.05, step: float = 0.02) -> tuple[float, float]:
        """A random table point (m) for ``object_id`` inside the placing area, ``gap`` clear of every footprint.

        Candidates: a ``step`` grid over :data:`PLACE_X` x :data:`PLACE_Y` (shrunk by the object's radius),
        0.36-0.70 m from the base axis, 0.10-0.30 m from the object, with
        ``|p - c_j| - r_j - r > gap`` for every other object j (footprint radii as the skills take them).
        Falls back to :func:`~famhri_rt.skills.free_spot.free_spot` when none is left.
        """
        obj = self.scene.object(object_id)
        assert obj is not None, object_id
        r = footprint_radius(self.scene, object_id)
        xs = np.arange(PLACE_X[0] + r, PLACE_X[1] - r + 1e-9, step)
        ys = np.arange(PLACE_Y[0] + r, PLACE_Y[1] - r + 1e-9, step)
        p = np.stack(np.meshgrid(xs, ys), -1).reshape(-1, 2)
        ok = (np.hypot(p[:, 0], p[:, 1]) >= REACH[0]) & (np.hypot(p[:, 0], p[:, 1]) <= REACH[1])
        d_obj = np.hypot(*(p - np.asarray(obj.position[:2])).T)
        ok &= (d_obj >= 0.10) & (d_obj <= 0.30)
        for o in self.scene.objects:
            if o.id != object_id:
                ok &= np.hypot(*(p - np.asarray(o.position[:2])).T) - footprint_radius(self.scene, o.id) - r > gap
        if not ok.any():
            x, y = free_spot(initial_state(self.scene), self.scene, object_id, gap=gap)
            return (round(x, 4), round(y, 4))
        x, y = p[ok][int(self.rng.integers(int(ok.sum())))]
        return (round(float(x), 4), round(float(y), 4))

    def expect(self, *texts: str) -> list[Effect]:
        """Expectations ``KIND:ARGS`` checked against the scene's ids."""
        return [parse_expect(t, self.scene.ids) for t in texts]


Maker = Callable[[Draw], Instance]


@dataclass(frozen=True)
class Template:
    """A row of the paper's per-command table or a scenario protocol.

    ``paper_success`` in %, ``paper_time_s`` the paper's interaction time (s, ``None`` where it gives none).
    """

    key: str
    scenario: str
    style: Style
    text: str
    paper_success: float
    paper_time_s: float | None
    make: Maker

    def instance(self, scene: Scene, seed: int) -> Instance:
        """The instance of trial ``seed`` in ``scene`` (the same seed gives the same instance)."""
        return self.make(Draw(scene, rng_for(self.key, seed)))


def rng_for(key: str, seed: int) -> np.random.Generator:
    """The generator of template ``key`` for trial ``seed``."""
    return np.random.default_rng([zlib.crc32(key.encode()), int(seed) & 0xFFFFFFFF])


@lru_cache(maxsize=64)
def scene_for(scenario: str, seed: int) -> Scene:
    """The robot's scene of the simulated world ``scenario`` / ``seed`` (ground truth, as the trial sees it)."""
    from famhri_rt.sim.executor_channels import SimChannels
    from famhri_rt.sim.world import build_world

    return SimChannels(build_world(scenario, seed)).latest()


def problems(instance: Instance, scene: Scene, agent: CommandAgent) -> list[str]:
    """What does not fit between the instance and the agent's analysis of its text (empty when it fits)."""
    out = agent.analyse(request_of(words_from_text(instance.say)))
    if out.analysis is None:
        return [f"{instance.say!r}: no analysis ({out.error})"]
    targets = [out.analysis.targets[i] for i in out.analysis.distinct()]
    if len(targets) != len(instance.looks):
        return [f"{instance.say!r}: {len(targets)} distinct targets "
                f"({', '.join(t.word for t in targets)}) for {len(instance.looks)} looks"]
    bad = []
    for t, look in zip(targets, instance.looks):
        if isinstance(look, tuple):
            ok = t.kind == "position" and t.category == TABLE
        else:
            o = scene.object(look)
            ok = o is not None and t.kind == "object" and t.category in (STUFF, o.category)
        if not ok:
            bad.append(f"{instance.say!r}: target {t.word!r} ({t.category}, {t.kind}) does not fit look {look!r}")
    for e in instance.expect:
        bad += [f"{instance.say!r}: effect {e.describe()} names unknown {i!r}" for i in e.objects if i not in scene.ids]
    return bad
