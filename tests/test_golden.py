"""Golden tests: every case folder in tests/golden/ is one CLI session with expected outputs.

A case is ``tests/golden/<case>/`` with

* ``case.toml``: ``description`` and ``[[steps]]`` with ``args`` (the vrz
  arguments, run in-process with click's CliRunner, in a scratch folder that
  holds a copy of the case's ``input/``);
* ``expected/``: ``session.txt`` (each step's arguments, exit code, stdout
  and stderr), one ``<asset>.flat.usda`` per asset written (the composed stage
  flattened), ``<file>.gltf.json`` per GLB (its JSON chunk, without the
  binary) and every BVH written.

Texts are normalised: the scratch folder becomes ``<tmp>``, floats are
written with 6 significant digits and ``-0`` is ``0``. Comparison is exact
for all text and numeric for numbers: two numbers agree when they differ by
at most ``ABSOLUTE_TOLERANCE`` + ``RELATIVE_TOLERANCE`` × their magnitude, so
the last bits of float maths on another CPU (or other SIMD kernels) never
fail a case, while any real change in a value still does. ``pytest
--update-golden`` rewrites ``expected/``.
"""

from __future__ import annotations

import json
import re
import shutil
import struct
import tomllib
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from vrz_cli.cli import cli

GOLDEN = Path(__file__).resolve().parent / "golden"
CASES = sorted(path.name for path in GOLDEN.iterdir() if (path / "case.toml").is_file())
# 6 significant digits round to within 5e-6 relative on either side; a value
# near a rounding boundary may land one digit apart, hence 2e-5.
RELATIVE_TOLERANCE = 2e-5
# Lengths are metres, angles radians, weights 0..1: 1e-6 is below anything a
# viewer or a consumer of the asset can notice, and above float32 noise.
ABSOLUTE_TOLERANCE = 1e-6
_FLOAT = re.compile(r"(?<![\w.])-?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def _format_number(match: re.Match) -> str:
    text = match.group(0)
    if re.fullmatch(r"-?\d+", text):
        return "0" if text == "-0" else text
    value = float(text)
    formatted = f"{value:.6g}"
    return "0" if formatted in ("-0", "0") else formatted


def normalise(text: str, scratch: Path) -> str:
    text = text.replace(str(scratch), "<tmp>")
    return _FLOAT.sub(_format_number, text)


def text_differences(actual: str, expected: str, limit: int = 5) -> list[str]:
    """Where ``actual`` and ``expected`` differ: text exactly, numbers within the tolerances.

    Returns up to ``limit`` descriptions (empty when they agree).
    """
    actual_parts, expected_parts = _FLOAT.split(actual), _FLOAT.split(expected)
    actual_numbers, expected_numbers = _FLOAT.findall(actual), _FLOAT.findall(expected)
    if actual_parts != expected_parts or len(actual_numbers) != len(expected_numbers):
        for index, (got, want) in enumerate(zip(actual_parts, expected_parts)):
            if got != want:
                return [f"text differs after {len(''.join(expected_parts[:index]))} characters of text: {got[:80]!r} != {want[:80]!r}"]
        return [f"{len(actual_parts)} text runs, expected {len(expected_parts)}"]
    got = np.array([float(value) for value in actual_numbers])
    want = np.array([float(value) for value in expected_numbers])
    bad = np.flatnonzero(np.abs(got - want) > ABSOLUTE_TOLERANCE + RELATIVE_TOLERANCE * np.maximum(np.abs(got), np.abs(want)))
    return [f"number {index}: {actual_numbers[index]} != {expected_numbers[index]}" for index in bad[:limit]]


def _glb_json(path: Path) -> dict:
    data = path.read_bytes()
    json_length = struct.unpack_from("<I", data, 12)[0]
    return json.loads(data[20:20 + json_length])


def _collect_outputs(scratch: Path) -> dict[str, str]:
    from pxr import Usd

    outputs: dict[str, str] = {}
    for path in sorted(scratch.rglob("*")):
        relative = path.relative_to(scratch)
        if relative.parts[0] == "input" or not path.is_file():
            continue
        if path.suffix == ".usda" and path.parent.name == path.stem:
            stage = Usd.Stage.Open(str(path))
            flat = stage.Flatten().ExportToString()
            outputs[f"{relative}.flat.usda"] = normalise(flat, scratch)
        elif path.suffix == ".glb":
            text = json.dumps(_glb_json(path), indent=1, sort_keys=True)
            outputs[f"{relative}.gltf.json"] = normalise(text, scratch) + "\n"
        elif path.suffix == ".bvh":
            outputs[str(relative)] = normalise(path.read_text(), scratch)
        elif path.suffix == ".jsonl":
            # Wall-clock fields are the only non-deterministic part of a manifest.
            records = [json.loads(line) for line in path.read_text().splitlines()]
            text = "".join(json.dumps({k: v for k, v in r.items() if k != "elapsed"}, sort_keys=True) + "\n" for r in records)
            outputs[str(relative)] = normalise(text, scratch)
    return outputs


def _run_case(case: str, scratch: Path, monkeypatch) -> dict[str, str]:
    spec = tomllib.loads((GOLDEN / case / "case.toml").read_text())
    if (GOLDEN / case / "input").is_dir():
        shutil.copytree(GOLDEN / case / "input", scratch / "input")
    monkeypatch.chdir(scratch)
    runner = CliRunner()
    session = []
    for step in spec["steps"]:
        result = runner.invoke(cli, step["args"], catch_exceptions=False)
        session.append(
            f"$ vrz {' '.join(step['args'])}\nexit: {result.exit_code}\n--- stdout\n{result.stdout}--- stderr\n{result.stderr}"
        )
    outputs = _collect_outputs(scratch)
    outputs["session.txt"] = normalise("\n".join(session), scratch)
    return outputs


@pytest.mark.parametrize("case", CASES)
def test_golden(case, tmp_path, monkeypatch, update_golden):
    scratch = tmp_path / "work"
    scratch.mkdir()
    outputs = _run_case(case, scratch, monkeypatch)
    expected_dir = GOLDEN / case / "expected"
    if update_golden:
        if expected_dir.exists():
            shutil.rmtree(expected_dir)
        for name, text in outputs.items():
            target = expected_dir / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(text)
        return
    expected = {str(path.relative_to(expected_dir)): path.read_text() for path in sorted(expected_dir.rglob("*")) if path.is_file()}
    assert sorted(outputs) == sorted(expected), "the set of output files changed (pytest --update-golden regenerates)"
    for name in expected:
        differences = text_differences(outputs[name], expected[name])
        assert not differences, f"{case}/{name} differs from the golden file: " + "; ".join(differences)


def test_golden_cases_exist():
    assert len(CASES) >= 5
    for case in CASES:
        assert (GOLDEN / case / "expected" / "session.txt").is_file(), f"{case} has no expected output"


def test_comparison_tolerates_float_noise_only():
    assert text_differences("n = (4.6755e-18, 0.994692)", "n = (0, 0.994692)") == []
    assert text_differences("x = 0.1234565", "x = 0.1234564") == []
    assert text_differences("x = 0.124", "x = 0.123")
    assert text_differences("x = 1e-5", "x = 0")
    assert text_differences("y = 1", "x = 1")
    assert text_differences("x = 1, 2", "x = 1")
