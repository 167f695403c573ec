"""The three language backends, by name: ``embedded`` (default, offline), ``openai``, ``replay``.

:func:`make_backend` is the one place that builds them, so the CLI, the
interaction pipeline and the daemon pick a backend the same way. Imports are
lazy: the ``openai`` client and the embedding model load only when asked for.
"""

from __future__ import annotations

from typing import Any

from ..backend import Backend

BACKENDS: tuple[str, ...] = ("embedded", "openai", "replay")


def make_backend(name: str = "embedded", **options: Any) -> Backend:
    """The backend called ``name``; ``options`` go to its constructor (see each module)."""
    if name == "embedded":
        from .embedded import EmbeddedBackend

        return EmbeddedBackend(**options)
    if name == "openai":
        from .openai_backend import OpenAIBackend, OpenAISettings

        return OpenAIBackend(OpenAISettings.from_env(**options))
    if name == "replay":
        from .replay import ReplayBackend

        return ReplayBackend(**options)
    raise ValueError(f"unknown backend {name!r}; choose one of {', '.join(BACKENDS)}")
