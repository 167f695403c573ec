"""Errors of the fault campaign (bad arguments; a case itself never raises)."""

from __future__ import annotations


class CampaignError(ValueError):
    """A campaign cannot be made as asked: unknown fault name, bad seed count, unknown plan."""
