"""Keep the CPUs out of their sleep states while a robot is driven: Linux's PM QoS CPU latency request.

Between two cycles the loop waits about 0.7-0.9 ms in ``readOnce``. An idle CPU enters a sleep state
(C-state; in a virtual machine, ``haltpoll``'s halt, which hands the physical core to the host), and
waking from it costs latency and cold caches: measured here through franka-sim, the tick's median fell from
149 to 93 us and its p99 from 408 to 306 us with the request below (``benchmarks/bench_franka.py``,
docs/franka.md). It is the same request real-time tools make (``cyclictest`` makes it by default), and what
Franka's advice to disable CPU power saving on the control PC amounts to.

The request: write the 32-bit integer 0 (us of tolerated wake-up latency) to ``/dev/cpu_dma_latency`` and
keep the file open; the kernel drops the request when the file is closed (or the process ends). It needs
write access to that file (root, or a udev rule); without it the loop runs as before and :attr:`granted`
says why not. It applies to every CPU, so franka-sim's CPU benefits too.
"""

from __future__ import annotations

import os
import struct

#: The PM QoS file of the CPU wake-up latency request.
DEVICE = "/dev/cpu_dma_latency"


class CpuLatencyRequest:
    """Hold a CPU wake-up latency of ``latency_us`` (default 0: no sleep state) until :meth:`release`."""

    def __init__(self, latency_us: int = 0, device: str = DEVICE) -> None:
        self.latency_us = int(latency_us)
        self._fd: int | None = None
        self.reason = ""
        try:
            fd = os.open(device, os.O_WRONLY)
        except OSError as exc:
            self.reason = f"{device}: {exc.strerror}"
            return
        try:
            os.write(fd, struct.pack("i", self.latency_us))
        except OSError as exc:
            os.close(fd)
            self.reason = f"{device}: {exc.strerror}"
            return
        self._fd = fd

    @property
    def granted(self) -> bool:
        """Whether the request is in force."""
        return self._fd is not None

    def describe(self) -> str:
        """``"0 us"`` while granted, else why not."""
        return f"{self.latency_us} us" if self.granted else f"not granted ({self.reason})"

    def release(self) -> None:
        """Drop the request (closing the file); idempotent."""
        fd, self._fd = self._fd, None
        if fd is not None:
            os.close(fd)
