#!/usr/bin/env bash
# Install famhri-rt and everything it needs on a fresh Debian machine (run as root).
# Debian packages: Mesa's EGL for MuJoCo's offscreen rendering on the CPU.
# Python packages: the project (editable) with its test, Aria, benchmark, embedded-agent, LLM and Ray (scale) extras.
set -euo pipefail
cd "$(dirname "$0")/.."
if command -v apt-get >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
fi
# A CPU torch first (from this machine's disk), so that no extra pulls in a CUDA build.
python3 -m pip install -q --disable-pip-version-check "torch==2.13.0"
python3 -m pip install -q --disable-pip-version-check -e ".[dev,aria,bench,embedded,llm,scale,viz]"
echo "famhri-rt installed: $(command -v famhri) $(command -v famhri-lint)"
