"""What a plan intends to leave behind: the effects a run is judged by.

Walking the plan with the symbolic state of the primitive table:

- ``on``: each put object rests on its target object (the last put of it counts);
- ``at``: ... or at its table position (x, y in m);
- ``poured``: each pour empties the held cup onto its target;
- ``swapped``: each swap exchanges its two objects' places;
- ``held``: an object still held at the end is held and lifted;
- ``tcp_at``: a plan whose last motion is ``move_to`` ends hovering there;
- ``moved``: each ``move`` step, with the object held at that step (``()`` for
  an empty gripper) and the step's base-frame offset ``offset = (dx, dy, dz)``
  in m (``up`` = +dz, ``forward`` = +dx, ``right`` = -dy);
- ``turned``: each ``rotate`` step, with the held object as for ``moved`` and
  the step's relative angle ``degrees`` (+ = counter-clockwise from above).

A later pick of an object cancels its earlier ``on``/``at`` effect. The list
is the ``on``/``at`` effects, then ``poured``, ``swapped``, ``moved`` and
``turned`` one per step in plan order, then ``held`` and ``tcp_at``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from famhri_rt.dsl.primitives import Move, MoveTo, Pick, Plan, Pour, Put, Rotate, Swap
from famhri_rt.dsl.resolve import resolve_step
from famhri_rt.dsl.scene import Scene
from famhri_rt.dsl.state import Geometry, apply, initial_state

EffectKind = Literal["on", "at", "poured", "swapped", "held", "tcp_at", "moved", "turned"]


@dataclass(frozen=True)
class Effect:
    """One intended outcome; which fields are set depends on the kind.

    ``point`` (m): x, y for ``at``; x, y, z for ``tcp_at``. ``offset`` (m, base
    frame dx, dy, dz) for ``moved``; ``degrees`` for ``turned``. ``step`` is the
    0-based index of the step that makes the effect. ``tol`` (m) widens ``at``
    for a point the user showed by gaze rather than a plan's exact point.
    """

    kind: EffectKind
    objects: tuple[str, ...]
    point: tuple[float, ...] | None = None
    step: int = 0
    offset: tuple[float, float, float] | None = None
    degrees: float | None = None
    tol: float | None = None  # m: how near ``point`` an ``at`` must rest (None: the judge's own 2 cm)

    def describe(self) -> str:
        """``fruit_1 on plate_2``, ``cup_1 poured onto fruit_2``, ..."""
        o = self.objects
        if self.kind == "on":
            return f"{o[0]} on {o[1]}"
        if self.kind == "at":
            return f"{o[0]} at table ({self.point[0]:.3f}, {self.point[1]:.3f}) m"  # type: ignore[index]
        if self.kind == "poured":
            return f"{o[0]} poured onto {o[1]}"
        if self.kind == "swapped":
            return f"{o[0]} and {o[1]} swapped"
        if self.kind == "held":
            return f"{o[0]} held and lifted"
        if self.kind == "moved":
            d = ", ".join(f"{x + 0.0:+.3f}" for x in self.offset or ())  # + 0.0: no "-0.000"
            return f"{o[0] if o else 'empty gripper'} moved by ({d}) m"
        if self.kind == "turned":
            return f"{o[0] if o else 'empty gripper'} turned by {self.degrees:+g} degrees"
        return f"TCP above {o[0] if o else 'the target'} ({', '.join(f'{x:.3f}' for x in self.point or ())}) m"


def intended_effects(plan: Plan, scene: Scene, geo: Geometry = Geometry()) -> list[Effect]:
    """The effects ``plan`` intends in ``scene`` (see the module docstring)."""
    placed: dict[str, Effect] = {}
    others: list[Effect] = []
    state = initial_state(scene)
    last_motion: Effect | None = None
    for i, step in enumerate(plan.steps):
        targets, _ = resolve_step(step, scene)
        r = targets.get("target")
        if isinstance(step, Pick) and r is not None and r.object_id:
            placed.pop(r.object_id, None)
        elif isinstance(step, Put) and state.holding and r is not None:
            if r.kind == "object" and r.object_id:
                placed[state.holding] = Effect("on", (state.holding, r.object_id), step=i)
            elif r.xy is not None:
                placed[state.holding] = Effect("at", (state.holding,), point=r.xy, step=i)
        elif isinstance(step, Pour) and state.holding and r is not None and r.object_id:
            others.append(Effect("poured", (state.holding, r.object_id), step=i))
        elif isinstance(step, Swap) and "a" in targets and "b" in targets:
            others.append(Effect("swapped", (targets["a"].object_id, targets["b"].object_id), step=i))  # type: ignore[arg-type]
        elif isinstance(step, Move):
            held = (state.holding,) if state.holding else ()
            others.append(Effect("moved", held, step=i, offset=step.offset.base_vector()))
        elif isinstance(step, Rotate):
            held = (state.holding,) if state.holding else ()
            others.append(Effect("turned", held, step=i, degrees=float(step.degrees)))
        if isinstance(step, MoveTo):
            last_motion = Effect("tcp_at", (r.object_id,) if r is not None and r.object_id else (), step=i)
        elif isinstance(step, (Pick, Put, Pour, Swap, Move)):
            last_motion = None
        state = apply(step, i, state, targets, scene, geo)
    out = list(placed.values()) + others
    if state.holding is not None:
        out.append(Effect("held", (state.holding,), step=len(plan.steps) - 1))
    if last_motion is not None and state.tcp is not None:
        out.append(Effect("tcp_at", last_motion.objects, point=tuple(state.tcp), step=last_motion.step))
    return out
