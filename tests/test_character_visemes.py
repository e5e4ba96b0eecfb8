"""speech-sync onto characters with viseme morphs of their own: VALID (Rocketbox names) and VRM 0.x / 1.0.

Real files, real eSpeak NG and Festival runs, real usd-core: the weights written
for the character's own blend shapes must show each viseme where it is spoken.
"""

from __future__ import annotations

import json
import struct
from pathlib import Path

import numpy as np
import pytest

from support.cli_tools import run
from vrz_cli.speech.character_visemes import character_viseme_mapping
from vrz_cli.speech.visemes import VISEMES_15, ROCKETBOX_RECIPES, VRM_RECIPES

REPO = Path(__file__).resolve().parent.parent
SHARED = REPO.parent / "shared" / "data" / "gltf"
VALID = SHARED / "valid" / "Asian_F_1_Casual.glb"
VRM0 = SHARED / "vrm" / "modifier_shapekey_vrm0.vrm"
ROBOT = SHARED / "vrm" / "debug_robot.vrm"
BILABIAL_TEXT = "Pam bought a map, and Bob hopped past a pub."


class Spoken:
    """The blend-shape weights and phones a speech-sync run wrote, read back through usd-core."""

    def __init__(self, folder: Path):
        from pxr import Usd, UsdSkel

        self.stage = Usd.Stage.Open(str(folder / f"{folder.name}.usda"))
        skel = next(prim for prim in self.stage.Traverse() if prim.IsA(UsdSkel.Skeleton))
        animation = UsdSkel.Animation(self.stage.GetPrimAtPath(UsdSkel.BindingAPI(skel).GetAnimationSourceRel().GetTargets()[0]))
        self.channels = [str(name) for name in animation.GetBlendShapesAttr().Get()]
        attribute = animation.GetBlendShapeWeightsAttr()
        self.time_codes = np.array(attribute.GetTimeSamples())
        self.weights = np.array([np.array(attribute.Get(code)) for code in self.time_codes])
        root = self.stage.GetDefaultPrim().GetPath()
        speech = self.stage.GetPrimAtPath(root.AppendChild("Speech"))
        audio = self.stage.GetPrimAtPath(root.AppendChild("SpeechAudio"))
        self.starts = np.array(speech.GetAttribute("speech:phoneStartTimes").Get())
        self.ends = np.array(speech.GetAttribute("speech:phoneEndTimes").Get())
        self.visemes = [str(name).split("+") for name in speech.GetAttribute("speech:visemes").Get()]
        offset = float(speech.GetAttribute("speech:totalOffset").Get())
        start = audio.GetAttribute("startTime").Get().GetValue()
        self.seconds = (self.time_codes - start) / self.stage.GetTimeCodesPerSecond() + offset
        self.frame = (self.time_codes[1] - self.time_codes[0]) / self.stage.GetTimeCodesPerSecond()

    def peaks(self, channel: str, viseme: str) -> list[float]:
        """The largest weight of ``channel`` during each phone showing ``viseme``."""
        column = self.weights[:, self.channels.index(channel)]
        found = []
        for index, names in enumerate(self.visemes):
            if viseme in names:
                inside = (self.seconds >= self.starts[index] - self.frame) & (self.seconds <= self.ends[index] + self.frame)
                found.append(float(column[inside].max()) if inside.any() else 0.0)
        return found

    def mesh_names(self) -> list[str]:
        from pxr import UsdGeom

        return [prim.GetName() for prim in self.stage.Traverse() if prim.IsA(UsdGeom.Mesh)]


# ----------------------------------------------------------------------------- the mapping


def test_rocketbox_heads_and_teeth_map_onto_their_own_morphs():
    head = [f"h_expressions_{name}_h" for name in
            ("AE_AA", "AO_a", "Ax_E", "TD_I", "UH_OO", "UW_U", "H_EST", "FV", "S", "SH_CH", "MPB_Up", "MPB_Down", "KG",
             "LeyeClose", "ReyeClose")]
    found = character_viseme_mapping(head, source_names=[name.replace("h_expressions_", "h_expressions.") for name in head])
    assert found.convention == "rocketbox" and found.missing == ()
    assert found.mapping["PP"] == (("h_expressions_MPB_Down_h", 1.0), ("h_expressions_MPB_Up_h", 1.0))
    assert found.mapping["aa"] == (("h_expressions_AE_AA_h", 1.0),)
    assert found.mapping["sil"] == ()
    # Every entry is the recipe's weight on a token of this mesh.
    for viseme in VISEMES_15:
        recipe = {target: weight for target, weight in ROCKETBOX_RECIPES[viseme]}
        for token, weight in found.mapping[viseme]:
            assert token in head and weight == recipe[token[len("h_expressions_"):-2]]
    teeth = ["t_AE_AA_h", "t_MPB_h", "t_FV_h", "t_KG_h", "t_S_h", "Compress_tg_h"]
    assert character_viseme_mapping(teeth).mapping["PP"] == (("t_MPB_h", 1.0),)


def test_vrm_expressions_spread_over_their_binds_and_unbound_ones_show_nothing():
    tokens = ["Fcl_MTH_A", "Fcl_MTH_O", "Blink"]
    expressions = {"aa": [("Fcl_MTH_A", 1.0)], "oh": [("Fcl_MTH_O", 0.5), ("Fcl_MTH_A", 0.2)],
                   "ih": [], "ou": [], "ee": [], "blink": [("Blink", 1.0)]}
    found = character_viseme_mapping(tokens, expressions=expressions)
    assert found.convention == "vrm"
    assert found.mapping["aa"] == (("Fcl_MTH_A", 1.0),)
    assert found.mapping["oh"] == (("Fcl_MTH_A", pytest.approx(0.2)), ("Fcl_MTH_O", pytest.approx(0.5)))
    # kk is 0.3 of aa and 0.2 of ee (unbound): 0.3 on the aa morph.
    assert found.mapping["kk"] == (("Fcl_MTH_A", pytest.approx(0.3)),)
    assert "ih" in found.missing and "E" in found.missing and "PP" in found.missing
    assert dict(VRM_RECIPES["aa"]) == {"aa": 1.0}
    # Declared but unbound everywhere (debug_robot): nothing to show.
    empty = character_viseme_mapping(["Mesh"], expressions={name: [] for name in ("aa", "ih", "ou", "ee", "oh")})
    assert empty.convention == "none" and not empty.has_visemes


# ----------------------------------------------------------------------------- real characters, real speech


@pytest.fixture(scope="module")
def valid_asset(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("valid") / "valid"
    result = run("import-character", VALID, "-o", folder)
    assert result.exit_code == 0, result.stderr
    assert "visemes from rocketbox" in result.stdout
    return folder


@pytest.mark.parametrize("engine", ["espeak", "festival"])
def test_valid_character_speaks_with_its_own_visemes(valid_asset, tmp_path, engine):
    output = tmp_path / f"valid_{engine}"
    result = run("speech-sync", valid_asset, "--text", BILABIAL_TEXT, "--engine", engine, "-o", output)
    assert result.exit_code == 0, result.stderr
    assert "added a face" not in result.stdout
    spoken = Spoken(output)
    assert "SpeechFace" not in spoken.mesh_names()
    # Lips closed on every bilabial (p, b, m), on the face and on the lower teeth.
    for channel in ("h_expressions_MPB_Up_h", "h_expressions_MPB_Down_h", "t_MPB_h"):
        peaks = spoken.peaks(channel, "PP")
        assert len(peaks) >= 6 and min(peaks) >= 0.9, (channel, peaks)
    # The open vowel opens the mouth; a closed one does not use it at full.
    assert max(spoken.peaks("h_expressions_AE_AA_h", "aa")) >= 0.8
    # Before the first sound the face is at rest.
    assert spoken.weights[0].max() < 0.05
    # Blend shapes nothing drives (eyes, brows) stay at rest.
    assert not spoken.weights[:, spoken.channels.index("h_expressions_LeyeClose_h")].any()


def test_valid_speaking_glb_animates_its_head_morphs(valid_asset, tmp_path):
    from vrz_cli.io.gltf.read import accessor_array, read_gltf

    output = tmp_path / "valid_says"
    assert run("speech-sync", valid_asset, "--text", "Bob is happy.", "-o", output).exit_code == 0
    glb = tmp_path / "valid_says.glb"
    result = run("export-gltf", output, "-o", glb)
    assert result.exit_code == 0, result.stderr
    document = read_gltf(glb)
    head = next(index for index, node in enumerate(document.json["nodes"]) if node.get("name") == "H_DDS_HighRes")
    animation = document.json["animations"][0]
    channel = next(channel for channel in animation["channels"] if channel["target"] == {"node": head, "path": "weights"})
    values = accessor_array(document, animation["samplers"][channel["sampler"]]["output"])
    names = document.json["meshes"][document.json["nodes"][head]["mesh"]]["extras"]["targetNames"]
    values = values.reshape(-1, len(names))
    # Target names are the source file's again (h_expressions.MPB_Up_h).
    assert values[:, names.index("h_expressions.MPB_Up_h")].max() >= 0.9


def _vrm1_with_mouth(tmp_path: Path) -> Path:
    """debug_robot.vrm (VRM 1.0, every preset expression declared, none bound) with one mouth morph bound to aa and oh."""
    data = ROBOT.read_bytes()
    json_length = struct.unpack_from("<I", data, 12)[0]
    document = json.loads(data[20:20 + json_length])
    binary_start = 20 + json_length
    binary = bytearray(data[binary_start + 8:binary_start + 8 + struct.unpack_from("<I", data, binary_start)[0]])
    mesh_node = next(index for index, node in enumerate(document["nodes"]) if "mesh" in node)
    for primitive in document["meshes"][document["nodes"][mesh_node]["mesh"]]["primitives"]:
        count = document["accessors"][primitive["attributes"]["POSITION"]]["count"]
        deltas = np.zeros((count, 3), np.float32)
        deltas[:, 1] = -0.01 * (np.arange(count) % 2)
        while len(binary) % 4:
            binary.append(0)
        document["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": deltas.nbytes})
        binary += deltas.tobytes()
        document["accessors"].append({"bufferView": len(document["bufferViews"]) - 1, "componentType": 5126,
                                      "count": count, "type": "VEC3", "min": deltas.min(axis=0).tolist(),
                                      "max": deltas.max(axis=0).tolist()})
        primitive["targets"] = [{"POSITION": len(document["accessors"]) - 1}]
    document["buffers"][0]["byteLength"] = len(binary)
    document["meshes"][document["nodes"][mesh_node]["mesh"]]["extras"] = {"targetNames": ["Mouth"]}
    preset = document["extensions"]["VRMC_vrm"]["expressions"]["preset"]
    preset["aa"]["morphTargetBinds"] = [{"node": mesh_node, "index": 0, "weight": 1.0}]
    preset["oh"]["morphTargetBinds"] = [{"node": mesh_node, "index": 0, "weight": 0.6}]
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(binary), 0x004E4942) + bytes(binary)
    path = tmp_path / "robot_mouth.vrm"
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks)
    return path


@pytest.mark.parametrize("source", ["vrm0", "vrm1"])
def test_vrm_characters_speak_through_their_expressions(tmp_path, source):
    path = VRM0 if source == "vrm0" else _vrm1_with_mouth(tmp_path)
    morph = "A" if source == "vrm0" else "Mouth"
    imported = tmp_path / "character"
    result = run("import-character", path, "-o", imported)
    assert result.exit_code == 0, result.stderr
    assert "visemes from vrm" in result.stdout
    output = tmp_path / "says"
    result = run("speech-sync", imported, "--text", "Father saw a large car.", "-o", output)
    assert result.exit_code == 0, result.stderr
    spoken = Spoken(output)
    assert "SpeechFace" not in spoken.mesh_names()
    assert max(spoken.peaks(morph, "aa")) >= 0.9
    if source == "vrm1":  # oh is bound to the same morph at 0.6
        assert 0.4 <= max(spoken.peaks(morph, "oh")) <= 0.65


def test_a_character_whose_expressions_bind_nothing_needs_a_generated_face(tmp_path):
    imported = tmp_path / "robot"
    assert run("import-character", ROBOT, "-o", imported).exit_code == 0
    result = run("speech-sync", imported, "--text", "Hello there.", "-o", tmp_path / "mute")
    assert result.exit_code == 1
    assert "no viseme targets" in result.stderr and "--add-face" in result.stderr
    assert not (tmp_path / "mute").exists()
