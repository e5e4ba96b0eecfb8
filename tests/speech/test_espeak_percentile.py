"""``percentile_linear`` is ``np.percentile`` bit for bit (it exists to keep ``numpy.ma`` out of the step)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from vrz_cli.speech.espeak import percentile_linear

_VALUES = hnp.arrays(np.float64, st.integers(1, 200),
                     elements=st.floats(allow_nan=True, allow_infinity=True, width=64))
_PERCENT = st.one_of(st.sampled_from([0.0, 1.0, 50.0, 99.0, 100.0]), st.floats(0.0, 100.0))


def _same(expected, actual) -> bool:
    if np.isnan(expected):
        return bool(np.isnan(actual))
    return type(expected) is type(actual) and np.float64(expected).tobytes() == np.float64(actual).tobytes()


@settings(max_examples=400, deadline=None)
@given(_VALUES, _PERCENT)
def test_percentile_linear_is_numpy_percentile_bit_for_bit(values, percent):
    with np.errstate(all="ignore"):
        expected = np.percentile(values, percent)
        actual = percentile_linear(values.copy(), percent)
    assert _same(expected, actual), (values, percent, expected, actual)


@settings(max_examples=200, deadline=None)
@given(hnp.arrays(np.int16, st.integers(2, 3000)))
def test_percentile_linear_on_frame_powers(samples):
    # What correct_stop_onsets feeds it: the positive powers of int16 audio.
    power = samples.astype(np.float64) ** 2
    loud = power[power > 0.0]
    if len(loud):
        assert _same(np.percentile(loud, 99.0), percentile_linear(loud, 99.0))


def test_percentile_linear_leaves_its_input_alone():
    values = np.array([3.0, 1.0, 2.0])
    assert percentile_linear(values, 50.0) == 2.0
    assert values.tolist() == [3.0, 1.0, 2.0]


def test_a_spoken_sentence_loads_neither_numpy_ma_nor_the_aligner_nor_festival(tmp_path):
    # A fresh process, as the command runs: imports are what a one-sentence run pays for.
    import subprocess
    import sys
    from pathlib import Path

    sample = Path(__file__).resolve().parents[2] / "samples" / "bvh" / "walk_35_01.bvh"
    script = f"""
import sys
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync
import_bvh({str(sample)!r}, {str(tmp_path)!r}, ImportBvhOptions())
before = set(sys.modules)
speech_sync({str(tmp_path / sample.stem)!r}, {str(tmp_path / "speaks")!r},
            SpeechSyncOptions(text="Put the red cup back on the table.", add_face=True))
print(" ".join(sorted(name for name in ("numpy.ma", "vrz_cli.speech.align", "vrz_cli.speech.festival")
                      if name in set(sys.modules) - before)))
"""
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.strip() == ""
