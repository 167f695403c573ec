"""``verify(plan, scene) -> Report``: the static verifier.

One walk over the plan: resolve each step's targets against the scene
(:mod:`.resolve`), apply the primitive table (:mod:`.state`), and ask every
check (:mod:`.checks`) about the step; at the end, ask about the whole plan.
Findings become :class:`~.diagnostics.Diagnostic` objects whose JSON Pointers
point into the document as written (through the parser's step sources).
Without a scene only the scene-free passes run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from .checks import DEFAULT_CHECKS, Check, Finding, StepContext
from .diagnostics import Diagnostic, diag, has_errors
from .jsonpos import join
from .normalize import StepSource
from .primitives import Plan
from .resolve import resolve_step
from .scene import Scene
from .state import Geometry, initial_state
from .state import apply as apply_step

@dataclass(frozen=True)
class VerifyConfig:
    """Verifier settings: the clearance margin (m) and fingertip reach below the TCP (m)."""

    margin: float = 0.05
    finger_below_tcp: float = 0.01

    @property
    def geometry(self) -> Geometry:
        """The height conventions these settings imply."""
        return Geometry(margin=self.margin, finger_below_tcp=self.finger_below_tcp)


@dataclass
class Report:
    """What the verifier found; ``ok`` when there is no error."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    checks_run: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when no diagnostic is an error."""
        return not has_errors(self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        """The errors only."""
        return [d for d in self.diagnostics if d.is_error]

    @property
    def warnings(self) -> list[Diagnostic]:
        """The warnings only."""
        return [d for d in self.diagnostics if not d.is_error]

    def codes(self) -> list[str]:
        """The codes, in report order."""
        return [d.code for d in self.diagnostics]


def _pointer(sources: Sequence[StepSource] | None, step: int | None, fld: str | None) -> str:
    if step is None:
        return ""
    if sources is not None and step < len(sources):
        return sources[step].of(fld)
    return join("/steps", step, *((fld,) if fld else ()))


def verify(
    plan: Plan,
    scene: Scene | None = None,
    *,
    config: VerifyConfig = VerifyConfig(),
    sources: Sequence[StepSource] | None = None,
    checks: Sequence[Check] = DEFAULT_CHECKS,
    extra_checks: Sequence[Check] = (),
    whole_plan: bool = True,
) -> Report:
    """Check ``plan`` against ``scene`` (``None``: scene-free checks only).

    ``whole_plan=False`` checks a prefix of a longer plan: the findings about
    how the plan ends are left out.
    """
    active = [c for c in (*checks, *extra_checks) if scene is not None or c.scene_free]
    geo = config.geometry
    findings: list[Finding] = []
    state = initial_state(scene)
    for i, step in enumerate(plan.steps):
        targets, unresolved = resolve_step(step, scene)
        findings.extend(Finding(r.code, r.message, i, fld, r.hint) for fld, r in unresolved.items())
        after = apply_step(step, i, state, targets, scene, geo)
        ctx = StepContext(i, step, state, after, targets, scene, geo, plan)
        for c in active:
            findings.extend(c.check_step(ctx))
        state = after
    for c in active if whole_plan else ():
        findings.extend(c.finish(state, plan, scene))
    out = [diag(f.code, f.message, pointer=_pointer(sources, f.step, f.field), step=f.step, hint=f.hint) for f in findings]
    return Report(sorted(out, key=lambda d: (d.step if d.step is not None else 10**9, d.code)), [c.name for c in active])


