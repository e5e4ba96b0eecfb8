"""Phone -> viseme tables, diphthong splitting and the morph-target mapping."""

from __future__ import annotations

import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.speech import visemes
from vrz_cli.errors import BadDataError, UsageError

REPO = Path(__file__).resolve().parents[2]
DOC = REPO / "docs" / "visemes.md"

# Festival's radio phone set as radio_phones.scm defines it, silences included.
RADIO_PHONES = (
    "aa ae ah ao aw ax axr ay b ch d dh dx eh el em en er ey f g hh hv ih iy jh k l m n nx ng ow oy p r s sh t th"
    " uh uw v w y z zh pau h# brth"
).split()
MRPA_PHONES = (
    "uh e a o i u ii uu oo aa @@ ai ei oi au ou e@ i@ u@ @ p t k b d g s z sh zh f v th dh ch jh h m n ng l y r w #"
).split()
CMUDICT_PHONES = (
    "AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH T TH UH UW V W Y Z ZH SIL"
).split()


def glb_target_names(path: Path) -> list[str]:
    """Morph target names of the GLB's mesh with the most targets (the head)."""
    data = path.read_bytes()
    json_length = struct.unpack("<I", data[12:16])[0]
    document = json.loads(data[20 : 20 + json_length])
    lists = [mesh.get("extras", {}).get("targetNames", []) for mesh in document["meshes"]]
    return max(lists, key=len)


# ----------------------------------------------------------------------------- tables


@pytest.mark.parametrize("phone_set, symbols", [("radio", RADIO_PHONES), ("mrpa", MRPA_PHONES),
                                                ("arpabet", CMUDICT_PHONES)])
def test_every_phone_of_the_standard_sets_has_an_entry(phone_set, symbols):
    missing = [symbol for symbol in symbols if not visemes.has_entry(symbol, phone_set)]
    assert missing == []


@pytest.mark.parametrize("phone_set", sorted(visemes.PHONE_TABLES))
def test_every_entry_maps_to_known_visemes_in_both_sets(phone_set):
    for symbol in visemes.PHONE_TABLES[phone_set]:
        phone = visemes.phone_class(symbol, phone_set, strict=True)
        assert phone.visemes and all(viseme in visemes.VISEMES_15 for viseme in phone.visemes), symbol
        assert all(viseme in visemes.VISEMES_9 for viseme in phone.visemes_9), symbol
        assert phone.manner in visemes.MANNERS
        assert abs(sum(phone.fractions) - 1.0) < 1e-12
        assert len(phone.fractions) == len(phone.visemes)


def test_arpabet_ignores_stress_and_case():
    assert visemes.phone_class("AH0", "arpabet").visemes == ("aa",)
    assert visemes.phone_class("iy1", "arpabet").visemes == ("ih",)
    assert visemes.phone_class("PAU", "radio").visemes == ("sil",)


@pytest.mark.parametrize("phones, expected", [
    (("p", "b", "m"), "bilabial"),
    (("f", "v"), "labiodental"),
    (("t", "d", "n", "l", "s", "z", "th", "dh"), "dental_alveolar"),
    (("sh", "zh", "ch", "jh"), "postalveolar"),
    (("k", "g", "ng"), "velar"),
    (("aa", "ae", "ah"), "open"),
    (("eh", "ih", "iy"), "front"),
    (("ao", "uw", "uh"), "rounded"),
    (("pau",), "sil"),
])
def test_nine_viseme_classes(phones, expected):
    for phone in phones:
        assert visemes.phone_class(phone, "radio").visemes_9 == (expected,), phone


def test_fifteen_set_consonants_follow_the_oculus_names():
    expected = {"p": "PP", "b": "PP", "m": "PP", "f": "FF", "v": "FF", "th": "TH", "dh": "TH", "t": "DD",
                "d": "DD", "k": "kk", "g": "kk", "ch": "CH", "jh": "CH", "sh": "CH", "s": "SS", "z": "SS",
                "n": "nn", "l": "nn", "r": "RR", "aa": "aa", "eh": "E", "ih": "ih", "ao": "oh", "uw": "ou"}
    for phone, viseme in expected.items():
        assert visemes.phone_class(phone, "radio").visemes == (viseme,), phone


def test_same_phone_in_different_sets_looks_the_same():
    pairs = [("aI", "espeak", "ay", "radio"), ("tS", "sampa", "ch", "radio"), ("S", "espeak", "sh", "mrpa"),
             ("@U", "sampa", "ou", "mrpa"), ("T", "espeak", "TH", "arpabet"), ("N", "sampa", "ng", "radio")]
    for symbol_a, set_a, symbol_b, set_b in pairs:
        assert visemes.phone_class(symbol_a, set_a).visemes == visemes.phone_class(symbol_b, set_b).visemes


def test_unknown_symbols_are_silence_or_an_error_when_strict():
    assert visemes.phone_class("@@@x", "espeak").visemes == ("sil",)
    with pytest.raises(BadDataError, match="'@@@x'"):
        visemes.phone_class("@@@x", "espeak", strict=True)
    with pytest.raises(UsageError, match="'klingon'"):
        visemes.phone_class("a", "klingon")
    # eSpeak variants fall back to their base symbol.
    assert visemes.phone_class("t#2", "espeak").visemes == visemes.phone_class("t#", "espeak").visemes


def test_stop_mask_marks_closures_only():
    mask = visemes.stop_mask(["p", "a", "t", "s", "tS", "m", "k", "_:"], "espeak")
    assert mask.tolist() == [True, False, True, False, True, False, True, False]


def test_documented_table_matches_the_code():
    text = DOC.read_text(encoding="utf-8")
    sections = re.split(r"^### .*phone set `([a-z]+)`\s*$", text, flags=re.MULTILINE)
    documented: dict[str, dict[str, tuple]] = {}
    for phone_set, body in zip(sections[1::2], sections[2::2]):
        rows = {}
        for line in body.splitlines():
            match = re.fullmatch(r"\| `(.+?)` \| ([^|]*) \| (\w+) \| ([^|]*) \| ([^|]*) \|", line)
            if match:
                symbol = match.group(1).replace("\\|", "|")
                rows[symbol] = tuple(part.strip() for part in match.groups()[1:])
        documented[phone_set] = rows
    assert set(documented) == set(visemes.PHONE_TABLES)
    for phone_set, table in visemes.PHONE_TABLES.items():
        assert set(documented[phone_set]) == set(table), phone_set
        for symbol in table:
            phone = visemes.phone_class(symbol, phone_set, strict=True)
            assert documented[phone_set][symbol] == (
                " ".join(phone.arpabet), phone.manner, " ".join(phone.visemes), " ".join(phone.visemes_9)
            ), (phone_set, symbol)


# ----------------------------------------------------------------------------- tracks


def test_diphthong_splits_sixty_forty():
    track = visemes.viseme_track(["pau", "ay", "pau"], [0.0, 0.1, 0.3], [0.1, 0.3, 0.4], "radio")
    assert track.visemes == ("sil", "aa", "ih", "sil")
    np.testing.assert_allclose(track.starts, [0.0, 0.1, 0.22, 0.3])
    np.testing.assert_allclose(track.ends, [0.1, 0.22, 0.3, 0.4])
    assert track.phone_index.tolist() == [0, 1, 1, 2]
    triple = visemes.viseme_track(["aI@"], [0.0], [1.0], "espeak")
    assert triple.visemes == ("aa", "ih", "E")
    np.testing.assert_allclose(triple.ends, [0.4, 0.7, 1.0])


def test_nine_set_track():
    track = visemes.viseme_track(["m", "aa", "p"], [0.0, 0.1, 0.2], [0.1, 0.2, 0.3], "radio", "9")
    assert track.visemes == ("bilabial", "open", "bilabial")


_ALL_SYMBOLS = [(symbol, phone_set) for phone_set, table in visemes.PHONE_TABLES.items() for symbol in table]


@settings(max_examples=60, deadline=None)
@given(
    phone_set=st.sampled_from(sorted(visemes.PHONE_TABLES)),
    data=st.data(),
)
def test_viseme_segments_tile_the_phones(phone_set, data):
    symbols = data.draw(st.lists(st.sampled_from(sorted(visemes.PHONE_TABLES[phone_set])), min_size=1, max_size=40))
    durations = data.draw(st.lists(st.floats(0.001, 0.5), min_size=len(symbols), max_size=len(symbols)))
    ends = np.cumsum(durations)
    starts = np.concatenate(([0.0], ends[:-1]))
    track = visemes.viseme_track(symbols, starts, ends, phone_set)
    assert track.starts[0] == 0.0
    assert track.ends[-1] == ends[-1]
    np.testing.assert_allclose(track.starts[1:], track.ends[:-1], atol=1e-12)
    assert np.all(track.ends > track.starts)
    # Each segment lies inside its phone.
    assert np.all(track.starts >= starts[track.phone_index] - 1e-12)
    assert np.all(track.ends <= ends[track.phone_index] + 1e-12)
    assert len(track.visemes) == sum(len(visemes.phone_class(s, phone_set).visemes) for s in symbols)


# ----------------------------------------------------------------------------- targets


def test_rocketbox_face_from_the_shared_glb(shared_data):
    names = glb_target_names(shared_data / "gltf" / "valid" / "Asian_F_1_Casual.glb")
    set_name, mapping, missing = visemes.viseme_mapping_for(names)
    assert set_name == "rocketbox"
    assert missing == ()
    assert mapping["PP"] == [("h_expressions.MPB_Down_h", 1.0), ("h_expressions.MPB_Up_h", 1.0)]
    assert mapping["aa"] == [("h_expressions.AE_AA_h", 1.0)]
    assert mapping["CH"] == [("h_expressions.SH_CH_h", 1.0)]
    assert mapping["kk"] == [("h_expressions.KG_h", 1.0)]
    assert mapping["sil"] == []
    for entries in mapping.values():
        assert all(name in names and 0.0 <= weight <= 1.0 for name, weight in entries)


def test_rocketbox_teeth_targets():
    names = ["t_AE_AA_h", "t_AO_a_h", "t_Ax_E_h", "t_TD_I_h", "t_UW_U_h", "t_FV_h", "t_MPB_h", "t_KG_h"]
    set_name, mapping, _ = visemes.viseme_mapping_for(names)
    assert set_name == "rocketbox"
    assert mapping["PP"] == [("t_MPB_h", 1.0)]


def test_oculus_viseme_names():
    names = ["viseme_sil", "viseme_PP", "viseme_FF", "viseme_TH", "viseme_DD", "viseme_kk", "viseme_CH",
             "viseme_SS", "viseme_nn", "viseme_RR", "viseme_aa", "viseme_E", "viseme_I", "viseme_O", "viseme_U"]
    set_name, mapping, missing = visemes.viseme_mapping_for(names)
    assert set_name == "viseme15" and missing == ()
    assert mapping["ih"] == [("viseme_I", 1.0)] and mapping["ou"] == [("viseme_U", 1.0)]
    other = ["V_" + viseme.upper() for viseme in visemes.VISEMES_15]
    set_name, mapping, missing = visemes.viseme_mapping_for(other)
    assert set_name == "viseme15" and missing == () and mapping["kk"] == [("V_KK", 1.0)]


def test_arkit_faces_with_either_side_spelling():
    for left, right in (("_L", "_R"), ("Left", "Right")):
        names = ["jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", f"mouthSmile{left}", f"mouthSmile{right}",
                 f"mouthStretch{left}", f"mouthStretch{right}", f"mouthPress{left}", f"mouthPress{right}",
                 "mouthRollLower", "mouthRollUpper", "tongueOut"]
        set_name, mapping, missing = visemes.viseme_mapping_for(names)
        assert set_name == "arkit"
        assert missing == ()
        assert ("jawOpen", 0.7) in mapping["aa"]
        assert (f"mouthPress{left}", 0.6) in mapping["PP"]
        assert ("mouthPucker", 0.8) in mapping["ou"]


def test_vrm_expressions_both_versions():
    set_name, mapping, missing = visemes.viseme_mapping_for(["aa", "ih", "ou", "ee", "oh", "blink", "happy"])
    assert set_name == "vrm"
    assert mapping["E"] == [("ee", 1.0)]
    assert missing == ("PP",)
    set_name, mapping, _ = visemes.viseme_mapping_for(["A", "I", "U", "E", "O", "Blink", "Joy"])
    assert set_name == "vrm" and mapping["E"] == [("E", 1.0)] and mapping["ou"] == [("U", 1.0)]
    set_name, mapping, _ = visemes.viseme_mapping_for(["Fcl_MTH_A", "Fcl_MTH_I", "Fcl_MTH_U", "Fcl_MTH_E", "Fcl_MTH_O"])
    assert set_name == "vrm" and mapping["aa"] == [("Fcl_MTH_A", 1.0)]


def test_unknown_face_has_every_viseme_missing(shared_data):
    names = glb_target_names(shared_data / "gltf" / "RobotExpressive.glb")
    set_name, mapping, missing = visemes.viseme_mapping_for(names)
    assert set_name == "none"
    assert set(missing) == set(visemes.VISEMES_15) - {"sil"}
    assert all(entries == [] for entries in mapping.values())


def test_target_curves_apply_the_mapping_and_clip():
    names = ["jawOpen", "mouthPucker", "mouthFunnel", "mouthClose"]
    _, mapping, _ = visemes.viseme_mapping_for(names)
    weights = np.zeros((3, 15))
    weights[0, visemes.VISEMES_15.index("aa")] = 1.0
    weights[1, visemes.VISEMES_15.index("ou")] = 1.0
    weights[2, visemes.VISEMES_15.index("aa")] = 0.5
    weights[2, visemes.VISEMES_15.index("oh")] = 0.5
    curves = visemes.target_curves(weights, mapping, names)
    assert curves.shape == (3, 4)
    np.testing.assert_allclose(curves[0], [0.7, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(curves[1], [0.15, 0.8, 0.4, 0.0])
    np.testing.assert_allclose(curves[2], [0.5 * 0.7 + 0.5 * 0.45, 0.0, 0.3, 0.0])
    assert curves.min() >= 0.0 and curves.max() <= 1.0


# ----------------------------------------------------------------------------- stored viseme sets


def test_viseme_set_names_stand_for_15_set_visemes():
    assert visemes.visemes_for_name("PP") == ("PP",)
    assert visemes.visemes_for_name("pp") == ("PP",)
    assert visemes.visemes_for_name("ee") == ("E",)
    assert visemes.visemes_for_name("front") == ("E", "ih")
    assert visemes.visemes_for_name("jawOpen") == ()


def test_viseme_set_mapping_is_checked_and_merged():
    mapping = visemes.viseme_set_mapping(["front", "E", "nonsense"], ["mouthStretch", "mouthStretch", "jawOpen"],
                                         [0.4, 0.9, 1.0], ("mouthStretch", "jawOpen"), where="/Face")
    assert set(mapping) == set(visemes.VISEMES_15)
    assert mapping["E"] == (("mouthStretch", 0.9),) and mapping["ih"] == (("mouthStretch", 0.4),)
    assert visemes.missing_visemes(mapping) == tuple(v for v in visemes.VISEMES_15 if v not in ("sil", "E", "ih"))
    with pytest.raises(BadDataError, match="differ in length"):
        visemes.viseme_set_mapping(["PP"], [], [], (), where="/Face")
    with pytest.raises(BadDataError, match="'lips'"):
        visemes.viseme_set_mapping(["PP"], ["lips"], [1.0], ("jawOpen",), where="/Face")
    with pytest.raises(BadDataError, match="nan"):
        visemes.viseme_set_mapping(["PP"], ["jawOpen"], [float("nan")], ("jawOpen",), where="/Face")
