"""Parse and verify in one call: what the linter, the daemon and the agents use."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from .checks import Check
from .diagnostics import Diagnostic, has_errors, sort_key
from .parse import ParseResult, locate, parse
from .primitives import Plan
from .scene import Scene
from .verify import Report, VerifyConfig, verify


@dataclass
class Analysis:
    """A parsed plan (``None`` when unreadable), the verifier's report, and all diagnostics located."""

    plan: Plan | None
    parsed: ParseResult
    report: Report | None
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when the plan was read and verified without an error."""
        return self.plan is not None and not has_errors(self.diagnostics)


def analyse(
    text: str,
    scene: Scene | None = None,
    *,
    config: VerifyConfig = VerifyConfig(),
    extra_checks: Sequence[Check] = (),
) -> Analysis:
    """Parse ``text`` and, when it reads, verify it against ``scene``."""
    parsed = parse(text)
    report = None
    if parsed.readable_prefix is not None:  # the whole plan, or the steps before the first unreadable one
        whole = parsed.plan is not None
        report = verify(parsed.readable_prefix, scene, config=config, sources=parsed.sources, extra_checks=extra_checks, whole_plan=whole)
    found = list(parsed.diagnostics) + (report.diagnostics if report else [])
    located = sorted(locate(found, parsed.locator), key=sort_key)
    return Analysis(parsed.plan, parsed, report, located)
