"""The layered asset: views, controllers, layer confinement and atomic writes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import vrz_cli  # noqa: F401  (registers the schemas)
from vrz_cli.errors import BadDataError, LayerPermissionError, UsageError
from vrz_cli.usd.asset_folder import ENTITIES
from vrz_cli.usd.stage import Asset, StageSettings


def _new_asset(tmp_path: Path, name: str = "hero", **settings) -> Path:
    with Asset.create(tmp_path / name, StageSettings(**settings)):
        pass
    return tmp_path / name / f"{name}.usda"


def test_new_asset_layout(tmp_path):
    from pxr import Usd, UsdGeom

    root = _new_asset(tmp_path, up_axis="Z", meters_per_unit=0.01, time_codes_per_second=120.0)
    stage = Usd.Stage.Open(str(root))
    assert stage.GetDefaultPrim().GetPath() == "/Hero"
    assert stage.GetDefaultPrim().GetTypeName() == "SkelRoot"
    assert UsdGeom.GetStageUpAxis(stage) == "Z"
    assert UsdGeom.GetStageMetersPerUnit(stage) == pytest.approx(0.01)
    assert stage.GetRootLayer().pseudoRoot.HasInfo("metersPerUnit")
    assert stage.GetTimeCodesPerSecond() == 120.0
    sublayers = [Path(p).stem for p in stage.GetRootLayer().subLayerPaths]
    assert sorted(sublayers) == sorted(ENTITIES)
    for entity in ENTITIES:
        assert (root.parent / f"{entity}.usda").is_file()
    # No staging folders left behind.
    assert [p.name for p in tmp_path.iterdir()] == ["hero"]


def test_view_reports_changes_since_last_look(tmp_path):
    from pxr import UsdSkel

    asset = Asset.open(_new_asset(tmp_path))
    view = asset.view()
    assert not view.changes()
    with asset.controller("skeleton") as controller:
        UsdSkel.Skeleton.Define(controller.stage, "/Hero/Skeleton")
    changes = view.changes()
    assert "/Hero/Skeleton" in {str(p) for p in changes.prim_paths()}
    assert not view.changes(), "changes are reported once"
    with asset.controller("skeleton") as controller:
        controller.stage.GetPrimAtPath("/Hero/Skeleton").CreateAttribute("vrz:flag", _bool()).Set(True)
    changed = {str(p) for p in view.changes().attribute_paths()}
    assert "/Hero/Skeleton.vrz:flag" in changed
    view.close()


def _bool():
    from pxr import Sdf

    return Sdf.ValueTypeNames.Bool


def test_controller_writes_only_its_layer(tmp_path):
    root = _new_asset(tmp_path)
    asset = Asset.open(root)
    with asset.controller("motion") as controller:
        assert controller.stage.GetEditTarget().GetLayer() == asset.layer("motion")
        controller.stage.DefinePrim("/Hero/Motion", "Scope")
    assert "Motion" in (root.parent / "motion.usda").read_text()
    assert "Motion" not in (root.parent / "skeleton.usda").read_text()


def test_controller_refuses_foreign_layer_and_writes_nothing(tmp_path):
    root = _new_asset(tmp_path)
    before = {entity: (root.parent / f"{entity}.usda").read_bytes() for entity in ENTITIES}
    asset = Asset.open(root)
    with pytest.raises(LayerPermissionError) as raised:
        with asset.controller("motion") as controller:
            controller.stage.DefinePrim("/Hero/Motion", "Scope")
            controller.stage.SetEditTarget(asset.layer("skeleton"))
            controller.stage.DefinePrim("/Hero/Intruder")
    assert raised.value.exit_code == 2
    assert "skeleton.usda" in str(raised.value)
    after = {entity: (root.parent / f"{entity}.usda").read_bytes() for entity in ENTITIES}
    assert after == before
    assert not asset.stage.GetPrimAtPath("/Hero/Intruder")


def test_edit_target_for_other_entity_is_refused(tmp_path):
    asset = Asset.open(_new_asset(tmp_path))
    with asset.controller("speech") as controller:
        assert controller.edit_target_for("speech").GetLayer() == asset.layer("speech")
        with pytest.raises(LayerPermissionError):
            controller.edit_target_for("integument")


def test_failed_step_leaves_previous_layer(tmp_path):
    root = _new_asset(tmp_path)
    asset = Asset.open(root)
    with asset.controller("graph") as controller:
        controller.stage.DefinePrim("/Hero/First", "Scope")
    before = (root.parent / "graph.usda").read_bytes()
    with pytest.raises(RuntimeError):
        with asset.controller("graph") as controller:
            controller.stage.DefinePrim("/Hero/Second", "Scope")
            raise RuntimeError("step failed half way")
    assert (root.parent / "graph.usda").read_bytes() == before
    assert not asset.stage.GetPrimAtPath("/Hero/Second")


def test_atomic_write_survives_injected_failure(tmp_path, monkeypatch):
    """A crash between writing the temporary file and the rename keeps the old layer."""
    import vrz_cli.usd.stage as stage_module

    root = _new_asset(tmp_path)
    asset = Asset.open(root)
    with asset.controller("musculature") as controller:
        controller.stage.DefinePrim("/Hero/Old", "Scope")
    before = (root.parent / "musculature.usda").read_bytes()

    def failing_replace(source, destination):
        raise OSError("disk full (injected)")

    monkeypatch.setattr(stage_module.os, "replace", failing_replace)
    with pytest.raises(OSError):
        with asset.controller("musculature") as controller:
            controller.stage.DefinePrim("/Hero/New", "Scope")
    monkeypatch.undo()
    assert (root.parent / "musculature.usda").read_bytes() == before
    leftovers = [p.name for p in root.parent.iterdir() if p.name.startswith(".")]
    assert leftovers == []


def test_failed_creation_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError):
        with Asset.create(tmp_path / "broken", StageSettings()):
            raise RuntimeError("import failed")
    assert list(tmp_path.iterdir()) == []


def test_failed_recreation_keeps_previous_asset(tmp_path):
    root = _new_asset(tmp_path)
    original = root.read_bytes()
    with pytest.raises(RuntimeError):
        with Asset.create(tmp_path / "hero", StageSettings(time_codes_per_second=30), force=True):
            raise RuntimeError("import failed")
    assert root.read_bytes() == original
    assert sorted(p.name for p in tmp_path.iterdir()) == ["hero"]


def test_existing_output_needs_force(tmp_path):
    _new_asset(tmp_path)
    with pytest.raises(UsageError):
        with Asset.create(tmp_path / "hero", StageSettings()):
            pass


def test_open_errors(tmp_path):
    with pytest.raises(UsageError):
        Asset.open(tmp_path / "missing")
    junk = tmp_path / "junk.usda"
    junk.write_text("this is not usd\n")
    with pytest.raises(BadDataError):
        Asset.open(junk)
    empty_folder = tmp_path / "folder"
    empty_folder.mkdir()
    with pytest.raises(UsageError):
        Asset.open(empty_folder)


def test_open_many_keeps_order_and_reports_the_first_bad_asset(tmp_path):
    roots = [_new_asset(tmp_path, name) for name in ("alpha", "beta", "gamma", "delta")]
    assert [asset.root_path.name for asset in Asset.open_many(roots, workers=2)] == [
        "alpha.usda", "beta.usda", "gamma.usda", "delta.usda"]
    # Two bad assets (never opened before, so no layer is cached): the error is the first one's in the given
    # order, whichever thread failed first.
    bad = [_new_asset(tmp_path, name) for name in ("epsilon", "zeta")]
    for root in bad:
        (root.parent / "motion.usda").write_text("#usda 1.0\n(\n")
    with pytest.raises(BadDataError) as raised:
        Asset.open_many([roots[0], bad[0], roots[2], bad[1]], workers=2)
    assert "epsilon" in str(raised.value.where)


def test_asset_output_is_deterministic(tmp_path):
    first = _new_asset(tmp_path / "a")
    second = _new_asset(tmp_path / "b")
    for entity in (*ENTITIES, "hero"):
        name = f"{entity}.usda"
        assert (first.parent / name).read_bytes() == (second.parent / name).read_bytes()
    assert os.fspath(tmp_path) not in first.read_text()


def test_asset_named_after_a_layer_is_refused(tmp_path):
    with pytest.raises(UsageError, match="named after a layer"):
        with Asset.create(tmp_path / "motion", StageSettings()):
            pass
    assert not (tmp_path / "motion").exists()
