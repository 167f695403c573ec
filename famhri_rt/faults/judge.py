"""Judge a case record against its row of the expectation table.

A record is as expected when all of these hold:

- the fault was injected (its moment came, the hook existed) and the case ran
  without an error of the campaign's own;
- ``complete`` rows: the run completed with no fault, every intended effect
  held (on the simulated Panda only: a real robot has no ground truth, so on
  the Franka effects are not judged) and, for ``retarget`` rows, a step was
  re-compiled;
- ``stop`` rows: the first fault is one of the row's codes, raised at or after
  the injection (within ``within_ticks`` of it when the row says so); the
  stop reached rest within the brake bound; no commanded limit was broken
  during it; nothing unplanned was touched during it;
- the run's log is complete;
- on the Franka: the robot made no reflex (no FLT526 in the run or its stop;
  the stop is held to the FR3's brake bound and limits, in the record).

:func:`judge` returns the verdict and the reasons it is not met, in words;
it reads only the record, so it can be tested on fixed records. Never raises.
"""

from __future__ import annotations

from .expectations import EXPECTATIONS, Expectation
from .record import CaseRecord


def reasons(rec: CaseRecord, exp: Expectation) -> list[str]:
    """Every way ``rec`` misses ``exp`` (empty: as expected)."""
    if rec.error:
        return [f"campaign error: {rec.error}"]
    if rec.injection_error:
        return [f"not injected: {rec.injection_error}"]
    if rec.injected_tick is None:
        return [f"not injected: the {rec.moment} moment never came" + (f" ({rec.codes[0]} first)" if rec.codes else "")]
    why: list[str] = []
    if exp.outcome == "complete":
        if not rec.completed:
            why.append(f"expected to complete, stopped with {', '.join(rec.codes) or 'no fault'}")
        elif rec.codes:
            why.append(f"completed but raised {', '.join(rec.codes)}")
        if rec.completed and rec.robot == "sim" and not rec.effects_held:
            why.append("effects did not hold: " + "; ".join(rec.failed_effects))
        if exp.retarget and rec.retargeted == 0:
            why.append("no step was re-targeted")
    else:
        if rec.completed or not rec.codes:
            why.append(f"expected {' or '.join(exp.codes)}, the plan completed")
        else:
            code = rec.codes[0]
            if code not in exp.codes:
                why.append(f"expected {' or '.join(exp.codes)}, got {code}")
            if rec.fault_tick is not None and rec.fault_tick < rec.injected_tick:
                why.append(f"{code} at tick {rec.fault_tick}, before the injection at {rec.injected_tick}")
            elif exp.within_ticks is not None and rec.latency_ticks is not None and rec.latency_ticks > exp.within_ticks:
                why.append(f"{code} {rec.latency_ticks} ticks after the injection (at most {exp.within_ticks})")
        why.extend(stop_reasons(rec))
    if not rec.log_complete:
        why.append("the run's log is incomplete")
    reflexes = int(rec.franka.get("reflexes", 0) or 0)
    if reflexes:
        why.append(f"{reflexes} robot reflex(es) (FLT526)")
    return why


def stop_reasons(rec: CaseRecord) -> list[str]:
    """What is wrong with a stop: not at rest in the bound, limits broken, unplanned contacts."""
    if not rec.stopped:
        return []
    out: list[str] = []
    if rec.stop_s is None:
        out.append("the stop never reached rest")
    elif rec.stop_s > rec.brake_bound_s:
        out.append(f"at rest after {rec.stop_s:.3f} s, beyond the brake bound {rec.brake_bound_s:.3f} s")
    if rec.limit_violations:
        out.append("limits broken during the stop: " + "; ".join(rec.limit_violations))
    if rec.unplanned_contacts:
        out.append("unplanned contacts during the stop: " + "; ".join(f"{a}-{b}" for a, b, *_ in rec.unplanned_contacts))
    return out


def judge(rec: CaseRecord) -> CaseRecord:
    """Set ``rec.as_expected`` and ``rec.why`` from its fault's row; returns ``rec``."""
    exp = EXPECTATIONS.get(rec.fault)
    rec.why = [f"no expectation for fault {rec.fault!r}"] if exp is None else reasons(rec, exp.for_injection(rec.injection))
    rec.as_expected = not rec.why
    return rec
