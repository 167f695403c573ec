"""``famhri lint``: the same linter as ``famhri-lint``."""

from __future__ import annotations

import argparse

from famhri_rt.dsl import lint


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``lint`` subcommand."""
    p = sub.add_parser("lint", help="statically verify a plan (same as famhri-lint)")
    lint.add_arguments(p)
    p.set_defaults(func=lint.run)
