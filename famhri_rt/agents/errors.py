"""The agents' exceptions: configuration problems, never an LLM's answer.

A backend never raises for a failed call or a bad answer (those are an
:class:`~.backend.Answer` with ``text=None`` and diagnostics). What does raise
is a setup the agents cannot run with, and it raises when the backend is
built, not mid-command: an unreadable or malformed replay file, a settings
value that does not parse, a missing prompt file.
"""

from __future__ import annotations


class AgentError(Exception):
    """Base of the errors of :mod:`famhri_rt.agents`."""


class AgentConfigError(AgentError):
    """A backend cannot be built from its settings or files; the message says which and where."""
