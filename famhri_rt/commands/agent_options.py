"""Backend options shared by ``famhri command`` and ``famhri plan``, and the one place that builds the backend.

``--backend embedded`` (default) needs nothing; ``--backend openai`` takes
``--base-url``, ``--model``, ``--timeout`` and ``--record`` (else the
``FAMHRI_LLM_*`` environment variables, see docs/agents.md; the key only from
the environment); ``--backend replay`` needs ``--replay FILE``. The embedded
backend's model load time goes to stderr.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from famhri_rt.agents import BACKENDS, Backend, make_backend


def add_backend_arguments(p: argparse.ArgumentParser) -> None:
    """Add ``--backend`` and its settings to ``p``."""
    p.add_argument("--backend", choices=BACKENDS, default="embedded", help="language backend (default embedded, offline)")
    p.add_argument("--replay", metavar="FILE", help="recorded request/answer pairs (JSONL) for --backend replay")
    p.add_argument("--base-url", help="OpenAI-compatible server, e.g. http://127.0.0.1:8000/v1 (else $FAMHRI_LLM_BASE_URL)")
    p.add_argument("--model", help="model name for --backend openai (else $FAMHRI_LLM_MODEL, default gpt-4o)")
    p.add_argument("--timeout", type=float, help="request timeout in s for --backend openai (default 20)")
    p.add_argument("--record", metavar="FILE", help="append every openai call to FILE, in the replay format")


def backend_from(args: argparse.Namespace) -> Backend:
    """The backend the options name (raises ``AgentConfigError``/``ValueError`` with a message on bad settings)."""
    options: dict[str, Any] = {}
    if args.backend == "replay":
        if not args.replay:
            raise ValueError("--backend replay needs --replay FILE")
        options["path"] = args.replay
    elif args.backend == "openai":
        options = {"base_url": args.base_url, "model": args.model, "timeout_s": args.timeout, "record_to": args.record}
    backend = make_backend(args.backend, **options)
    load_s = getattr(backend, "model_load_s", None)
    if load_s is not None:
        sys.stderr.write(f"embedded agent: model loaded in {load_s:.1f} s\n")
    return backend
