"""Retargets that look right: the pose-plausibility goals on every humanoid test character.

Walks, a run, a turn and a hop (CMU, trimmed, the T-pose calibration frame
left out) onto the VALID/Rocketbox character, Khronos Cesium Man (with its
joint map), VRM 0.x and 1.0 avatars, the debug robot VRM and the H-Anim
LOA-1/LOA-2 references. The numbers come from ``retarget --report``
(:mod:`vrz_cli.core.plausibility`), the floor from the skinned meshes.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from conftest import BVH_DIR, REPO, SHARED_DATA
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.import_character import ImportCharacterOptions, import_character
from vrz_cli.retarget import RetargetOptions, retarget

CLIPS = {
    # name: (file, first frame, frame count) at 120 fps; frame 0 of CMU files is a T-pose.
    "walk": ("cmu16/16_23.bvh", 1, 150),
    "run": ("35_17.bvh", 1, 150),
    "turn": ("cmu16/16_27.bvh", 60, 150),
    "hop": ("131_03.bvh", 120, 180),
}

CHARACTERS = {
    "valid": ("gltf/valid/Asian_F_1_Casual.glb", None),
    "cesium": ("gltf/khronos/CesiumMan.glb", REPO / "samples" / "maps" / "CesiumMan.toml"),
    "vrm0": ("gltf/vrm/cryptovoxels.vrm", None),
    "vrm1": ("gltf/vrm/VRMC_vrm_expressions_isBinary_Overrides.vrm", None),
    "robot": (REPO / "samples" / "gltf" / "debug_robot.vrm", None),
    "loa1": None,
    "loa2": None,
}

TWIST_EXCESS_DEG = 20.0
ORIENTATION_DEG = 10.0
CONTACT_RANGE_M = (-0.01, 0.02)
BELOW_FLOOR_M = -0.02
EFFECTOR_LIMB_LENGTHS = 0.10

# Every case reaches every goal (docs/design.md, "Retargeting: twist, rest frames, root height"):
# the twist about each limb bone is the source's (retarget_twist), wrists reach as far as the
# source's in arm lengths, and the soles, not the ankles, are placed on the floor (retarget_feet).
SLIP_MPS = 0.02


def _trimmed_bvh(source: Path, target: Path, first: int, count: int) -> Path:
    """A copy of ``source`` with frames ``first … first + count - 1`` (header unchanged)."""
    lines = source.read_text(encoding="utf-8").splitlines()
    motion = next(index for index, line in enumerate(lines) if line.strip() == "MOTION")
    frames = lines[motion + 3:][first:first + count]
    header = lines[: motion + 1] + [f"Frames: {len(frames)}", lines[motion + 2]]
    target.write_text("\n".join(header + frames) + "\n", encoding="utf-8")
    return target


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    folder = tmp_path_factory.mktemp("looks_sources")
    for name, (file, first, count) in CLIPS.items():
        bvh = _trimmed_bvh(BVH_DIR / file, folder / f"{name}.bvh", first, count)
        import_bvh(bvh, folder, ImportBvhOptions(skin=None))
    return folder


@pytest.fixture(scope="module")
def characters(tmp_path_factory):
    folder = tmp_path_factory.mktemp("looks_characters")
    made = {}
    for name, entry in CHARACTERS.items():
        if entry is None:
            hanim_skeleton(folder / name, HanimSkeletonOptions(loa=int(name[-1])))
        else:
            file, mapping = entry
            path = file if isinstance(file, Path) else SHARED_DATA / file
            import_character(path, folder / name, ImportCharacterOptions(mapping_file=str(mapping) if mapping else None))
        made[name] = folder / name
    return made


@pytest.fixture(scope="module")
def reports(sources, characters, tmp_path_factory):
    """``(character, clip)`` → the clip's ``retarget --report`` entry, made on first use."""
    made = {}
    folder = tmp_path_factory.mktemp("looks_out")

    def report(character: str, clip: str) -> dict:
        if (character, clip) not in made:
            result = retarget(sources / clip, characters[character], folder / f"{character}_{clip}", RetargetOptions(report=True))
            made[character, clip] = result.report["clips"][0]
        return made[character, clip]

    return report


CASES = [(character, clip) for character in sorted(CHARACTERS) for clip in sorted(CLIPS)]


@pytest.mark.parametrize("character, clip", CASES)
def test_twist_no_more_than_the_sources(character, clip, reports):
    twist = reports(character, clip)["plausibility"]["twist"]
    over = {joint: (entry["target_max_deg"], entry["source_max_deg"]) for joint, entry in twist.items()
            if entry["excess_max_deg"] > TWIST_EXCESS_DEG}
    assert not over, f"local twist (target°, source°) more than {TWIST_EXCESS_DEG}° over the source's: {over}"


@pytest.mark.parametrize("character, clip", CASES)
def test_pelvis_and_head_follow_the_source(character, clip, reports):
    orientation = reports(character, clip)["plausibility"]["orientation"]
    assert set(orientation) == {"pelvis", "head"}
    for label, entry in orientation.items():
        assert entry["max_deg"] <= ORIENTATION_DEG, (label, entry)


@pytest.mark.parametrize("character, clip", CASES)
def test_hands_and_feet_where_the_sources_are(character, clip, reports):
    effectors = reports(character, clip)["plausibility"]["effectors"]
    assert len(effectors) == 4
    for effector, entry in effectors.items():
        assert entry["max_limb_lengths"] <= EFFECTOR_LIMB_LENGTHS, (effector, entry)


def _floor_problems(floor: dict, contact_range, below: float) -> list[str]:
    problems = []
    if floor["lowest_m"] < below:
        problems.append(f"mesh {floor['lowest_m']} m below the floor at frame {floor['lowest_frame']}")
    for side in ("left", "right"):
        if side not in floor:
            continue  # no contact to hold to the floor (see test_feet_have_contacts)
        low, high = floor[side]["contact_lowest_min_m"], floor[side]["contact_lowest_max_m"]
        if low < contact_range[0] or high > contact_range[1]:
            problems.append(f"{side} foot's lowest point {low:+.3f} … {high:+.3f} m during contacts")
    return problems


# Test avatars whose meshes have no feet (cards floating at the head) have no floor to stand on.
FOOTED = [case for case in CASES if case[0] != "vrm1"]


@pytest.mark.parametrize("character, clip", FOOTED)
def test_feet_on_the_floor(character, clip, reports):
    problems = _floor_problems(reports(character, clip)["plausibility"]["floor"], CONTACT_RANGE_M, BELOW_FLOOR_M)
    assert not problems, "; ".join(problems)


# The debug robot's feet are axis gizmos whose lowest point is an arrow's tip: in the run's right
# stance the tipped arrow stays 7–10 cm up, so no contact is found for that foot (nothing of it is
# near the floor). On every other footed case both feet plant.
UNPLANTED = {("robot", "run", "right")}


@pytest.mark.parametrize("character, clip", FOOTED)
def test_feet_have_contacts_and_do_not_slip(character, clip, reports):
    """The floor goal is not met by finding no contacts: each foot plants, and does not slide while planted."""
    entry = reports(character, clip)
    floor = entry["plausibility"]["floor"]
    for side, slip in entry["foot_slip"].items():
        assert slip["target_after_mps"] <= SLIP_MPS, (side, slip)
        if (character, clip, side) in UNPLANTED:
            assert slip["contact_frames"] == 0 and side not in floor
            continue
        assert slip["contact_frames"] >= 1 and floor[side]["contacts"] >= 1, (side, slip)


def test_report_warns_when_a_goal_is_missed(sources, characters, tmp_path, reports):
    """Every broken limit is a WARN line of the report; a case that meets the goals has none.

    Without the footskate cleanup the LOA-1 walk's soles leave the floor during contacts."""
    result = retarget(sources / "walk", characters["loa1"], tmp_path / "raw", RetargetOptions(report=True, cleanup=False))
    warnings = result.report["clips"][0]["warnings"]
    assert any("foot's lowest point" in warning and "during the contact" in warning for warning in warnings), warnings
    assert any(line.startswith("  WARN ") for line in result.summary_lines())
    assert reports("valid", "walk")["warnings"] == []
    assert reports("valid", "hop")["warnings"] == []


def test_report_warns_about_a_broken_result(sources, characters, tmp_path):
    """The report names a broken limit instead of a quiet end-effector number."""
    from click.testing import CliRunner

    from vrz_cli.cli import cli

    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["retarget", str(sources / "walk"), "--to", str(characters["loa1"]), "-o", str(out),
                                      "--report"])
    assert result.exit_code == 0, result.stderr
    assert "local twist: largest excess over the source" in result.stdout
    assert "orientation in the heading frame" in result.stdout
    assert "end-effector error" not in result.stdout
