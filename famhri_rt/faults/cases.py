"""The cases of a campaign: fault type x moment where it applies x plan x seed.

A :class:`Case` is plain data (it pickles to a worker process or a Ray task).
:func:`make_cases` enumerates them in a fixed order, so two runs of the same
arguments make the same cases with the same ids whatever runs them. The
variant of a case (which link a push hits and how hard, which joint is
weakened or biased) follows from its index in that order, so that a small
campaign still covers every variant.

Cases come seed by seed (then plan, moment, fault), so a campaign stopped
early still holds whole seeds. By default the plans are ``put_then_pour`` and ``lift_and_turn`` of
:mod:`famhri_rt.appendix`; ``full`` takes all eight commands. Never raises
except :class:`~.errors.CampaignError` for an unknown fault name or bad count.
"""

from __future__ import annotations

from dataclasses import dataclass

from famhri_rt.appendix import COMMANDS

from .catalog import FAULT_TYPES
from .errors import CampaignError
from .moments import MOMENTS, PLAN_MOMENTS

DEFAULT_PLANS: tuple[str, ...] = ("put_then_pour", "lift_and_turn")


@dataclass(frozen=True)
class Case:
    """One run: inject ``fault`` at ``moment`` of ``plan`` on ``seed``; ``variant`` picks the fault's variant."""

    fault: str
    moment: str
    plan: str
    seed: int
    variant: int = 0
    plots: bool = False

    @property
    def case_id(self) -> str:
        """A stable name: ``push_hard-carry-put_then_pour-s1``."""
        return f"{self.fault}-{self.moment}-{self.plan}-s{self.seed}"


def fault_names(spec: str) -> list[str]:
    """``all`` or a comma list of fault type names, checked against the catalog."""
    if spec.strip() == "all":
        return list(FAULT_TYPES)
    names = [s.strip() for s in spec.split(",") if s.strip()]
    if not names:
        raise CampaignError("--faults: give 'all' or a comma list of fault names")
    unknown = [n for n in names if n not in FAULT_TYPES]
    if unknown:
        raise CampaignError(f"--faults: unknown fault {unknown[0]!r}; choose from {', '.join(FAULT_TYPES)}")
    return names


def make_cases(faults: list[str], seeds: int = 2, first_seed: int = 1, full: bool = False,
               moments: tuple[str, ...] | None = None, plans: tuple[str, ...] | None = None) -> list[Case]:
    """Every case, seed by seed, then plan, moment and fault (see the module docstring).

    Variants are numbered per fault type over plans, seeds and moments; the
    seed-major order means a campaign cut short still holds whole seeds.
    """
    if seeds < 1:
        raise CampaignError(f"--seeds must be >= 1, got {seeds}")
    chosen = plans or (tuple(COMMANDS) if full else DEFAULT_PLANS)
    out: list[Case] = []
    for name in faults:
        ft = FAULT_TYPES[name]
        n = 0
        for plan in chosen:
            for seed in range(first_seed, first_seed + seeds):
                for m in PLAN_MOMENTS[plan]:
                    if m in ft.moments and (moments is None or m in moments):
                        out.append(Case(name, m, plan, seed, n))
                        n += 1
    rank_f, rank_p = {f: i for i, f in enumerate(FAULT_TYPES)}, {p: i for i, p in enumerate(chosen)}
    return sorted(out, key=lambda c: (c.seed, rank_p[c.plan], MOMENTS.index(c.moment), rank_f[c.fault]))
