"""casadi functions compiled to machine code once per machine, with the virtual machine as the fallback.

A casadi ``SX`` function is evaluated by casadi's virtual machine at about
4-5 ns per instruction; the same function as C (casadi's code generator) and
compiled by the system C compiler runs the diff-IK kernel's 2,700
instructions in about 1 us instead of 10 (bench on this machine, 2 cores).
:func:`compiled` generates the C source, compiles it into a shared library
named by the SHA-256 of the source (so a changed function, a changed
configuration or another casadi version is a new file), and loads it with
``casadi.external``; the library is cached in ``$FAMHRI_KERNEL_CACHE`` (by
default ``~/.cache/famhri_rt/kernels``) and compiled at most once per source.
The compile (``$CC``, default ``cc``, ``-O1``: ``-O2`` is no faster here)
takes about half a second, at construction, never in a tick.

Whatever fails (no compiler, a read-only cache, a load error) returns the
function itself, evaluated by the virtual machine: same results, slower.
``FAMHRI_NO_COMPILE=1`` always does. The compiled function has the same
inputs and outputs; it is a drop-in for ``casadi.Function.buffer``.
"""

from __future__ import annotations

import hashlib
import os
import shlex
import subprocess
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np


def cache_dir() -> Path:
    """Where the compiled libraries live (``$FAMHRI_KERNEL_CACHE`` or ``~/.cache/famhri_rt/kernels``)."""
    env = os.environ.get("FAMHRI_KERNEL_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "famhri_rt" / "kernels"


def compiled(fn: ca.Function) -> ca.Function:
    """``fn`` as a compiled external function when possible, else ``fn`` itself (module doc)."""
    if os.environ.get("FAMHRI_NO_COMPILE", "") not in ("", "0"):
        return fn
    try:
        gen = ca.CodeGenerator(f"{fn.name()}.c", {"with_header": False})
        gen.add(fn)
        src = gen.dump()
        key = hashlib.sha256((ca.__version__ + src).encode()).hexdigest()[:16]
        folder = cache_dir()
        lib = folder / f"{fn.name()}_{key}.so"
        if not lib.exists():
            folder.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryDirectory(dir=folder) as tmp:
                c_file, so_tmp = Path(tmp) / f"{fn.name()}.c", Path(tmp) / "out.so"
                c_file.write_text(src)
                cc = shlex.split(os.environ.get("CC", "cc"))
                subprocess.run([*cc, "-O1", "-shared", "-fPIC", str(c_file), "-o", str(so_tmp), "-lm"],
                               check=True, capture_output=True, timeout=120)
                os.replace(so_tmp, lib)  # atomic: a concurrent process sees the whole library or none
        return ca.external(fn.name(), str(lib))
    except (OSError, subprocess.SubprocessError, RuntimeError):
        return fn


def bind(fn: ca.Function, inputs: Sequence[np.ndarray] | Mapping[int, np.ndarray],
         outputs: Sequence[np.ndarray] | Mapping[int, np.ndarray]) -> tuple[Any, Callable[[], None]]:
    """``fn``'s evaluation buffer reading its inputs from ``inputs`` and writing its outputs into ``outputs``,
    in place (float64 arrays of the function's sizes; a mapping binds only the indices it names, the rest
    later through the buffer's ``set_arg``/``set_res``): ``(buffer, evaluate)``. The buffer holds raw
    pointers: the caller keeps it and the arrays alive as long as it evaluates."""
    buf, evaluate = fn.buffer()
    for i, arr in (inputs.items() if isinstance(inputs, Mapping) else enumerate(inputs)):
        buf.set_arg(i, memoryview(arr))
    for i, arr in (outputs.items() if isinstance(outputs, Mapping) else enumerate(outputs)):
        buf.set_res(i, memoryview(arr))
    return buf, evaluate
