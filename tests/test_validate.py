"""validate and info on corrupt assets: one line per asset that cannot be opened, the others still checked.

The corrupt layers are real files: a crate (usdc) layer and a text (usda)
layer cut short, random bytes in place of a layer, a cut root layer, and an
asset folder whose path holds a newline.
"""

from __future__ import annotations

import json
import random
import shutil

import pytest
from click.testing import CliRunner

from conftest import BVH_DIR
from vrz_cli.cli import cli
from vrz_cli.errors import BadDataError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.info import asset_info
from vrz_cli.validate import validate


def _cut(path, keep: float) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: int(len(data) * keep)])


def _garbage(path) -> None:
    path.write_bytes(random.Random(7).randbytes(4096))


CORRUPTIONS = {
    "truncated-usdc": ("motion.usdc", lambda path: _cut(path, 0.3)),
    "truncated-usda": ("skeleton.usda", lambda path: _cut(path, 0.5)),
    "garbage-sublayer": ("skeleton.usda", _garbage),
    "garbage-root": ("clip.usda", _garbage),
    "truncated-root": ("clip.usda", lambda path: _cut(path, 0.4)),
    "empty-usdc": ("motion.usdc", lambda path: path.write_bytes(b"")),
}


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A clean asset ``clip`` whose motion layer is crate (usdc)."""
    root = tmp_path_factory.mktemp("good")
    shutil.copy(BVH_DIR / "35_17.bvh", root / "clip.bvh")
    return import_bvh(root / "clip.bvh", root, ImportBvhOptions(skin=None, layer_format="usdc")).asset_path.parent


@pytest.fixture()
def corrupt(good, tmp_path):
    """One corrupt copy of the asset per kind, under ``tmp_path/<kind>/clip``; the layer at fault per kind."""
    assets = {}
    for kind, (layer, damage) in CORRUPTIONS.items():
        folder = tmp_path / kind / "clip"
        shutil.copytree(good, folder)
        damage(folder / layer)
        assets[kind] = (folder, folder / layer)
    newline = tmp_path / "new\nline" / "clip"
    shutil.copytree(good, newline)
    assets["newline-in-path"] = (newline, None)
    return assets


def _stderr_lines(result):
    return [line for line in result.stderr.splitlines() if line]


@pytest.mark.parametrize("kind", [*CORRUPTIONS, "newline-in-path"])
def test_validate_reports_one_line_per_corrupt_asset_and_checks_the_rest(kind, corrupt, good):
    folder, layer = corrupt[kind]
    result = CliRunner().invoke(cli, ["validate", str(folder), str(good)])
    assert result.exit_code == 1
    errors = [line for line in _stderr_lines(result) if line.startswith("vrz validate: error: ")]
    assert len(errors) == 1, result.stderr
    line = errors[0]
    assert line.startswith("vrz validate: error: cannot open layer: ")
    if layer is not None:
        assert line.endswith(f"({layer})"), line
    else:
        assert "control characters" in line and line.endswith(f"({str(folder)!r})".replace("'", "")), line
    # No USD C++ text: no multi-line errors, no "Warning: in …" diagnostics, no internal error.
    assert _stderr_lines(result) == [line, "2 checked: 1 errors, 0 warnings"], result.stderr
    assert "internal error" not in result.stderr
    assert not validate([good]).failed


def test_no_usd_diagnostics_reach_the_terminal(corrupt, good):
    """USD prints its warnings to the process's stderr itself (not sys.stderr), so this runs the real command."""
    import subprocess
    import sys

    bad = [str(corrupt[kind][0]) for kind in ("truncated-usdc", "garbage-sublayer", "truncated-usda")]
    for command in (["validate", *bad, str(good)], ["info", *bad, str(good)]):
        completed = subprocess.run([sys.executable, "-m", "vrz_cli.cli", *command], capture_output=True, text=True, timeout=120)
        assert completed.returncode == 1
        lines = completed.stderr.splitlines()
        errors = [line for line in lines if line.startswith(f"vrz {command[0]}: error: cannot open layer: ")]
        assert len(errors) == 3 and len(lines) == 3 + (command[0] == "validate"), completed.stderr


def test_validate_reports_every_bad_asset_and_the_findings_of_the_good_ones(corrupt, good, tmp_path):
    from pxr import Sdf

    findings_asset = tmp_path / "finding" / "clip"
    shutil.copytree(good, findings_asset)
    layer = Sdf.Layer.FindOrOpen(str(findings_asset / "clip.usda"))
    layer.defaultPrim = "NoSuchPrim"
    layer.Save()
    paths = [folder for folder, _ in corrupt.values()] + [findings_asset, good]
    result = CliRunner().invoke(cli, ["validate", *map(str, paths)])
    assert result.exit_code == 1
    errors = [line for line in _stderr_lines(result) if line.startswith("vrz validate: error: cannot open layer: ")]
    assert len(errors) == len(corrupt), result.stderr
    assert "root layer has no defaultPrim" in result.stdout, "the findings of an asset after the bad ones are still shown"
    assert f"{len(paths)} checked" in result.stderr
    as_json = json.loads(CliRunner().invoke(cli, ["validate", "--json", *map(str, paths)]).stdout)
    assert sum(1 for finding in as_json if finding["check"] == "open") == len(corrupt)


@pytest.mark.parametrize("kind", [*CORRUPTIONS, "newline-in-path"])
def test_info_on_a_corrupt_asset_is_one_line_exit_1(kind, corrupt):
    folder, layer = corrupt[kind]
    result = CliRunner().invoke(cli, ["info", str(folder)])
    assert result.exit_code == 1
    assert len(_stderr_lines(result)) == 1, result.stderr
    assert _stderr_lines(result)[0].startswith("vrz info: error: cannot open layer: ")
    if layer is not None:
        assert _stderr_lines(result)[0].endswith(f"({layer})")
    with pytest.raises(BadDataError, match="cannot open layer"):
        asset_info(folder)


def test_info_on_several_assets_shows_the_good_ones_and_exits_1(corrupt, good):
    folder, layer = corrupt["truncated-usdc"]
    result = CliRunner().invoke(cli, ["info", str(folder), str(good)])
    assert result.exit_code == 1
    assert _stderr_lines(result) == [f"vrz info: error: cannot open layer: {_crate_message(layer)} ({layer})"]
    assert "clip.usda" in result.stdout and "clip clip" not in result.stderr
    listed = json.loads(CliRunner().invoke(cli, ["info", "--json", str(folder), str(good)]).stdout)
    assert [summary["asset"] for summary in listed] == ["clip.usda"]


def _crate_message(layer) -> str:
    from pxr import Sdf, Tf

    from vrz_cli.usd.asset_info import tf_message

    try:
        Sdf.Layer.FindOrOpen(str(layer))
    except Tf.ErrorException as error:
        return tf_message(error)
    raise AssertionError(f"{layer} opened")


@pytest.mark.parametrize("command", ["export-gltf", "export-bvh", "retarget"])
def test_every_step_refuses_a_corrupt_layer_in_one_line(corrupt, tmp_path, command):
    """Not only validate/info: a step reading an asset with a cut crate layer stops with one line, writing nothing."""
    assert "truncated-usdc" in corrupt
    folder, layer = corrupt["truncated-usdc"]
    output = tmp_path / "written"
    args = {"export-gltf": [str(folder), "-o", str(output) + ".glb", "--no-validate"],
            "export-bvh": [str(folder), "-o", str(output) + ".bvh"],
            "retarget": [str(folder), "--to", str(folder), "-o", str(output)]}[command]
    result = CliRunner().invoke(cli, [command, *args])
    lines = result.stderr.strip().splitlines()
    assert result.exit_code == 1, result.stderr
    assert len(lines) == 1 and lines[0].startswith(f"vrz {command}: error: cannot open layer"), result.stderr
    assert str(layer) in lines[0]
    assert not list(tmp_path.glob("written*"))
