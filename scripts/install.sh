#!/usr/bin/env bash
# Install famhri-rt and everything it needs on a fresh Debian machine (run as root).
# Debian packages: Mesa's EGL for MuJoCo's offscreen rendering on the CPU.
# Python packages: the project (editable) with its test, Aria, benchmark, embedded-agent, LLM, Ray (scale), viz and Franka (pylibfranka) extras.
# franka-sim, the libfranka-protocol FR3 simulator the Franka tests drive, in a venv of its own
# (it pins numpy 1.26.4 and mujoco<3.3): $FAMHRI_FRANKA_SIM_VENV, default /opt/famhri-franka-sim.
set -euo pipefail
cd "$(dirname "$0")/.."
if command -v apt-get >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
fi
# A CPU torch first (from this machine's disk), so that no extra pulls in a CUDA build.
python3 -m pip install -q --disable-pip-version-check "torch==2.13.0"
python3 -m pip install -q --disable-pip-version-check -e ".[dev,aria,bench,embedded,franka,llm,scale,viz]"
FRANKA_SIM_VENV="${FAMHRI_FRANKA_SIM_VENV:-/opt/famhri-franka-sim}"
if [ ! -x "$FRANKA_SIM_VENV/bin/python" ]; then python3 -m venv "$FRANKA_SIM_VENV"; fi
"$FRANKA_SIM_VENV/bin/python" -m pip install -q --disable-pip-version-check "franka-sim==1.1.7"
echo "famhri-rt installed: $(command -v famhri) $(command -v famhri-lint); franka-sim in $FRANKA_SIM_VENV"
