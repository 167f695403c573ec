"""Exceptions of the franka-sim plumbing (:mod:`famhri_rt.robots.franka_sim_process`).

Every message says what to do next: the install line, the port and who holds
it, or the tail of franka-sim's log.
"""

from __future__ import annotations


class FrankaSimError(RuntimeError):
    """franka-sim could not be started, or stopped unexpectedly."""


class FrankaSimUnavailable(FrankaSimError):
    """franka-sim's venv is missing or incomplete; the message carries the install line."""


class FrankaSimPortBusy(FrankaSimError):
    """Port 1337 (or the gripper's 1338) is taken: another franka-sim or robot process holds it."""


class FrankaSimStartTimeout(FrankaSimError):
    """franka-sim did not accept connections within the start timeout; the message has its log tail."""
