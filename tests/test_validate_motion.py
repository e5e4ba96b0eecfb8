"""``vrz validate --motion``: the pose-plausibility rules on every clip of an asset.

Real assets (CMU clips imported with and without their T-pose frame, a walk
retargeted onto the H-Anim LOA-1 reference with its mannequin), and copies
whose clips were edited in USD to break one limit each. Warnings exit 0;
``--strict`` makes them fail.
"""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
from pxr import Usd, UsdSkel, Vt

from conftest import BVH_DIR, SHARED_DATA
from support.cli_tools import run
from support.graph_assets import cut_bvh
from vrz_cli.core import quat
from vrz_cli.core.clip_checks import SPEED_LIMIT_LEGS_PER_S
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.retarget import retarget
from vrz_cli.usd.motion_checks import CalibrationFrameRule, FloorRule, JointSpeedRule, TwistLimitRule, motion_rules
from vrz_cli.validate import validate

MOTION_CHECKS = {"motion-calibration", "motion-twist", "motion-speed", "motion-floor"}


@pytest.fixture(scope="module")
def assets(tmp_path_factory):
    folder = tmp_path_factory.mktemp("motion")
    import_bvh(BVH_DIR / "cmu16" / "16_27.bvh", folder / "kept", ImportBvhOptions(skin="smooth"))
    import_bvh(BVH_DIR / "cmu16" / "16_27.bvh", folder / "dropped", ImportBvhOptions(skin="smooth", drop_calibration_frame=True))
    # Only frame 0 cut by hand: the right arm still drops out of its held T-pose (frames 3 → 4 of the file) in one step.
    held = cut_bvh(BVH_DIR / "cmu16" / "16_23.bvh", folder / "16_23.bvh", 1, 299)
    import_bvh(held, folder / "glitch", ImportBvhOptions(skin=None))
    hanim_skeleton(folder / "loa1", HanimSkeletonOptions(loa=1))
    retarget(folder / "kept" / "16_27", folder / "loa1", folder / "walk_on_loa1")
    return folder


def _motion_findings(result, check=None):
    return [finding for finding in result.findings if finding.check in MOTION_CHECKS and (check is None or finding.check == check)]


def _warnings(result, check=None):
    return [finding for finding in _motion_findings(result, check) if finding.severity == "warning"]


def _edited_copy(source, target, edit):
    """A copy of asset folder ``source`` whose first SkelAnimation ``edit(frame, joints, rotations, translations)`` changes.

    The edit goes into the layer that holds the clip (the motion layer), as a step writing the clip would.
    """
    shutil.copytree(source, target)
    stage = Usd.Stage.Open(str(target / f"{source.name}.usda"))
    prim = next(prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation))
    layer = next(spec.layer for spec in prim.GetPrimStack() if spec.attributes.get("rotations"))
    stage.SetEditTarget(Usd.EditTarget(layer))
    animation = UsdSkel.Animation(prim)
    joints = [str(token) for token in animation.GetJointsAttr().Get()]
    for time in animation.GetRotationsAttr().GetTimeSamples():
        rotations = np.array(animation.GetRotationsAttr().Get(time), dtype=np.float64)
        translations = np.array(animation.GetTranslationsAttr().Get(time), dtype=np.float64)
        rotations, translations = edit(int(time), joints, rotations, translations)
        animation.GetRotationsAttr().Set(Vt.QuatfArray.FromNumpy(rotations.astype(np.float32)), time)
        animation.GetTranslationsAttr().Set(Vt.Vec3fArray.FromNumpy(translations.astype(np.float32)), time)
    layer.Save()
    return target


def test_the_t_pose_frame_warns_and_exits_0(assets):
    result = validate([assets / "kept" / "16_27"], motion=True)
    calibration = _warnings(result, "motion-calibration")
    assert len(calibration) == 1 and "frame 0 is a calibration pose" in calibration[0].message
    assert calibration[0].path.endswith(":/Humanoid_16_27/Motion/clip_16_27")
    # The jump out of it is the fastest thing in the clip, far over any body's speed.
    speed = _warnings(result, "motion-speed")
    assert len(speed) == 1 and "at frame 0" in speed[0].message
    assert result.errors == 0 and not result.failed
    assert validate([assets / "kept" / "16_27"], motion=True, strict=True).failed


def test_without_the_t_pose_the_walk_is_plausible(assets):
    result = validate([assets / "dropped" / "16_27"], motion=True)
    assert [finding for finding in _warnings(result) if finding.check != "motion-floor"] == []
    # The mannequin on raw CMU data: its soles stay 0.7–4 cm up during some contacts (a real, small float).
    for finding in _warnings(result, "motion-floor"):
        assert "during the contact" in finding.message
        assert 2.0 < float(finding.message.split("lowest point ")[1].split(" cm")[0]) < 5.0
    infos = {finding.check: finding.message for finding in _motion_findings(result) if finding.severity == "info"}
    assert set(infos) == {"motion-twist", "motion-speed", "motion-floor"}
    fastest = float(infos["motion-speed"].split(" leg lengths/s")[0].rsplit(" ", 1)[-1])
    assert fastest < 0.5 * SPEED_LIMIT_LEGS_PER_S
    assert validate([assets / "dropped" / "16_27"], motion=True, strict=True).failed == bool(_warnings(result))


def test_a_one_frame_glitch_in_the_capture_is_found(assets):
    """CMU 16_23's right arm drops ~0.3 m out of its held T-pose in one frame (frames 3–4 of the file; import-bvh
    drops frames 0–3 as the calibration segment, so the clip here is cut after frame 0 only)."""
    warnings = _warnings(validate([assets / "glitch" / "16_23"], motion=True))
    assert [finding.check for finding in warnings] == ["motion-speed"]
    assert "at frame 2" in warnings[0].message or "at frame 3" in warnings[0].message


def test_the_retargeted_walk_reports_the_floor_from_the_mesh(assets):
    result = validate([assets / "walk_on_loa1"], motion=True)
    floor = [finding for finding in _motion_findings(result, "motion-floor") if finding.severity == "info"]
    assert len(floor) == 1 and "lowest skinned point" in floor[0].message and "contact feet's lowest points" in floor[0].message
    assert "y = 0.010 m" in floor[0].message  # the reference stands 1 cm up at rest: its floor
    assert _warnings(result, "motion-calibration") == []  # retarget left the T-pose out


def test_sinking_the_body_warns_below_the_floor(assets, tmp_path):
    def sink(frame, joints, rotations, translations):
        translations[0, 1] -= 0.10
        return rotations, translations

    sunk = _edited_copy(assets / "walk_on_loa1", tmp_path / "walk_on_loa1", sink)
    warnings = _warnings(validate([sunk], motion=True), "motion-floor")
    assert any("below the floor" in finding.message for finding in warnings)
    assert any("during the contact" in finding.message for finding in warnings)


def test_a_twisted_forearm_breaks_its_anatomical_limit(assets, tmp_path):
    stage = Usd.Stage.Open(str(assets / "dropped" / "16_27" / "16_27.usda"))
    skel = next(prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Skeleton))
    hanim = list(skel.GetAttribute("hanim:joints").Get())
    tokens = [str(token) for token in UsdSkel.Skeleton(skel).GetJointsAttr().Get()]
    elbow = tokens[hanim.index("l_elbow")]
    child = next(token for token, name in zip(tokens, hanim) if name == "l_radiocarpal")
    offset = np.array(UsdSkel.Skeleton(skel).GetRestTransformsAttr().Get()[tokens.index(child)])[3, :3]
    axis = offset / np.linalg.norm(offset)
    twist = quat.from_axis_angle(axis, np.radians(150.0))

    def wring(frame, joints, rotations, translations):
        if 40 <= frame < 60:
            column = joints.index(elbow)
            rotations[column] = quat.multiply(rotations[column], twist)
        return rotations, translations

    twisted = _edited_copy(assets / "dropped" / "16_27", tmp_path / "16_27", wring)
    warnings = _warnings(validate([twisted], motion=True), "motion-twist")
    assert len(warnings) == 1 and warnings[0].message.startswith("l_elbow: local twist")
    assert "beyond the anatomical 90°" in warnings[0].message


def test_broken_values_are_one_warning_not_a_crash(assets, tmp_path):
    def poison(frame, joints, rotations, translations):
        if frame == 5:
            translations[3] = np.nan
        return rotations, translations

    broken = _edited_copy(assets / "dropped" / "16_27", tmp_path / "16_27", poison)
    result = validate([broken], motion=True)
    warnings = _warnings(result)
    assert [finding.check for finding in warnings] == ["motion-calibration"]
    assert "motion not checked: the clip contains NaN or infinite values" in warnings[0].message


def test_motion_rules_run_only_when_asked(assets):
    assert _motion_findings(validate([assets / "kept" / "16_27"])) == []
    rules = motion_rules()
    assert [type(rule) for rule in rules] == [CalibrationFrameRule, TwistLimitRule, JointSpeedRule, FloorRule]
    assert {rule.name for rule in rules} == MOTION_CHECKS and len({id(rule.data) for rule in rules}) == 1


def test_cli_exit_codes_and_json(assets, tmp_path):
    kept = assets / "kept" / "16_27"
    result = run("validate", "--motion", kept)
    assert result.exit_code == 0, result.stderr
    warnings = len(_warnings(validate([kept], motion=True)))
    assert warnings >= 2
    assert "warning: frame 0 is a calibration pose" in result.stdout and f"1 checked: 0 errors, {warnings} warnings" in result.stderr
    assert run("validate", "--motion", "--strict", kept).exit_code == 1
    assert run("validate", "--strict", assets / "dropped" / "16_27").exit_code == 0
    listed = json.loads(run("validate", "--motion", "--json", kept).stdout)
    assert {entry["check"] for entry in listed} >= MOTION_CHECKS
    glb = SHARED_DATA / "gltf" / "khronos" / "CesiumMan.glb"
    gltf = run("validate", "--motion", glb)
    assert "motion checks run on assets" in gltf.stdout
