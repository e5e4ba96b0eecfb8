"""Running ``vrz`` in-process for tests, and the one-line error every bad input must get."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from vrz_cli.cli import cli

REPO = Path(__file__).resolve().parents[2]
# Small inputs the golden cases already ship.
RUN_BVH = REPO / "tests" / "golden" / "retarget_loa1" / "input" / "run.bvh"
RIGGED_GLB = REPO / "tests" / "golden" / "character_skinned" / "input" / "rigged.glb"


def run(*args):
    """``vrz ARGS…`` through click's CliRunner (paths may be Path objects)."""
    return CliRunner().invoke(cli, [str(arg) for arg in args])


def single_error_line(result, command: str, *, internal: bool = False) -> str:
    """The one stderr line ``vrz <command>: error: …`` of ``result``, asserting there is nothing else.

    ``internal``: the line may report an internal error (tests of that path);
    otherwise an internal error fails the assertion.
    """
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"vrz {command}: error: "), lines[0]
    assert "Traceback" not in result.stderr
    if not internal:
        assert "internal error" not in lines[0], lines[0]
    return lines[0]
