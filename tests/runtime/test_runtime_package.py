"""The runtime page as built and shipped: ``runtime_dir()``, the esbuild bundle, nothing from a network."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from runtime.runtime_tools import NODE_MODULES, REPOSITORY
from support.tools import in_ci
from vrz_cli.errors import EXIT_BAD_DATA
from vrz_cli.runtime import BUILD_HINT, RUNTIME_FILES, RuntimeMissingError, runtime_dir

BUILD = REPOSITORY / "vrz_cli" / "runtime" / "build.mjs"
REMOTE_IMPORT = re.compile(r"""(?:\bimport\s*\(?\s*|\bfrom\s*)["'](?:https?:)?//""")


def _require_node() -> None:
    """Skip without node and esbuild (fail in CI)."""
    problem = None
    if shutil.which("node") is None:
        problem = "node is not installed"
    elif not (NODE_MODULES / "esbuild" / "package.json").is_file():
        problem = f"{NODE_MODULES / 'esbuild'} is missing (run `npm ci`)"
    if problem is None:
        return
    if in_ci():
        pytest.fail(problem, pytrace=False)
    pytest.skip(problem)


def test_runtime_dir_is_the_built_page():
    folder = runtime_dir()
    assert sorted(path.name for path in folder.iterdir()) == sorted(RUNTIME_FILES)
    html = (folder / "index.html").read_text()
    # Everything the page loads comes from the server that served it.
    assert 'src="/runtime/runtime.js"' in html and 'href="/runtime/runtime.css"' in html
    assert not re.search(r"""(?:src|href)\s*=\s*["'](?:https?:)?//""", html)
    for name in ("runtime.js", "xr-emulate.js"):
        script = (folder / name).read_text()
        assert not REMOTE_IMPORT.search(script), name
    bundle = (folder / "runtime.js").read_text()
    # three.js, three-vrm and VRButton are in the bundle; the page speaks protocol 1.
    for marker in ("VRMC_vrm", "ENTER VR", "immersive-vr", "local-floor", "HRTF", "VRZP"):
        assert marker in bundle, marker
    assert "./xr-emulate.js" in bundle   # loaded only with ?xr=emulate


def test_runtime_dir_names_what_is_missing(tmp_path):
    (tmp_path / "index.html").write_text("<!doctype html>\n")
    with pytest.raises(RuntimeMissingError) as caught:
        runtime_dir(tmp_path)
    assert caught.value.exit_code == EXIT_BAD_DATA
    assert "'runtime.js' is missing" in str(caught.value) and BUILD_HINT in str(caught.value)
    assert str(tmp_path) in str(caught.value)


def _copy_runtime_sources(root: Path) -> Path:
    """The runtime's sources and build script at ``root``/vrz_cli/runtime, with the repository's node_modules."""
    runtime = root / "vrz_cli" / "runtime"
    shutil.copytree(REPOSITORY / "vrz_cli" / "runtime" / "src", runtime / "src")
    shutil.copy2(BUILD, runtime / "build.mjs")
    (root / "node_modules").symlink_to(NODE_MODULES)
    shutil.copy2(REPOSITORY / "package.json", root / "package.json")
    return runtime


def test_build_script_bundles_from_node_modules(tmp_path):
    _require_node()
    runtime = _copy_runtime_sources(tmp_path)
    completed = subprocess.run(["node", str(runtime / "build.mjs")], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stderr
    assert runtime_dir(runtime / "dist") == runtime / "dist"
    assert (runtime / "dist" / "runtime.js").stat().st_size > 100_000


def test_a_failed_build_leaves_the_previous_one(tmp_path):
    _require_node()
    runtime = _copy_runtime_sources(tmp_path)
    out = tmp_path / "built"
    out.mkdir()
    (out / "index.html").write_text("previous\n")
    (runtime / "src" / "main.js").write_text("import { nothing } from './no-such-module.js';\nlet = ;\n")
    completed = subprocess.run(["node", str(runtime / "build.mjs"), "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert completed.returncode == 1
    assert completed.stderr.startswith("build_runtime: ") and 'main.js:2:' in completed.stderr, completed.stderr
    assert (out / "index.html").read_text() == "previous\n"
    assert sorted(path.name for path in tmp_path.iterdir()) == ["built", "node_modules", "package.json", "vrz_cli"]
