"""GLB export without Node: written and unchecked after one warning; ``--validate`` demands the validator.

The validator is made missing for real, the way a user's machine lacks it:
``VRZ_NODE_MODULES`` pointing at an empty folder (no npm package), or a
``PATH`` without ``node``. The commands run as real processes, since the
warning is once per process.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from conftest import BVH_DIR
from support.tools import require_tool
from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.io.gltf.validator import ValidatorUnavailableError

WARNING = "vrz: WARNING: GLB files are written without the Khronos glTF-Validator check: "


@pytest.fixture(scope="module")
def asset(tmp_path_factory):
    root = tmp_path_factory.mktemp("asset")
    return import_bvh(BVH_DIR / "35_17.bvh", root, ImportBvhOptions(skin="rigid")).asset_path.parent


def no_npm_package(tmp_path) -> dict:
    empty = tmp_path / "empty_node_modules"
    empty.mkdir(exist_ok=True)
    return {**os.environ, "VRZ_NODE_MODULES": str(empty)}


def no_node(tmp_path) -> dict:
    empty = tmp_path / "empty_bin"
    empty.mkdir(exist_ok=True)
    environment = {key: value for key, value in os.environ.items() if key != "VRZ_NODE"}
    return {**environment, "PATH": str(empty)}


def vrz(*args, env, cwd):
    return subprocess.run([sys.executable, "-m", "vrz_cli.cli", *map(str, args)], capture_output=True, text=True,
                          env=env, cwd=cwd, timeout=300)


@pytest.mark.parametrize("environment", [no_npm_package, no_node])
def test_export_without_the_validator_writes_the_glb_and_warns_once(asset, tmp_path, environment):
    glb = tmp_path / "walk.glb"
    result = vrz("export-gltf", asset, "-o", glb, env=environment(tmp_path), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert glb.is_file() and glb.read_bytes()[:4] == b"glTF"
    warnings = [line for line in result.stderr.splitlines() if line.startswith("vrz: WARNING: GLB files")]
    assert len(warnings) == 1 and warnings[0].startswith(WARNING), result.stderr
    assert ("npm" in warnings[0]) if environment is no_npm_package else ("node" in warnings[0])
    assert "validator:" not in result.stdout


@pytest.mark.parametrize("environment", [no_npm_package, no_node])
def test_validate_demands_the_validator_and_writes_nothing(asset, tmp_path, environment):
    glb = tmp_path / "walk.glb"
    result = vrz("export-gltf", asset, "-o", glb, "--validate", env=environment(tmp_path), cwd=tmp_path)
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("vrz export-gltf: error: "), result.stderr
    assert not glb.exists() and not list(tmp_path.glob("*.glb*")), "nothing is written when the required check cannot run"


def test_no_validate_says_nothing_about_the_validator(asset, tmp_path):
    result = vrz("export-gltf", asset, "-o", tmp_path / "walk.glb", "--no-validate", env=no_npm_package(tmp_path), cwd=tmp_path)
    assert result.returncode == 0 and "WARNING" not in result.stderr


def test_a_batch_with_glb_warns_once_for_all_its_files(tmp_path):
    library = tmp_path / "library"
    library.mkdir()
    for name in ("35_17.bvh", "cmu16/16_41.bvh"):
        shutil.copy(BVH_DIR / name, library)
    result = vrz("import-bvh", library, "-o", tmp_path / "out", "--glb", "--jobs", "2", "--skin", "none",
                 env=no_npm_package(tmp_path), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert sum(line.startswith(WARNING) for line in result.stderr.splitlines()) == 1, result.stderr
    assert (tmp_path / "out" / "35_17" / "35_17.glb").is_file() and (tmp_path / "out" / "16_41" / "16_41.glb").is_file()
    demanded = vrz("import-bvh", library, "-o", tmp_path / "out2", "--glb", "--validate", "--skin", "none",
                   env=no_npm_package(tmp_path), cwd=tmp_path)
    assert demanded.returncode == 1 and not (tmp_path / "out2" / "35_17").exists(), demanded.stderr


def test_library_validate_true_raises_before_writing(asset, tmp_path, monkeypatch):
    monkeypatch.setenv("VRZ_NODE_MODULES", str(tmp_path))
    with pytest.raises(ValidatorUnavailableError, match="npm install"):
        export_gltf(asset, tmp_path / "walk.glb", ExportGltfOptions(validate=True))
    assert not (tmp_path / "walk.glb").exists()


def test_with_the_validator_every_glb_is_checked_by_default(asset, tmp_path):
    require_tool("gltf-validator")
    result = vrz("export-gltf", asset, "-o", tmp_path / "walk.glb", env=dict(os.environ), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "validator: 0 errors" in result.stdout and "WARNING: GLB" not in result.stderr
    exported = export_gltf(asset, tmp_path / "again.glb", ExportGltfOptions(validate=True))
    assert exported.validator_errors == 0
