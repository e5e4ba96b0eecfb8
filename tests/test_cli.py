"""CLI behaviour in-process: one-line errors, exit codes, no tracebacks, no partial output."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from conftest import BVH_DIR
from vrz_cli.cli import cli


def run(*args):
    return CliRunner().invoke(cli, list(args))


def _single_error_line(result, command):
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"vrz {command}: error: ")
    assert "Traceback" not in result.stderr
    return lines[0]


def test_missing_path_is_usage_error(tmp_path):
    result = run("import-bvh", str(tmp_path / "nope.bvh"), "-o", str(tmp_path / "out"))
    assert result.exit_code == 2
    _single_error_line(result, "import-bvh")


def test_bad_option_value_is_usage_error(tmp_path):
    result = run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--units", "furlong")
    assert result.exit_code == 2
    _single_error_line(result, "import-bvh")


def test_bad_bvh_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 zero\n}\n")
    result = run("import-bvh", str(bad), "-o", str(tmp_path / "out"))
    assert result.exit_code == 1
    line = _single_error_line(result, "import-bvh")
    assert line.endswith(f"({bad}:4)")
    assert not (tmp_path / "out" / "bad").exists()


def test_debug_shows_traceback(tmp_path):
    bad = tmp_path / "bad.bvh"
    bad.write_text("garbage")
    result = CliRunner().invoke(cli, ["--debug", "import-bvh", str(bad), "-o", str(tmp_path / "out")])
    assert result.exit_code != 0
    assert result.exception is not None


def test_non_usd_file_for_info(tmp_path):
    junk = tmp_path / "junk.usda"
    junk.write_text("not usd at all")
    result = run("info", str(junk))
    assert result.exit_code == 1
    line = _single_error_line(result, "info")
    assert str(junk) in line


def test_export_unknown_clip_is_usage_error(tmp_path):
    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none").exit_code == 0
    result = run("export-bvh", str(tmp_path / "35_17"), "--clip", "nope", "-o", str(tmp_path / "x.bvh"))
    assert result.exit_code == 2
    assert "clip_35_17" in _single_error_line(result, "export-bvh")
    assert not (tmp_path / "x.bvh").exists()


def test_info_json_and_text(tmp_path):
    assert run("import-bvh", str(BVH_DIR / "131_01.bvh"), "-o", str(tmp_path), "--skin", "rigid").exit_code == 0
    result = run("info", str(tmp_path / "131_01"), "--json")
    assert result.exit_code == 0
    summary = json.loads(result.stdout)
    assert summary["skeletons"][0]["joints"] == 31
    assert summary["skeletons"][0]["hanimConvention"] == "cmu-3dsmax"
    assert summary["clips"][0]["frames"] == 994
    assert summary["meshes"][0]["mannequin"] == "rigid"
    assert len(summary["sites"]) == 7, "one _tip site per End Site"
    assert {layer["entity"] for layer in summary["layers"]} == {"skeleton", "motion", "integument", "musculature", "speech", "graph"}
    text = run("info", str(tmp_path / "131_01")).stdout
    assert "cmu-3dsmax" in text and "994 frames" in text


def test_validate_reports_schema_findings(tmp_path):
    from pxr import Sdf, Usd, Vt

    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none").exit_code == 0
    clean = run("validate", str(tmp_path / "35_17"))
    assert clean.exit_code == 0, clean.stdout
    # Break the asset the way a careless tool would: unknown H-Anim names, a site on a missing joint.
    skeleton_layer = tmp_path / "35_17" / "skeleton.usda"
    stage = Usd.Stage.Open(str(tmp_path / "35_17" / "35_17.usda"))
    stage.SetEditTarget(Usd.EditTarget(Sdf.Layer.Find(str(skeleton_layer))))
    skel = stage.GetPrimAtPath("/Humanoid_35_17/Skeleton")
    names = list(skel.GetAttribute("hanim:joints").Get())
    names[3] = "l_kneee"
    skel.GetAttribute("hanim:joints").Set(Vt.TokenArray(names))
    site = next(prim for prim in stage.Traverse() if prim.GetTypeName() == "HAnimSite")
    site.GetAttribute("hanim:joint").Set("NoSuchJoint")
    stage.GetEditTarget().GetLayer().Save()
    broken = run("validate", str(tmp_path / "35_17"))
    assert broken.exit_code == 1
    assert "unknown H-Anim joint name 'l_kneee'" in broken.stdout
    assert "'NoSuchJoint'" in broken.stdout
    assert all(": error: " in line or ": warning: " in line or ": info: " in line for line in broken.stdout.splitlines())


def test_validate_glb_runs_khronos_validator(tmp_path):
    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none", "--glb").exit_code == 0
    glb = tmp_path / "35_17" / "35_17.glb"
    assert run("validate", str(glb)).exit_code == 0
    data = bytearray(glb.read_bytes())
    data[12:16] = (len(data) * 4).to_bytes(4, "little")  # JSON chunk length far past the end
    broken = tmp_path / "broken.glb"
    broken.write_bytes(bytes(data))
    result = run("validate", str(broken))
    assert result.exit_code == 1
    assert "broken.glb" in result.stdout and ": error: " in result.stdout


def test_hanim_skeleton_command(tmp_path):
    result = run("hanim", "skeleton", "--loa", "2", "-o", str(tmp_path / "ref"))
    assert result.exit_code == 0
    assert "71 joints" in result.stdout
    assert run("validate", str(tmp_path / "ref")).exit_code == 0
    again = run("hanim", "skeleton", "--loa", "2", "-o", str(tmp_path / "ref"))
    assert again.exit_code == 2, "existing output needs --force"


def test_demo_writes_and_validates(tmp_path):
    result = run("demo", "-o", str(tmp_path / "demo"))
    assert result.exit_code == 0, result.stderr
    assert "glTF-Validator: 0 errors" in result.stdout
    assert "validated" in result.stdout and "1 errors" not in result.stdout
    assert list((tmp_path / "demo").glob("*.glb"))


def test_internal_error_has_its_own_exit_code(tmp_path, monkeypatch):
    """A bug (any non-VrzError exception) exits 3, not 1 like bad data, with one line that asks for --debug."""
    import vrz_cli.export_bvh as export_bvh_module

    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none").exit_code == 0

    def broken(*args, **kwargs):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(export_bvh_module, "export_bvh", broken)
    result = run("export-bvh", str(tmp_path / "35_17"), "-o", str(tmp_path / "x.bvh"))
    assert result.exit_code == 3
    line = _single_error_line(result, "export-bvh")
    assert "internal error: ZeroDivisionError" in line and line.endswith("(rerun with --debug)")


def test_output_exists_is_usage_error_naming_the_flag(tmp_path):
    """An existing output is exit 2 in every step; the library names ``force``, the CLI shows ``--force``."""
    from vrz_cli.errors import UsageError
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton

    assert run("hanim", "skeleton", "-o", str(tmp_path / "ref")).exit_code == 0
    with pytest.raises(UsageError) as raised:
        hanim_skeleton(tmp_path / "ref", HanimSkeletonOptions())
    assert "force=True" in str(raised.value) and "--force" not in str(raised.value)
    assert raised.value.exit_code == 2
    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none").exit_code == 0
    (tmp_path / "taken").mkdir()
    for args in (("hanim", "skeleton", "-o", str(tmp_path / "ref")),
                 ("retarget", str(tmp_path / "35_17"), "--to", str(tmp_path / "ref"), "-o", str(tmp_path / "taken"))):
        result = run(*args)
        assert result.exit_code == 2, result.stderr
        assert "(use --force to replace it)" in _single_error_line(result, " ".join(args[:2]) if args[0] == "hanim" else args[0])


def test_library_parameter_names_become_flags(tmp_path):
    """``layer_format`` in a library message reads ``--format`` on the command line."""
    from vrz_cli.errors import UsageError
    from vrz_cli.import_bvh import ImportBvhOptions, import_bvh

    with pytest.raises(UsageError) as raised:
        import_bvh(BVH_DIR / "35_17.bvh", tmp_path, ImportBvhOptions(layer_format="usdz"))
    assert str(raised.value).startswith("layer_format must be usda, usdc or auto")
    from vrz_cli.cli import cli_message

    assert cli_message(raised.value, ["import-bvh"]).startswith("--format must be usda, usdc or auto")


def test_permission_denied_is_usage_error(tmp_path, monkeypatch):
    import vrz_cli.export_bvh as export_bvh_module

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied", str(tmp_path / "x.bvh"))

    monkeypatch.setattr(export_bvh_module, "export_bvh", denied)
    assert run("import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none").exit_code == 0
    result = run("export-bvh", str(tmp_path / "35_17"), "-o", str(tmp_path / "x.bvh"))
    assert result.exit_code == 2
    assert "permission denied" in _single_error_line(result, "export-bvh")


def test_flag_defaults_come_from_the_options():
    """The CLI's defaults are the library's: one place sets each."""
    import dataclasses

    from vrz_cli.cli import import_bvh_command
    from vrz_cli.import_bvh import ImportBvhOptions

    defaults = {field.name: field.default for field in dataclasses.fields(ImportBvhOptions)}
    params = {param.name: param.default for param in import_bvh_command.params}
    for name in ("up_axis", "position_channels", "layer_format", "skin"):
        assert name in params and name in defaults
        assert params[name] == defaults[name], name
