"""Subcommands of the ``famhri`` CLI, one module each, each with ``register(subparsers)``."""
