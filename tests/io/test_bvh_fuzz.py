"""Fuzz tests for the BVH parser: any input gives a BvhFile or a ParseError, nothing else.

Inputs: random bytes, truncations of real files, token mutations (NaN, inf,
huge numbers, garbage, missing braces, huge channel counts), pathological
nesting and joint counts. The hypothesis settings are fixed and derandomised
so CI runs are reproducible and stay within a few seconds.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest
from conftest import BVH_DIR
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vrz_cli.io.bvh import MAX_JOINTS, BvhFile, local_transforms, parse_bvh
from vrz_cli.errors import ParseError


FUZZ = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

SMALL_FILES = ["bvhio_example.bvh", "sinusoidal.bvh", "usdBVHAnim_test_bvh.bvh", "cmu16/16_50.bvh"]


SAMPLES = {name: (BVH_DIR / name).read_bytes() for name in SMALL_FILES}
SYNTHETIC = (
    b"HIERARCHY\nROOT A\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    b"\tJOINT B\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    b"\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n}\n"
    b"MOTION\nFrames: 2\nFrame Time: .0083333\n1 2 3 4 5 6 7 8 9\n1 2 3 4 5 6 7 8 9\n"
)
MUTATION_SOURCES = [SYNTHETIC, *SAMPLES.values()]


def outcome(payload: bytes | str, *, lenient: bool = False) -> BvhFile | None:
    """Parse and check the result's invariants; a ParseError must carry a line."""
    try:
        result = parse_bvh(payload, lenient=lenient)
    except ParseError as error:
        assert re.fullmatch(r"<string>:[1-9][0-9]*", error.where or ""), error.where
        return None
    assert isinstance(result, BvhFile)
    joint_count = result.joint_count
    assert joint_count >= 1
    assert result.parents.shape == (joint_count,) and np.all(result.parents < np.arange(joint_count))
    assert result.offsets.shape == (joint_count, 3) and np.isfinite(result.offsets).all()
    assert result.motion.shape == (result.frame_count, sum(len(names) for names in result.channels))
    assert np.isfinite(result.motion).all()
    assert result.frame_time > 0
    assert len(result.joint_lines) == joint_count
    return result


@FUZZ
@given(st.binary(max_size=3000), st.booleans())
def test_random_bytes(payload, lenient):
    outcome(payload, lenient=lenient)


@FUZZ
@given(st.binary(max_size=2000), st.booleans())
def test_random_bytes_after_a_valid_start(tail, lenient):
    outcome(b"HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n" + tail, lenient=lenient)
    outcome(SYNTHETIC[: SYNTHETIC.index(b"1 2 3")] + tail, lenient=lenient)


@FUZZ
@given(st.text(max_size=400), st.booleans())
def test_random_text(text, lenient):
    outcome("HIERARCHY\n" + text, lenient=lenient)


@FUZZ
@given(name=st.sampled_from(SMALL_FILES + ["01_01.bvh"]), fraction=st.floats(min_value=0.0, max_value=1.0))
def test_truncations_of_real_files(name, fraction):
    raw = SAMPLES.get(name) or (BVH_DIR / name).read_bytes()
    cut = int(fraction * len(raw))
    truncated = raw[:cut]
    full = parse_bvh(raw)
    outcome(truncated)
    lenient = outcome(truncated, lenient=True)
    header_end = raw.index(b"\n", raw.index(b"Frame Time")) + 1
    if cut >= header_end:
        # A cut inside the motion block is recoverable: a prefix of the frames,
        # all exact except perhaps a last row whose final number was cut short.
        assert lenient is not None
        assert lenient.frame_count <= full.frame_count
        np.testing.assert_array_equal(lenient.motion[:-1], full.motion[: max(lenient.frame_count - 1, 0)])


REPLACEMENTS = [
    "nan", "NaN", "inf", "-inf", "1e999", "-1e400", "1e308", "9" * 400, "9" * 5000, "-" + "0" * 5000 + "1", "garbage", "0x1F", "1,5", "",
    "{", "}", "{{", "}}", "CHANNELS", "CHANNELS 99999999999999999999", "CHANNELS -1", "CHANNELS 7",
    "ROOT", "JOINT", "End Site", "OFFSET", "MOTION", "Frames:", "Frame Time:", "Frames: 99999999999999",
    "\x00", "\xff", "\u2028", "\x0c", "\r", "Xrotation", "Wrotation", "-", ".", "e5", "+", "1e-400",
]


@FUZZ
@given(
    source=st.sampled_from(MUTATION_SOURCES),
    edits=st.lists(st.tuples(st.integers(min_value=0), st.sampled_from(REPLACEMENTS)), min_size=1, max_size=4),
    lenient=st.booleans(),
)
def test_token_mutations(source, edits, lenient):
    pieces = re.split(r"(\s+)", source.decode("latin-1"))
    token_positions = [index for index, piece in enumerate(pieces) if piece and not piece.isspace()]
    for choice, replacement in edits:
        pieces[token_positions[choice % len(token_positions)]] = replacement
    outcome("".join(pieces), lenient=lenient)
    outcome("".join(pieces).encode("utf-8"), lenient=lenient)


@FUZZ
@given(source=st.sampled_from(MUTATION_SOURCES), index=st.integers(min_value=0), lenient=st.booleans())
def test_removed_lines(source, index, lenient):
    lines = source.split(b"\n")
    del lines[index % len(lines)]
    outcome(b"\n".join(lines), lenient=lenient)


@FUZZ
@given(frames=st.integers(min_value=0, max_value=10**17), lenient=st.booleans())
def test_any_declared_frame_count(frames, lenient):
    payload = SYNTHETIC.replace(b"Frames: 2", b"Frames: %d" % frames)
    result = outcome(payload, lenient=lenient)
    if frames == 2 or lenient:
        assert result is not None and result.frame_count == min(frames, 2)
    else:
        assert result is None


@pytest.mark.parametrize("lenient", [False, True])
def test_deep_nesting_is_rejected_without_recursion(lenient):
    depth = 100_000
    text = (
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
        + "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n" * depth
        + "}\n" * (depth + 1)
        + "MOTION\nFrames: 1\nFrame Time: 0.1\n\n"
    )
    start = time.perf_counter()
    with pytest.raises(ParseError, match=str(MAX_JOINTS)):
        parse_bvh(text, lenient=lenient)
    assert time.perf_counter() - start < 5.0


def test_deep_nesting_below_the_limit_parses():
    depth = MAX_JOINTS - 1
    text = (
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Zrotation\n"
        + "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 1 Xrotation\n" * depth
        + "}\n" * (depth + 1)
        + "MOTION\nFrames: 2\nFrame Time: 0.1\n"
        + (" ".join(["1"] * (depth + 1)) + "\n") * 2
    )
    parsed = parse_bvh(text)
    assert parsed.joint_count == depth + 1
    assert parsed.parents[-1] == depth - 1
    translations, rotations = local_transforms(parsed)
    assert translations.shape == (2, depth + 1, 3) and rotations.shape == (2, depth + 1, 4)


def test_unclosed_deep_nesting_is_a_parse_error():
    text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\n" + "JOINT j\n{\nOFFSET 0 1 0\n" * 1000
    with pytest.raises(ParseError, match="file ends"):
        parse_bvh(text)
    with pytest.raises(ParseError):
        parse_bvh("HIERARCHY\n" + "{\n" * 100_000)


def test_a_million_joints_fail_fast():
    text = (
        "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 0\n"
        + "JOINT j\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation Yrotation\n}\n" * 1_000_000
        + "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n"
    )
    start = time.perf_counter()
    with pytest.raises(ParseError, match=f"more than {MAX_JOINTS} joints") as caught:
        parse_bvh(text)
    elapsed = time.perf_counter() - start
    assert elapsed < 5.0, f"rejecting 10^6 joints took {elapsed:.2f} s"
    # Rejected at the first joint over the limit: line 6 is the first JOINT, 5 lines each.
    assert caught.value.where == f"<string>:{6 + 5 * (MAX_JOINTS - 1)}"


def test_a_long_motion_line_and_huge_channel_count():
    with pytest.raises(ParseError, match="expected 9"):
        parse_bvh(SYNTHETIC + b" 1" * 1_000_000)
    with pytest.raises(ParseError, match="outside 0..6"):
        parse_bvh(SYNTHETIC.replace(b"CHANNELS 3", b"CHANNELS 1000000000000"))


@pytest.mark.parametrize("digits", [19, 5000])
def test_integers_too_long_for_int_are_parse_errors(digits):
    # Python's int() refuses more than 4300 digits with a ValueError.
    huge = b"9" * digits
    for payload in (SYNTHETIC.replace(b"Frames: 2", b"Frames: " + huge), SYNTHETIC.replace(b"CHANNELS 3", b"CHANNELS " + huge)):
        for lenient in (False, True):
            with pytest.raises(ParseError):
                parse_bvh(payload, lenient=lenient)


@FUZZ
@given(st.sampled_from(MUTATION_SOURCES))
def test_strict_success_implies_identical_lenient_result(source):
    strict = outcome(source)
    lenient = outcome(source, lenient=True)
    assert strict is not None and lenient is not None
    np.testing.assert_array_equal(strict.motion, lenient.motion)
    assert strict.joint_names == lenient.joint_names
