"""Tests for TOML joint mapping files (vrz_cli.hanim.mapping_file)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from vrz_cli import hanim
from vrz_cli.errors import BadDataError, UsageError


# ---------------------------------------------------------------------------
# Mapping files
# ---------------------------------------------------------------------------


def write(tmp_path: Path, text: str, name: str = "rig.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_mapping_file_extends_a_preset(tmp_path):
    path = write(
        tmp_path,
        "# vrz joint mapping\n"
        'base = "cmu-mb"\n'
        "\n"
        "[joints]\n"
        '"My Hips" = "humanoid_root"   # replaces Hips\n'
        "Spine3 = \"vt1\"\n"
        "'Left Pinky' = \"l_metacarpophalangeal_5\"\n"
        'RHipJoint = ""\n'
        'LHipJoint = ""\n',
    )
    preset = hanim.load_mapping_file(path)
    assert preset.name == "rig"
    assert "cmu-mb" in preset.description
    assert preset.joints["My Hips"] == "humanoid_root"
    assert "Hips" not in preset.joints
    assert preset.joints["Spine3"] == "vt1"
    assert preset.joints["Left Pinky"] == "l_metacarpophalangeal_5"
    assert preset.joints["LeftUpLeg"] == "l_hip"
    assert preset.aliases["LFingers"] == "LeftHandIndex1"
    assert {"LHipJoint", "RHipJoint"} <= preset.unmapped
    names = ["My Hips", "Hips", "LHipJoint", "Spine3", "LFingers", "Left_Pinky"]
    assert hanim.map_joint_names(names, preset) == (
        "humanoid_root", "", "", "vt1", "l_metacarpophalangeal_2", "l_metacarpophalangeal_5",
    )  # fmt: skip


def test_mapping_file_without_base_and_with_inline_table(tmp_path):
    path = write(
        tmp_path, 'name = "tiny"\ndescription = "two joints"\njoints = { root = "humanoid_root", "lhip" = "l_hip" }\n'
    )
    preset = hanim.load_mapping_file(path)
    assert (preset.name, preset.description) == ("tiny", "two joints")
    assert preset.joints == {"root": "humanoid_root", "lhip": "l_hip"}
    assert preset.aliases == {} and preset.unmapped == frozenset()


def test_mapping_file_entry_replaces_base_entry_with_the_same_target(tmp_path):
    path = write(tmp_path, 'base = "cmu-mb"\n[joints]\nChest = "vt6"\n')
    preset = hanim.load_mapping_file(path)
    assert preset.joints["Chest"] == "vt6"
    assert "Spine1" not in preset.joints
    assert hanim.map_joint_names(["Spine1", "Chest"], preset) == ("", "vt6")


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ('base = "cmu-mb"\n[joints]\nHips = humanoid_root\n', 3, "invalid TOML"),
        ('[joints]\nHips = "humanoid_root"\nHips = "vl5"\n', 3, "invalid TOML"),
        ('# comment\n[joints]\nHips = "humanoid_root"\n"Left Up Leg" = "l_thigh"\n', 4, "joint 'l_thigh'"),
        ('[joints]\nHips = "HumanoidRoot"\n', 2, "did you mean 'humanoid_root'"),
        ('[joints]\nA = "l_hip"\nB = "l_knee"\n\n  C = "l_hip"  # again\n', 5, "mapped from both 'A' and 'C'"),
        ('\n\nbase = "cmu-max"\n[joints]\n', 3, "unknown base preset 'cmu-max'"),
        ('base = 3\n', 1, "'base' must be a string"),
        ('[joints]\nHips = 7\n', 2, "must be a string, got 7"),
        ('\nbones = {}\n', 2, "unknown key 'bones'"),
        ('joints = "Hips"\n', 1, "'joints' must be a table"),
    ],
)
def test_mapping_file_errors_carry_file_and_line(tmp_path, text, line, message):
    path = write(tmp_path, text)
    with pytest.raises(BadDataError, match=re.escape(message)) as raised:
        hanim.load_mapping_file(path)
    assert raised.value.where == f"{path}:{line}"
    assert raised.value.exit_code == 1


def test_mapping_file_that_is_not_utf8(tmp_path):
    path = tmp_path / "latin.toml"
    path.write_bytes(b'[joints]\n"H\xfcfte" = "humanoid_root"\n')
    with pytest.raises(BadDataError, match="UTF-8") as raised:
        hanim.load_mapping_file(path)
    assert raised.value.where == f"{path}:2"


def test_missing_mapping_file_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError) as raised:
        hanim.load_mapping_file(tmp_path / "absent.toml")
    assert raised.value.where == str(tmp_path / "absent.toml")
    assert raised.value.exit_code == 2
