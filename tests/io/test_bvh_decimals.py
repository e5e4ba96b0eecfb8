"""The motion block's plain-decimal reader gives ``float()``'s values bit for bit, and refuses everything else."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.io.bvh.decimals import parse_plain_decimals

SAMPLES = Path(__file__).resolve().parents[2] / "samples" / "bvh"


@st.composite
def plain_decimal(draw) -> str:
    """``[+-]digits[.digits]``, at most 16 characters and 15 digits, at least one digit."""
    sign = draw(st.sampled_from(["", "", "-", "+"]))
    whole = draw(st.text("0123456789", max_size=15))
    point = draw(st.booleans())
    fraction = draw(st.text("0123456789", max_size=15 - len(whole))) if point else ""
    if not whole and not fraction:
        whole = draw(st.sampled_from("0123456789"))
    token = sign + whole + ("." if point else "") + fraction
    return token[:16] if len(token) > 16 else token


def _bits(values) -> bytes:
    return np.asarray(values, dtype=np.float64).tobytes()


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 6), st.integers(1, 7), st.data())
def test_plain_decimals_read_as_float_reads_them(rows, columns, data):
    tokens = [data.draw(plain_decimal()) for _ in range(rows * columns)]
    separators = [data.draw(st.sampled_from([" ", "  ", "\t", " \t "])) for _ in tokens]
    lines = []
    for row in range(rows):
        cells = range(row * columns, (row + 1) * columns)
        lines.append(data.draw(st.sampled_from(["", " ", "\t"])) + "".join(tokens[i] + separators[i] for i in cells))
    block = ("\n" + data.draw(st.sampled_from(["", "\n", " \n"]))).join(lines) + data.draw(st.sampled_from(["", "\n", "\n\n"]))
    values = parse_plain_decimals(block.encode("ascii"), rows, columns)
    assert values is not None, block
    assert values.shape == (rows, columns)
    assert _bits(values.ravel()) == _bits([float(token) for token in tokens])


@pytest.mark.parametrize("token", ["-0", "-0.0000", "+0.", ".5", "-.5", "5.", "000000000000001", "123456789012345",
                                   "0.000000000000001", "-999999999999999", "9007199254740991", "9007199254740992",
                                   "-1.5", "1234567890.123456"])
def test_edge_tokens(token):
    values = parse_plain_decimals(f"{token} 1\n2 {token}\n".encode(), 2, 2)
    if len(token) > 16 or int(token.lstrip("+-").replace(".", "")) >= 2 ** 53:
        assert values is None  # longer than 16 characters or digits beyond an exact double: the general reader
        return
    assert _bits(values.ravel()) == _bits([float(token), 1.0, 2.0, float(token)])


@pytest.mark.parametrize("block", [
    b"1e5 2\n3 4\n",          # exponent
    b"1E5 2\n3 4\n",
    b"1.2.3 2\n3 4\n",        # two points
    b"1-2 2\n3 4\n",          # a sign inside
    b"- 2\n3 4\n",            # no digit
    b". 2\n3 4\n",
    b"+-1 2\n3 4\n",
    b"12345678901234567 2\n3 4\n",  # 17 characters
    b"1 2 3\n4\n",            # rows split across lines
    b"1 2\n3 4\n5 6\n",       # more values than rows × columns
    b"1 2\n3\n",              # fewer
    b"1 2 3 4\n",             # two rows on one line
])
def test_anything_else_is_left_to_the_general_reader(block):
    assert parse_plain_decimals(block, 2, 2) is None


def test_one_row_and_empty_input():
    assert _bits(parse_plain_decimals(b"  1.5\t-2 \n", 1, 2).ravel()) == _bits([1.5, -2.0])
    assert _bits(parse_plain_decimals(b"\n1.5 -2", 1, 2).ravel()) == _bits([1.5, -2.0])
    assert parse_plain_decimals(b"1 2\n3 4\n", 1, 4) is None  # one row over two lines
    assert parse_plain_decimals(b"", 1, 1) is None
    assert parse_plain_decimals(b"1", 0, 1) is None


@pytest.mark.parametrize("path", sorted(SAMPLES.glob("*.bvh")), ids=lambda path: path.name)
def test_sample_motion_blocks_match_loadtxt(path):
    raw = path.read_bytes().replace(b"\r\n", b"\n")
    header_end = raw.index(b"\n", raw.lower().index(b"frame time")) + 1
    block = raw[header_end:]
    expected = np.loadtxt(io.BytesIO(block), dtype=np.float64, comments=None, ndmin=2)
    values = parse_plain_decimals(block, *expected.shape)
    if values is None:  # a sample with exponents: nothing to compare
        assert b"e" in block.lower()
        return
    assert values.tobytes() == expected.tobytes()


@pytest.mark.parametrize("fault", [None, b"1.2.3", b"1-2", b"-", b"12345678901234567", b"9007199254740993"])
def test_long_blocks_are_read_chunk_by_chunk_to_the_last_token(fault):
    from vrz_cli.io.bvh import decimals

    rows, columns = 1000, 31  # several chunks of tokens, the last one partial
    assert rows * columns > 3 * decimals._CHUNK_TOKENS
    rng = np.random.default_rng(7)
    tokens = [f"{value:.6f}" for value in rng.uniform(-180.0, 180.0, rows * columns)]
    if fault is not None:
        tokens[-5] = fault.decode()  # in the last chunk: every chunk's checks count
    block = "\n".join(" ".join(tokens[row * columns:(row + 1) * columns]) for row in range(rows)).encode() + b"\n"
    values = parse_plain_decimals(block, rows, columns)
    if fault is not None:
        assert values is None
        return
    assert _bits(values.ravel()) == _bits([float(token) for token in tokens])
