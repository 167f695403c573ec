"""Shared fixtures of the agents tests: one embedded backend (the model loads once per session)."""

from __future__ import annotations

import pytest

from famhri_rt.agents import CommandAgent, PlanningAgent, make_backend, request_of
from famhri_rt.agents.text_words import words_from_text


@pytest.fixture(scope="session")
def embedded():
    """The embedded backend; fails (never skips) when the model is not installed."""
    backend = make_backend("embedded")
    assert backend.unavailable is None, backend.unavailable
    return backend


@pytest.fixture(scope="session")
def analyse(embedded):
    """``analyse(text, categories=None) -> CommandAnalysis`` through the embedded command agent."""
    agent = CommandAgent(embedded)

    def run(text: str, categories=None):
        out = agent.analyse(request_of(words_from_text(text), categories))
        assert out.analysis is not None, out.error
        return out.analysis

    return run


@pytest.fixture(scope="session")
def planner(embedded):
    """The embedded planning agent without the kinematic pass."""
    return PlanningAgent(embedded, kinematic=False)
