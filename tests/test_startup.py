"""Start-up cost of the ``vrz`` command: what a fresh process imports before any work.

Every command pays for what ``vrz_cli.cli`` imports, so the CLI module and
``vrz --help`` must not pull in the step modules, numpy or the optional heavy
dependencies (Dask, trimesh, xatlas, OpenImageIO, rich, the speech engines…);
each command imports what it uses when it runs. These tests look at
``sys.modules`` in a fresh interpreter, so they fail on a new eager import
rather than on a slow machine.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WALK = Path(__file__).resolve().parents[1] / "samples" / "bvh" / "walk_35_01.bvh"

HEAVY_MODULES = (
    "dask",
    "distributed",
    "trimesh",
    "xatlas",
    "fast_simplification",
    "OpenImageIO",
    "rich",
    "pocketsphinx",
    "DracoPy",
    "hypothesis",
    "vrz_cli.speech.espeak",
    "vrz_cli.speech.festival",
)
# Needed by commands, not by the command line itself.
DEFERRED_MODULES = (
    "numpy",
    "vrz_cli.batch",
    "vrz_cli.import_bvh",
    "vrz_cli.export_bvh",
    "vrz_cli.speech_sync",
    "vrz_cli.hanim",
    "vrz_cli.core.mannequin",
    "multiprocessing",
)


def _modules_after(code: str) -> set[str]:
    """The names in ``sys.modules`` after running ``code`` in a fresh interpreter."""
    script = (
        "import json, sys\n"
        f"{code}\n"
        "sys.stdout.flush()\n"
        "sys.__stdout__.write('\\n@@' + json.dumps(sorted(sys.modules)) + '\\n')\n"
    )
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    marker = completed.stdout.rindex("\n@@")
    return set(json.loads(completed.stdout[marker + 3:]))


def _run_cli(*args: str) -> str:
    return (
        "from vrz_cli.cli import main\n"
        "try:\n"
        f"    main({list(args)!r})\n"
        "except SystemExit as exit_:\n"
        "    assert exit_.code in (0, None), exit_.code\n"
    )


@pytest.mark.parametrize("code", ["import vrz_cli.cli", _run_cli("--help"), _run_cli("hanim", "--help")],
                         ids=["import", "help", "group-help"])
def test_command_line_imports_no_heavy_module(code):
    loaded = _modules_after(code)
    assert "vrz_cli.cli" in loaded  # the check looks at the right process
    heavy = sorted(name for name in HEAVY_MODULES + DEFERRED_MODULES if name in loaded)
    assert heavy == [], f"imported at start-up: {heavy}"


def test_command_help_imports_only_its_own_choices():
    """``vrz import-bvh --help`` reads its choices from the library; speech engines stay unloaded."""
    loaded = _modules_after(_run_cli("import-bvh", "--help"))
    assert "vrz_cli.import_bvh" in loaded  # the defaults are the step's Options
    heavy = sorted(name for name in HEAVY_MODULES + ("vrz_cli.speech_sync", "vrz_cli.batch") if name in loaded)
    assert heavy == [], f"imported for import-bvh --help: {heavy}"


def test_a_one_file_import_loads_neither_dask_nor_a_process_pool(tmp_path):
    """A single-file ``vrz import-bvh`` imports no Dask, rich, process pool or speech engine."""
    loaded = _modules_after(_run_cli("import-bvh", str(WALK), "-o", str(tmp_path / "out"), "--skin", "none"))
    assert "vrz_cli.import_bvh" in loaded
    heavy = sorted(name for name in ("dask", "distributed", "rich", "concurrent.futures.process", "vrz_cli.speech.espeak",
                                     "vrz_cli.speech.festival", "OpenImageIO", "trimesh") if name in loaded)
    assert heavy == [], f"imported by a one-file import: {heavy}"
