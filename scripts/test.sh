#!/usr/bin/env bash
# Installs everything (scripts/setup.sh), runs the golden cases with numpy's
# SIMD kernels above the baseline disabled (so float drift between CPUs shows
# up on any machine), then the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# setup.sh installed every optional tool, so a missing one must fail its tests,
# not skip them (tests/support/tools.py).
export CI="${CI:-1}"
# Every dispatched (non-baseline) feature of this numpy build: AVX2/FMA3/AVX-512
# on older numpy, the X86_V3/X86_V4 groups on numpy >= 2.4.
disabled=$(python3 -c 'from numpy._core._multiarray_umath import __cpu_dispatch__ as d; print(" ".join(d))')
echo "test: golden cases with NPY_DISABLE_CPU_FEATURES=\"$disabled\"" >&2
NPY_DISABLE_CPU_FEATURES="$disabled" python3 -m pytest -q -p no:cacheprovider tests/test_golden.py
exec python3 -m pytest -q "$@"
