"""PNG plots of a run: joints against their limits, the TCP path, tick times.

- ``joints.png``: commanded q (rad) and dq (rad/s) of the seven joints over
  time, with the Panda's bounds as dashed lines;
- ``tcp_path.png``: the reference and measured TCP path seen from above (x-y)
  and its height z over time;
- ``tick_times.png``: histogram of the controller's compute time per tick (us)
  with the 1 ms period marked.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from famhri_rt.safety.limits import PANDA

from .recorder import Recorder

if TYPE_CHECKING:
    from matplotlib.figure import Figure


def _save(fig: Figure, path: Path) -> Path:
    """Lay out ``fig``, write it to ``path`` (80 dpi) and close it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def write_plots(rec: Recorder, out: Path) -> list[Path]:
    """Write the three PNGs into ``out`` (created); returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    t = np.asarray(rec.t)
    q, dq = np.asarray(rec.q), np.asarray(rec.dq)
    paths = []
    fig, axes = plt.subplots(7, 2, figsize=(12, 14), sharex=True)
    for j in range(7):
        for col, (data, lo, hi, unit) in enumerate(((q, PANDA.q_min, PANDA.q_max, "rad"), (dq, -PANDA.dq_max, PANDA.dq_max, "rad/s"))):
            ax = axes[j, col]
            if len(t):
                ax.plot(t, data[:, j], lw=1.2)
            ax.axhline(lo[j], ls="--", c="r", lw=0.8)
            ax.axhline(hi[j], ls="--", c="r", lw=0.8)
            ax.set_ylabel(f"j{j + 1} [{unit}]")
    axes[0, 0].set_title("commanded joint position (limits dashed)")
    axes[0, 1].set_title("commanded joint velocity (limits dashed)")
    axes[-1, 0].set_xlabel("time [s]")
    axes[-1, 1].set_xlabel("time [s]")
    paths.append(_save(fig, out / "joints.png"))

    ref, tcp = np.asarray(rec.ref), np.asarray(rec.tcp)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 5))
    if len(ref):
        a1.plot(ref[:, 1], ref[:, 0], label="reference", lw=2)
        a1.plot(tcp[:, 1], tcp[:, 0], label="measured", lw=1)
        a2.plot(t, ref[:, 2], label="reference", lw=2)
        a2.plot(t, tcp[:, 2], label="measured", lw=1)
    a1.set_xlabel("y [m]")
    a1.set_ylabel("x [m]")
    a1.invert_xaxis()
    a1.set_aspect("equal", adjustable="datalim")
    a1.set_title("TCP path seen from above")
    a1.legend()
    a2.set_xlabel("time [s]")
    a2.set_ylabel("z [m]")
    a2.set_title("TCP height")
    a2.legend()
    paths.append(_save(fig, out / "tcp_path.png"))

    c = np.asarray(rec.compute) * 1e6
    fig, ax = plt.subplots(figsize=(8, 4))
    if c.size:
        ax.hist(c, bins=100, range=(0, max(1000.0, float(np.percentile(c, 99.9)))), color="tab:blue")
        ax.axvline(float(np.median(c)), c="k", label=f"median {np.median(c):.0f} us")
        ax.axvline(float(np.percentile(c, 99)), c="orange", label=f"p99 {np.percentile(c, 99):.0f} us")
    ax.axvline(1000.0, c="r", ls="--", label="1 ms period")
    ax.set_xlabel("controller compute time per tick [us]")
    ax.set_ylabel("ticks")
    ax.legend()
    paths.append(_save(fig, out / "tick_times.png"))
    return paths
