"""Name hints (sides, parts, prefixes) and conventions no preset knows: a DAZ/Poser-style skeleton."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

from hanim.test_recognise import loa1_score
from vrz_cli import hanim
from vrz_cli.cli import cli
from vrz_cli.hanim import name_hints
from vrz_cli.hanim.recognise import recognise
from vrz_cli.usd.skel import find_skeleton_prim
from vrz_cli.usd.stage import Asset


@pytest.mark.parametrize("name, side", [
    ("LeftUpLeg", "left"), ("UpperLeg_L", "left"), ("arm.L", "left"), ("lThigh", "left"), ("l_shin", "left"),
    ("mixamorig:RightForeArm", "right"), ("Bip01 R Thigh", "right"), ("CC_Base_R_Forearm", "right"),
    ("rShldr", "right"), ("Armature|hand.R", "right"), ("Spine1", ""), ("Head", ""), ("LHipJoint", "left"),
])
def test_side_tokens(name, side):
    assert name_hints.side(name) == side


@pytest.mark.parametrize("name, part", [
    ("LeftUpLeg", "thigh"), ("UpperLeg_L", "thigh"), ("lThigh", "thigh"), ("Bip01 L Thigh", "thigh"),
    ("lShin", "shin"), ("calf_l", "shin"), ("LeftLeg", "shin"), ("LowerLeg_R", "shin"),
    ("rCollar", "clavicle"), ("clavicle_l", "clavicle"), ("LeftShoulder", "clavicle"),
    ("lShldr", "upperarm"), ("upperarm_r", "upperarm"), ("LeftArm", "upperarm"),
    ("lForeArm", "forearm"), ("LowerArm_L", "forearm"), ("elbow.R", "forearm"),
    ("HeadTop_End", "helper"), ("thigh_twist_01_l", "helper"), ("PoleTarget.L", "helper"), ("mixamorig:Hips", "pelvis"),
])
def test_part_tokens(name, part):
    assert name_hints.part(name) == part


def test_tokens_are_case_and_separator_insensitive():
    assert name_hints.tokens("mixamorig:LeftUpLeg") == name_hints.tokens("left_up_leg") == ("left", "up", "leg")
    assert name_hints.tokens("CC_Base_L_Thigh") == name_hints.tokens("Bip01 L Thigh") == ("l", "thigh")
    assert name_hints.tokens("a:b:Spine2") == ("spine", "2")


# DAZ Genesis / Poser names, each placed at the LOA-2 reference joint it is.
DAZ = {
    "hip": ("humanoid_root", None), "pelvis": ("sacroiliac", "hip"),
    "abdomen": ("vl5", "hip"), "abdomen2": ("vl1", "abdomen"), "chest": ("vt6", "abdomen2"),
    "neck": ("vc4", "chest"), "head": ("skullbase", "neck"),
    **{f"{s}{part}": (f"{s}_{joint}", parent.format(s=s)) for s in ("l", "r") for part, joint, parent in (
        ("Thigh", "hip", "pelvis"), ("Shin", "knee", "{s}Thigh"), ("Foot", "talocrural", "{s}Shin"),
        ("Toe", "metatarsophalangeal", "{s}Foot"), ("Collar", "sternoclavicular", "chest"),
        ("Shldr", "shoulder", "{s}Collar"), ("ForeArm", "elbow", "{s}Shldr"), ("Hand", "radiocarpal", "{s}ForeArm"))},
}


def _daz():
    reference = hanim.reference_skeleton(2)
    names = list(DAZ)
    parents = [names.index(DAZ[name][1]) if DAZ[name][1] else -1 for name in names]
    positions = np.array([reference.rest_positions[reference.joint_names.index(DAZ[name][0])] for name in names])
    truth = [DAZ[name][0] for name in names]
    return names, parents, positions, truth


def test_daz_names_need_no_preset():
    names, parents, positions, truth = _daz()
    assert hanim.detect_convention(names)[0] is None, "no preset knows these names"
    tips = np.zeros(len(names))
    for leaf in ("head", "lToe", "rToe", "lHand", "rHand"):
        tips[names.index(leaf)] = 0.08
    found = recognise(names, parents, positions, tip_lengths=tips)
    assert loa1_score(truth, found.hanim_joints) == (18, 18, 0)
    assert found.hanim_joints[names.index("lCollar")] == "l_sternoclavicular"
    assert found.facing == "the toes"


def _bvh(names, parents, positions, scale=100.0) -> str:
    """A BVH of the skeleton (centimetres), two frames of rest pose, End Sites on the leaves."""
    children = {index: [j for j, p in enumerate(parents) if p == index] for index in range(len(names))}

    def block(joint, depth):
        pad = "  " * depth
        parent = parents[joint]
        offset = positions[joint] - (positions[parent] if parent >= 0 else 0.0)
        kind = "ROOT" if parent < 0 else "JOINT"
        channels = ("CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation" if parent < 0
                    else "CHANNELS 3 Zrotation Xrotation Yrotation")
        lines = [f"{pad}{kind} {names[joint]}", f"{pad}{{", f"{pad}  OFFSET {' '.join(f'{v * scale:.4f}' for v in offset)}",
                 f"{pad}  {channels}"]
        for child in children[joint]:
            lines += block(child, depth + 1)
        if not children[joint]:
            lines += [f"{pad}  End Site", f"{pad}  {{", f"{pad}    OFFSET 0 8 0", f"{pad}  }}"]
        lines.append(f"{pad}}}")
        return lines

    order = []

    def visit(joint):
        order.append(joint)
        for child in children[joint]:
            visit(child)

    visit(0)
    values = " ".join(["0"] * (6 + 3 * (len(names) - 1)))
    return "\n".join(["HIERARCHY", *block(0, 0), "MOTION", "Frames: 2", "Frame Time: 0.033333", values, values]) + "\n"


def test_daz_bvh_imports_with_structural_names_and_maps(tmp_path):
    names, parents, positions, truth = _daz()
    path = tmp_path / "daz_walk.bvh"
    path.write_text(_bvh(names, parents, positions))
    runner = CliRunner()
    result = runner.invoke(cli, ["import-bvh", str(path), "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert "structure" in result.output
    asset = Asset.open(tmp_path / "out" / "daz_walk")
    prim = find_skeleton_prim(asset)
    assert prim.GetAttribute("hanim:convention").Get() == "structure"
    recorded = dict(zip(prim.GetAttribute("hanim:sourceJointNames").Get(), prim.GetAttribute("hanim:joints").Get()))
    assert all(recorded[name] == DAZ[name][0] for name in DAZ), recorded
    mapped = runner.invoke(cli, ["map", str(path), "-o", str(tmp_path / "daz.toml")])
    assert mapped.exit_code == 0, mapped.output
    assert '"lShldr"' in (tmp_path / "daz.toml").read_text()
