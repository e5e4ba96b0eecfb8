"""The speech-sync step: speech layer contents, synchronisation, the parametric head and bad input.

The engines are real (Debian ``espeak-ng libespeak-ng1 festival
festvox-kallpc16k``, PyPI ``pocketsphinx``), as in ``test_tts.py``.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import struct
from pathlib import Path

import numpy as np
import pytest

from vrz_cli.speech import face
from vrz_cli.speech import tts
from vrz_cli.speech import espeak as tts_espeak
from vrz_cli.speech import festival as tts_festival
from vrz_cli.speech import visemes
from support.cli_tools import run, single_error_line
from vrz_cli.speech.coarticulation import CoarticulationOptions
from vrz_cli.errors import UsageError
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync

REPO = Path(__file__).resolve().parent.parent
WALK_BVH = REPO / "samples" / "bvh" / "walk_35_01.bvh"
BILABIAL_TEXT = "Bob made a big map of Memphis, maybe by the pub. Pam's puppy bumped a blimp."
RAMP = CoarticulationOptions().ramp_seconds


# ----------------------------------------------------------------------------- reading back


class Written:
    """The speech layer of a written asset, read through the composed stage."""

    def __init__(self, folder: Path):
        from pxr import Usd, UsdSkel

        self.folder = folder
        self.root = folder / f"{folder.name}.usda"
        self.stage = Usd.Stage.Open(str(self.root))
        root = self.stage.GetDefaultPrim().GetPath()
        self.speech = self.stage.GetPrimAtPath(root.AppendChild("Speech"))
        self.audio = self.stage.GetPrimAtPath(root.AppendChild("SpeechAudio"))
        self.time_codes_per_second = self.stage.GetTimeCodesPerSecond()
        skel = next(prim for prim in self.stage.Traverse() if prim.IsA(UsdSkel.Skeleton))
        self.skeleton = skel
        target = UsdSkel.BindingAPI(skel).GetAnimationSourceRel().GetTargets()[0]
        self.animation = UsdSkel.Animation(self.stage.GetPrimAtPath(target))
        self.channel_names = [str(name) for name in self.animation.GetBlendShapesAttr().Get()]
        attribute = self.animation.GetBlendShapeWeightsAttr()
        self.time_codes = np.array(attribute.GetTimeSamples())
        self.weights = np.array([np.array(attribute.Get(code)) for code in self.time_codes])

    def attribute(self, name):
        return self.speech.GetAttribute(name).Get()

    def phones(self):
        return ([str(symbol) for symbol in self.attribute("speech:phones")],
                np.array(self.attribute("speech:phoneStartTimes")), np.array(self.attribute("speech:phoneEndTimes")))

    def wav(self):
        from pxr import UsdMedia

        path = UsdMedia.SpatialAudio(self.audio).GetFilePathAttr().Get()
        return tts.read_wav(path.resolvedPath)

    def audio_seconds(self) -> np.ndarray:
        """Audio time of each weight sample."""
        start = self.audio.GetAttribute("startTime").Get().GetValue()
        return (self.time_codes - start) / self.time_codes_per_second

    def mesh_mapping(self, mesh_name: str) -> dict[str, list[tuple[str, float]]]:
        prim = self.stage.GetPrimAtPath(self.stage.GetDefaultPrim().GetPath().AppendChild(mesh_name))
        assert prim.HasAPI("VisemeSetAPI")
        mapping: dict[str, list[tuple[str, float]]] = {}
        for name, target, weight in zip(prim.GetAttribute("viseme:names").Get(), prim.GetAttribute("viseme:targets").Get(),
                                        prim.GetAttribute("viseme:targetWeights").Get()):
            mapping.setdefault(str(name), []).append((str(target), float(weight)))
        return mapping

    def column(self, name: str) -> np.ndarray:
        return self.weights[:, self.channel_names.index(name)]


def layer_text(folder: Path, entity: str) -> str:
    return (folder / f"{entity}.usda").read_text()


def file_digests(folder: Path) -> dict[str, str]:
    return {path.name: hashlib.sha256(path.read_bytes()).hexdigest() for path in sorted(folder.iterdir()) if path.is_file()}


def closure_frames_ok(written: Written, mesh_name: str, viseme: str = "PP") -> list[tuple[float, float]]:
    """For each phone showing ``viseme``: (audio start, best recovered viseme weight) in the written weights."""
    mapping = written.mesh_mapping(mesh_name)
    target, target_weight = max(mapping[viseme], key=lambda entry: entry[1])
    column = written.column(target) / target_weight
    offset = float(written.attribute("speech:totalOffset"))
    times = written.audio_seconds() + offset
    frame = (written.time_codes[1] - written.time_codes[0]) / written.time_codes_per_second
    symbols, starts, ends = written.phones()
    phone_visemes = [str(name).split("+") for name in written.attribute("speech:visemes")]
    results = []
    for index, names in enumerate(phone_visemes):
        if viseme not in names:
            continue
        inside = (times >= starts[index] - frame) & (times <= ends[index] + frame)
        results.append((float(starts[index]), float(column[inside].max()) if inside.any() else 0.0))
    return results


# ----------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def reference_asset(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("reference") / "person"
    hanim_skeleton(folder, HanimSkeletonOptions(loa=1, skin=None))
    return folder


@pytest.fixture(scope="module")
def walk_asset(tmp_path_factory) -> Path:
    result = import_bvh(WALK_BVH, tmp_path_factory.mktemp("walk"), ImportBvhOptions(skin="rigid"))
    return result.asset_path.parent


@pytest.fixture(scope="module")
def spoken(reference_asset, tmp_path_factory):
    """The reference skeleton saying the bilabial text with the generated head, per engine."""
    results = {}
    for engine in ("espeak", "festival"):
        output = tmp_path_factory.mktemp(engine) / f"said_{engine}"
        result = run("speech-sync", reference_asset, "--text", BILABIAL_TEXT, "--engine", engine, "--add-face", "-o", output)
        assert result.exit_code == 0, result.stderr
        results[engine] = Written(output)
    return results


# ----------------------------------------------------------------------------- timing and closure


@pytest.mark.parametrize("engine", ["espeak", "festival"])
def test_phone_times_are_monotonic_and_cover_the_audio(spoken, engine):
    written = spoken[engine]
    symbols, starts, ends = written.phones()
    samples, sample_rate = written.wav()
    assert len(symbols) > 30
    assert starts[0] == 0.0
    assert np.all(np.diff(starts) > 0) and np.all(ends > starts)
    np.testing.assert_array_equal(starts[1:], ends[:-1])
    assert abs(ends[-1] - len(samples) / sample_rate) <= 1.0 / sample_rate
    assert written.attribute("speech:engine") == engine
    assert written.speech.GetCustomDataByKey("vrz:phoneSet") == ("espeak" if engine == "espeak" else "radio")
    assert len(written.attribute("speech:visemes")) == len(symbols)


@pytest.mark.parametrize("engine", ["espeak", "festival"])
def test_every_bilabial_reaches_full_closure_in_the_written_weights(spoken, engine):
    closures = closure_frames_ok(spoken[engine], "SpeechFace", "PP")
    assert len(closures) >= 15
    assert all(best >= 0.95 for _, best in closures), [entry for entry in closures if entry[1] < 0.95]
    labiodentals = closure_frames_ok(spoken[engine], "SpeechFace", "FF")
    assert labiodentals and all(best >= 0.95 for _, best in labiodentals)
    assert spoken[engine].weights.min() >= 0.0 and spoken[engine].weights.max() <= 1.0


@pytest.mark.parametrize("engine", ["espeak", "festival"])
def test_spatial_audio_timing_matches_the_wav(spoken, engine):
    from pxr import UsdMedia

    written = spoken[engine]
    audio = UsdMedia.SpatialAudio(written.audio)
    assert audio.GetFilePathAttr().Get().path == "./speech.wav"
    assert (written.folder / "speech.wav").is_file()
    samples, sample_rate = written.wav()
    duration = len(samples) / sample_rate
    start = audio.GetStartTimeAttr().Get().GetValue()
    end = audio.GetEndTimeAttr().Get().GetValue()
    one_frame = 1.0  # a time code is a frame at the asset's rate
    assert abs((end - start) - duration * written.time_codes_per_second) <= one_frame
    assert audio.GetPlaybackModeAttr().Get() == UsdMedia.Tokens.onceFromStartToEnd
    assert written.speech.GetRelationship("speech:audio").GetTargets() == [written.audio.GetPath()]
    # The weights start with the visual lead's pre-roll (20 ms: two frames at 60 fps)
    # and cover the audio to its last frame.
    assert written.time_codes[0] == 0.0 and start == 2.0
    assert end - one_frame <= written.time_codes[-1] <= end


def onsets_of(written: Written, target: str, threshold: float = 0.5) -> np.ndarray:
    column = written.column(target)
    rising = np.flatnonzero((column[1:] >= threshold) & (column[:-1] < threshold)) + 1
    return written.audio_seconds()[rising]


def test_viseme_onset_lead_is_within_the_configured_window(reference_asset, tmp_path):
    text = "A map, a pub, a mop."
    fps = 600
    written = {}
    for lead_ms in (0, 40):
        output = tmp_path / f"lead_{lead_ms}"
        result = run("speech-sync", reference_asset, "--text", text, "--add-face", "--fps", fps,
                     "--lead-ms", lead_ms, "-o", output)
        assert result.exit_code == 0, result.stderr
        written[lead_ms] = Written(output)
    symbols, starts, ends = written[0].phones()
    bilabial = [index for index, names in enumerate(written[0].attribute("speech:visemes")) if "PP" in str(names)]
    assert len(bilabial) >= 4
    for lead_ms, record in written.items():
        lead = lead_ms / 1000.0
        assert record.attribute("speech:visualLead") == pytest.approx(lead)
        assert record.attribute("speech:totalOffset") == pytest.approx(lead)
        onsets = onsets_of(record, "mouthClose")
        assert len(onsets) == len(bilabial)
        audio_starts, audio_ends = starts[bilabial], ends[bilabial]
        # The lips start closing before the sound by at most the lead plus one coarticulation
        # ramp, and are half closed by the middle of the (shifted) segment at the latest.
        assert np.all(onsets >= audio_starts - lead - RAMP - 1.0 / fps)
        assert np.all(onsets <= 0.5 * (audio_starts + audio_ends) - lead + 1.0 / fps)
    np.testing.assert_allclose(onsets_of(written[0], "mouthClose") - onsets_of(written[40], "mouthClose"), 0.040,
                               atol=1.5 / fps)


def test_latencies_fold_into_one_recorded_offset(reference_asset, tmp_path):
    output = tmp_path / "late"
    result = run("speech-sync", reference_asset, "--text", "Hello there.", "--add-face", "--lead-ms", 20,
                 "--audio-latency", 0.03, "--video-latency", 0.05, "--listener-distance", 3.43, "-o", output)
    assert result.exit_code == 0, result.stderr
    written = Written(output)
    assert written.attribute("speech:audioLatency") == pytest.approx(0.03)
    assert written.attribute("speech:videoLatency") == pytest.approx(0.05)
    assert written.attribute("speech:listenerDistance") == pytest.approx(3.43)
    assert written.attribute("speech:totalOffset") == pytest.approx(0.02 + 0.05 - 0.03 - 0.01)


# ----------------------------------------------------------------------------- layers and validity


def test_results_validate_clean(spoken, walk_asset, tmp_path):
    output = tmp_path / "walk_says"
    result = run("speech-sync", walk_asset, "--text", "Hello, I am walking.", "--add-face", "--emotion", "happy",
                 "-o", output)
    assert result.exit_code == 0, result.stderr
    for folder in (spoken["espeak"].folder, spoken["festival"].folder, output):
        checked = run("validate", "--json", folder)
        findings = json.loads(checked.stdout)
        assert checked.exit_code == 0, findings
        assert not [finding for finding in findings if finding["severity"] in ("error", "warning")], findings


def test_only_the_speech_layer_is_written(walk_asset, tmp_path):
    output = tmp_path / "copy"
    before = file_digests(walk_asset)
    result = run("speech-sync", walk_asset, "--text", "Pick a peck of pickled peppers.", "--add-face", "-o", output)
    assert result.exit_code == 0, result.stderr
    assert file_digests(walk_asset) == before, "the source asset is untouched"
    after = file_digests(output)
    renamed_root = {("copy.usda" if name == f"{walk_asset.name}.usda" else name): digest for name, digest in before.items()}
    changed = {name for name in after if after[name] != renamed_root.get(name)}
    # The root layer (the manifest) changes only to widen the time range to the longer speech.
    assert changed == {"speech.usda", "speech.wav", "copy.usda"}
    from pxr import Usd

    stage = Usd.Stage.Open(str(output / "copy.usda"))
    audio = next(prim for prim in stage.Traverse() if prim.GetTypeName() == "SpatialAudio")
    assert stage.GetEndTimeCode() >= audio.GetAttribute("endTime").Get()

    in_place = tmp_path / "in_place"
    shutil.copytree(walk_asset, in_place)
    (in_place / f"{walk_asset.name}.usda").rename(in_place / "in_place.usda")
    before = file_digests(in_place)
    result = run("speech-sync", in_place, "--text", "Pick a peck of pickled peppers.", "--add-face", "-o", in_place)
    assert result.exit_code == 0, result.stderr
    after = file_digests(in_place)
    assert {name for name in after if after[name] != before.get(name)} == {"speech.usda", "speech.wav", "in_place.usda"}


def test_bound_animation_gets_an_over_and_no_animation_gets_one_defined(walk_asset, spoken, tmp_path):
    from pxr import Sdf

    output = tmp_path / "walk_over"
    result = run("speech-sync", walk_asset, "--text", "Bob was here.", "--add-face", "-o", output)
    assert result.exit_code == 0, result.stderr
    written = Written(output)
    clip = written.animation.GetPrim().GetPath()
    assert str(clip).endswith("/Motion/walk_35_01")
    speech_layer = Sdf.Layer.FindOrOpen(str(output / "speech.usda"))
    spec = speech_layer.GetPrimAtPath(clip)
    assert spec.specifier == Sdf.SpecifierOver
    assert "blendShapeWeights" in spec.attributes and "rotations" not in spec.attributes
    assert "blendShapes" not in layer_text(output, "motion")
    # The clip still moves the skeleton: its joint samples are untouched.
    assert len(written.animation.GetRotationsAttr().GetTimeSamples()) == 210

    reference = spoken["espeak"]
    path = reference.animation.GetPrim().GetPath()
    assert path.name == "SpeechAnimation"
    speech_layer = Sdf.Layer.FindOrOpen(str(reference.folder / "speech.usda"))
    assert speech_layer.GetPrimAtPath(path).specifier == Sdf.SpecifierDef
    skeleton_spec = speech_layer.GetPrimAtPath(reference.skeleton.GetPath())
    assert skeleton_spec.specifier == Sdf.SpecifierOver
    assert "skel:animationSource" in skeleton_spec.relationships
    assert len(reference.animation.GetJointsAttr().Get()) == 18


def test_rerun_in_place_replaces_the_speech_and_keeps_the_head(reference_asset, tmp_path):
    folder = tmp_path / "again"
    first = run("speech-sync", reference_asset, "--text", "First words.", "--add-face", "-o", folder)
    assert first.exit_code == 0, first.stderr
    second = run("speech-sync", folder, "--text", "Second words, maybe.", "-o", folder)
    assert second.exit_code == 0, second.stderr
    written = Written(folder)
    assert written.attribute("speech:text") == "Second words, maybe."
    assert written.stage.GetPrimAtPath(written.stage.GetDefaultPrim().GetPath().AppendChild("SpeechFace"))
    assert layer_text(folder, "speech").count('def Speech "Speech"') == 1


def test_output_is_deterministic(reference_asset, tmp_path):
    digests = []
    for name in ("one", "two"):
        result = run("speech-sync", reference_asset, "--text", BILABIAL_TEXT, "--add-face", "-o", tmp_path / name)
        assert result.exit_code == 0, result.stderr
        digests.append({key: value for key, value in file_digests(tmp_path / name).items() if key not in
                        ("one.usda", "two.usda")})
    assert digests[0] == digests[1]


# ----------------------------------------------------------------------------- faces


ARKIT_SHAPES = ("jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthPress_L", "mouthPress_R", "mouthRollLower",
                "mouthRollUpper", "mouthSmile_L", "mouthSmile_R", "mouthStretch_L", "mouthStretch_R", "mouthLowerDown_L",
                "mouthLowerDown_R", "mouthUpperUp_L", "mouthUpperUp_R", "mouthShrugUpper", "tongueOut", "eyeBlink_L")


def make_arkit_face(folder: Path, reference_asset: Path, shapes=ARKIT_SHAPES, default_weights=None) -> None:
    """A copy of the reference skeleton with an integument head that has ``shapes`` (ARKit-style by default)."""
    from pxr import Sdf, UsdSkel, Vt

    from vrz_cli.core.mesh import SkinnedMesh
    from vrz_cli.usd.integument import write_skinned_mesh
    from vrz_cli.usd.stage import Asset
    from vrz_cli.usd.skel import read_skeleton

    shutil.copytree(reference_asset, folder)
    (folder / f"{reference_asset.name}.usda").rename(folder / f"{folder.name}.usda")
    asset = Asset.open(folder)
    root = asset.default_prim.GetPath()
    skullbase = read_skeleton(asset.stage.GetPrimAtPath(root.AppendChild("Skeleton"))).joint_names.index("skullbase")
    head = face.head_frame(np.array([0.0, 1.605, -0.025]), np.array([0.0, 1.75, -0.01]))
    generated = face.build_face(head, skullbase, face.FaceOptions(segments=12, rings=8))
    mesh = SkinnedMesh("Head", generated.points, generated.normals, generated.triangles, generated.joint_indices,
                       generated.joint_weights, None)
    with asset.controller("integument") as controller:
        usd_mesh = write_skinned_mesh(controller.stage, root.AppendChild("Head"), root.AppendChild("Skeleton"), mesh)
        targets = []
        for index, name in enumerate(shapes):
            shape = UsdSkel.BlendShape.Define(controller.stage, root.AppendChild("Head").AppendChild(name))
            shape.CreateOffsetsAttr(Vt.Vec3fArray([(0.001 * (index + 1), 0.0, 0.0)]))
            shape.CreatePointIndicesAttr(Vt.IntArray([index]))
            targets.append(shape.GetPath())
        binding = UsdSkel.BindingAPI(usd_mesh.GetPrim())
        binding.CreateBlendShapesAttr(Vt.TokenArray(list(shapes)))
        binding.CreateBlendShapeTargetsRel().SetTargets([Sdf.Path(path) for path in targets])
        if default_weights is not None:
            usd_mesh.GetPrim().CreateAttribute("vrz:defaultBlendShapeWeights", Sdf.ValueTypeNames.FloatArray,
                                               custom=True).Set(Vt.FloatArray(list(default_weights)))
    asset.close()


def test_a_face_without_a_viseme_set_gets_one_from_its_names(reference_asset, tmp_path):
    source = tmp_path / "arkit"
    make_arkit_face(source, reference_asset)
    integument_before = layer_text(source, "integument")
    output = tmp_path / "arkit_says"
    result = run("speech-sync", source, "--text", BILABIAL_TEXT, "-o", output)
    assert result.exit_code == 0, result.stderr
    assert layer_text(output, "integument") == integument_before
    speech = layer_text(output, "speech")
    assert 'over "Head" (' in speech and "VisemeSetAPI" in speech
    written = Written(output)
    mapping = written.mesh_mapping("Head")
    assert written.stage.GetPrimAtPath(written.stage.GetDefaultPrim().GetPath().AppendChild("Head")).GetCustomDataByKey(
        "vrz:targetConvention") == "arkit"
    _, expected, _ = visemes.viseme_mapping_for(ARKIT_SHAPES)
    assert mapping["PP"] == [(target, pytest.approx(weight)) for target, weight in expected["PP"]]
    closures = closure_frames_ok(written, "Head", "PP")
    assert len(closures) >= 15 and all(best >= 0.95 for _, best in closures)
    # Every blend shape is a channel, undriven ones at zero.
    assert written.channel_names == list(ARKIT_SHAPES)
    assert not written.column("eyeBlink_L").any()


def test_emotion_shows_on_expression_meshes_and_defaults_are_kept(reference_asset, tmp_path):
    source = tmp_path / "robot"
    make_arkit_face(source, reference_asset, shapes=("Angry", "Sad", "Surprised"), default_weights=(0.0, 0.0, 0.25))
    refused = run("speech-sync", source, "--text", "Oh no.", "--emotion", "sad", "-o", tmp_path / "a")
    assert refused.exit_code == 1
    assert "Head has 3 blend shapes (Angry, Sad, Surprised), none a viseme target" in single_error_line(refused, "speech-sync")
    output = tmp_path / "robot_sad"
    result = run("speech-sync", source, "--text", "Oh no, I am so sad today.", "--emotion", "sad", "--add-face",
                 "-o", output)
    assert result.exit_code == 0, result.stderr
    written = Written(output)
    middle = len(written.time_codes) // 2
    assert written.column("Sad")[middle] == pytest.approx(1.0) and written.column("sad")[middle] == pytest.approx(1.0)
    assert not written.column("Angry").any()
    np.testing.assert_allclose(written.column("Surprised"), 0.25)


def test_missing_viseme_targets_are_named(walk_asset, tmp_path):
    output = tmp_path / "mute"
    result = run("speech-sync", walk_asset, "--text", "Hello.", "-o", output)
    assert result.exit_code == 1
    line = single_error_line(result, "speech-sync")
    assert "Mannequin has no blend shapes" in line
    assert "missing visemes: PP FF TH DD kk CH SS nn RR aa E ih oh ou" in line and "--add-face" in line
    assert not output.exists()


def test_emotion_shows_on_the_face(reference_asset, tmp_path):
    output = tmp_path / "glad"
    result = run("speech-sync", reference_asset, "--text", "What a lovely sunny morning this is.", "--add-face",
                 "--emotion", "happy", "-o", output)
    assert result.exit_code == 0, result.stderr
    written = Written(output)
    happy = written.column("happy")
    assert written.attribute("speech:emotion") == "happy"
    assert happy[0] == 0.0 and happy[-1] == pytest.approx(0.0, abs=0.02)
    assert happy[len(happy) // 2] == pytest.approx(1.0)
    assert not written.column("sad").any()


# ----------------------------------------------------------------------------- recordings and long text


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    utterance = tts.synthesize(BILABIAL_TEXT)
    path = tmp_path_factory.mktemp("recording") / "take.wav"
    utterance.write_wav(path)
    return utterance, path


def test_a_recording_is_aligned_and_kept(reference_asset, recording, tmp_path):
    reference, path = recording
    output = tmp_path / "recorded"
    result = run("speech-sync", reference_asset, "--audio", path, "--text", BILABIAL_TEXT, "--add-face", "-o", output)
    assert result.exit_code == 0, result.stderr
    written = Written(output)
    assert written.attribute("speech:engine") == "recorded"
    assert written.speech.GetCustomDataByKey("vrz:phoneSet") == "arpabet"
    samples, sample_rate = written.wav()
    assert sample_rate == reference.sample_rate and np.array_equal(samples, reference.samples)
    symbols, starts, ends = written.phones()
    assert abs(ends[-1] - len(samples) / sample_rate) <= 1.0 / sample_rate
    closures = closure_frames_ok(written, "SpeechFace", "PP")
    assert len(closures) >= 15 and all(best >= 0.95 for _, best in closures)


def test_long_text_is_chunked_per_sentence(reference_asset, tmp_path):
    sentences = [f"Sentence {index} is about a big brown {word}." for index, word in
                 enumerate(["dog", "cat", "bird", "boat"] * 3)]
    text = " ".join(sentences)
    result = speech_sync(reference_asset, tmp_path / "chunks",
                         SpeechSyncOptions(text=text, add_face=True, max_chunk_characters=80))
    assert len(tts.split_sentences(text, 80)) >= 6
    written = Written(tmp_path / "chunks")
    symbols, starts, ends = written.phones()
    np.testing.assert_array_equal(starts[1:], ends[:-1])
    samples, sample_rate = written.wav()
    assert abs(ends[-1] - len(samples) / sample_rate) <= 1.0 / sample_rate
    assert written.attribute("speech:text") == text
    assert result.words == len(text.split())
    assert set(result.timings) >= {"synthesis", "curves", "layer_write", "total"}


@pytest.mark.slow
def test_ten_thousand_words_are_chunked_not_refused(reference_asset, tmp_path):
    text = " ".join(("the quick brown fox jumps over the lazy dog and then it runs home . " * 700).split())
    text_file = tmp_path / "long.txt"
    text_file.write_text(text)
    # Above the default cap of 20,000 characters: a longer text needs --max-characters.
    result = run("speech-sync", reference_asset, "--text-file", text_file, "--add-face", "--fps", 10,
                 "--max-characters", 60_000, "-o", tmp_path / "long")
    assert result.exit_code == 0, result.stderr
    written = Written(tmp_path / "long")
    assert len(written.attribute("speech:text").split()) >= 10_000
    samples, sample_rate = written.wav()
    assert len(samples) / sample_rate > 2000.0
    assert abs(written.phones()[2][-1] - len(samples) / sample_rate) <= 1.0 / sample_rate


# ----------------------------------------------------------------------------- bad input


@pytest.mark.parametrize("text, code, message", [
    ("", 2, "the text is empty"),
    ("   \n ", 2, "the text is empty"),
    ("...", 2, "no speakable words"),
    ("bell\x07here", 2, "U+0007"),
    ("你好世界", 2, "'cmn'"),
])
def test_bad_text_is_one_clear_error_line(reference_asset, tmp_path, text, code, message):
    output = tmp_path / "out"
    result = run("speech-sync", reference_asset, "--text", text, "--add-face", "-o", output)
    assert result.exit_code == code
    assert message in single_error_line(result, "speech-sync")
    assert not output.exists()


def test_other_languages_are_read_by_their_voice(reference_asset, tmp_path):
    result = run("speech-sync", reference_asset, "--text", "Привет, мир.", "--voice", "ru", "--add-face", "-o",
                 tmp_path / "ru")
    assert result.exit_code == 0, result.stderr
    written = Written(tmp_path / "ru")
    assert written.attribute("speech:voice") == "ru"


def test_festival_reports_characters_it_cannot_read(reference_asset, tmp_path):
    result = run("speech-sync", reference_asset, "--text", "Grüße aus Köln, 東京.", "--engine", "festival", "--add-face",
                 "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert "U+6771" in single_error_line(result, "speech-sync")


def test_text_options_and_files(reference_asset, tmp_path):
    both = run("speech-sync", reference_asset, "--text", "Hi.", "--text-file", __file__, "-o", tmp_path / "a")
    assert both.exit_code == 2 and "--text-file" in single_error_line(both, "speech-sync")
    neither = run("speech-sync", reference_asset, "-o", tmp_path / "a")
    assert neither.exit_code == 2
    single_error_line(neither, "speech-sync")
    latin1 = tmp_path / "latin1.txt"
    latin1.write_bytes("Caf\xe9 au lait.".encode("latin-1"))
    bad = run("speech-sync", reference_asset, "--text-file", latin1, "--add-face", "-o", tmp_path / "a")
    assert bad.exit_code == 1
    assert "not UTF-8" in single_error_line(bad, "speech-sync") and str(latin1) in bad.stderr
    good = tmp_path / "words.txt"
    good.write_text("\ufeffHello from a file.\n", encoding="utf-8")
    fine = run("speech-sync", reference_asset, "--text-file", good, "--add-face", "-o", tmp_path / "b")
    assert fine.exit_code == 0, fine.stderr
    assert Written(tmp_path / "b").attribute("speech:text") == "Hello from a file.\n"
    assert not (tmp_path / "a").exists()


def test_missing_espeak_names_the_install_command(reference_asset, tmp_path, monkeypatch):
    # The library is absent under this name, as on a machine without libespeak-ng1.
    monkeypatch.setattr(tts_espeak, "DEFAULT_LIBRARY", "libespeak-ng-missing.so.9")
    result = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "apt-get install espeak-ng libespeak-ng1" in single_error_line(result, "speech-sync")
    assert not (tmp_path / "out").exists()


def test_missing_festival_names_the_install_command(reference_asset, tmp_path, monkeypatch):
    tts_festival.shutdown_warm_server()
    monkeypatch.setenv("PATH", str(tmp_path / "empty-bin"))
    result = run("speech-sync", reference_asset, "--text", "Hello.", "--engine", "festival", "--add-face",
                 "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "apt-get install festival festvox-kallpc16k" in single_error_line(result, "speech-sync")
    assert not (tmp_path / "out").exists()


def test_corrupt_or_mismatched_recordings(reference_asset, recording, tmp_path):
    broken = tmp_path / "broken.wav"
    broken.write_bytes(b"RIFF\x10\x00\x00\x00WAVEjunk\xff\xff\xff\xff")
    result = run("speech-sync", reference_asset, "--audio", broken, "--text", "Hello.", "--add-face", "-o", tmp_path / "a")
    assert result.exit_code == 1
    assert str(broken) in single_error_line(result, "speech-sync")
    _, take = recording
    result = run("speech-sync", reference_asset, "--audio", take, "--text", "The quick brown fox jumps over the lazy dog.",
                 "--add-face", "-o", tmp_path / "a")
    assert result.exit_code == 1
    assert "does not match the text" in single_error_line(result, "speech-sync")
    missing = run("speech-sync", reference_asset, "--audio", tmp_path / "nope.wav", "--text", "Hi.", "--add-face",
                  "-o", tmp_path / "a")
    assert missing.exit_code == 2
    single_error_line(missing, "speech-sync")
    assert not (tmp_path / "a").exists()


@pytest.mark.parametrize("flags, message", [
    (["--lead-ms", "50"], "--lead-ms"),
    (["--lead-ms", "-1"], "--lead-ms"),
    (["--emotion", "grumpy"], "'grumpy'"),
    (["--fps", "0"], "--fps must be a positive number"),
    (["--audio-latency", "-0.1"], "audio_latency_seconds"),
    (["--voice", "xx-nowhere"], "'xx-nowhere'"),
])
def test_bad_options_are_usage_errors(reference_asset, tmp_path, flags, message):
    result = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", *flags, "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert message in single_error_line(result, "speech-sync")
    assert not (tmp_path / "out").exists()


def test_existing_output_needs_force(reference_asset, tmp_path):
    output = tmp_path / "taken"
    output.mkdir()
    (output / "keep.txt").write_text("mine")
    refused = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "-o", output)
    assert refused.exit_code == 2 and "is not a vrz asset" in single_error_line(refused, "speech-sync")
    assert (output / "keep.txt").read_text() == "mine"
    # A folder vrz did not write is never replaced, even with --force.
    foreign = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "--force", "-o", output)
    assert foreign.exit_code == 2 and "is not a vrz asset" in single_error_line(foreign, "speech-sync")
    assert (output / "keep.txt").read_text() == "mine"
    (output / "keep.txt").unlink()
    output.rmdir()
    first = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "-o", output)
    assert first.exit_code == 0, first.stderr
    refused = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "-o", output)
    assert refused.exit_code == 2 and "--force" in single_error_line(refused, "speech-sync")
    forced = run("speech-sync", reference_asset, "--text", "Goodbye.", "--add-face", "--force", "-o", output)
    assert forced.exit_code == 0, forced.stderr
    assert (output / "taken.usda").is_file() and "Goodbye" in (output / "speech.usda").read_text()
    inside = run("speech-sync", reference_asset, "--text", "Hello.", "--add-face", "-o", reference_asset / "sub")
    assert inside.exit_code == 2
    single_error_line(inside, "speech-sync")


def test_a_registered_engine_is_an_engine_of_the_step(reference_asset, tmp_path, monkeypatch):
    """An engine added with register_engine is accepted by SpeechSyncOptions and spoken by speech_sync."""
    from vrz_cli.speech import engines

    monkeypatch.setattr(engines, "_ENGINES", dict(engines._ENGINES))

    def bilabial_engine(text, voice):
        symbols = ("SIL", "M", "AA", "P", "AA", "SIL")
        starts = np.array([0.0, 0.1, 0.2, 0.4, 0.5, 0.7])
        samples = (6000 * np.sin(np.arange(16000) * 0.1)).astype(np.int16)
        return tts.SynthesisChunk(symbols, starts, np.append(starts[1:], 1.0), samples, 16000, "flat", "arpabet")

    with pytest.raises(UsageError, match="'bilabial'"):
        SpeechSyncOptions(text="Mapa.", engine="bilabial")
    engines.register_engine("bilabial", bilabial_engine)
    result = speech_sync(reference_asset, tmp_path / "says", SpeechSyncOptions(text="Mapa.", engine="bilabial",
                                                                             add_face=True))
    assert result.engine == "bilabial" and result.voice == "flat" and result.phones == 6
    assert result.duration_seconds == 1.0
    written = Written(tmp_path / "says")
    assert written.attribute("speech:engine") == "bilabial"
    assert [str(symbol) for symbol in written.attribute("speech:phones")] == ["SIL", "M", "AA", "P", "AA", "SIL"]
    assert written.column("mouthClose").max() == pytest.approx(1.0)


def test_library_options_are_checked():
    with pytest.raises(UsageError, match="'klatt'"):
        SpeechSyncOptions(text="Hi.", engine="klatt")
    with pytest.raises(UsageError, match="intensity"):
        SpeechSyncOptions(text="Hi.", emotion="sad", emotion_intensity=1.5)
    with pytest.raises(UsageError, match="text must be a string"):
        SpeechSyncOptions(text=None)


# ----------------------------------------------------------------------------- glTF


def glb_json(path: Path) -> dict:
    data = path.read_bytes()
    length = struct.unpack_from("<I", data, 12)[0]
    return json.loads(data[20:20 + length])


def test_the_glb_animates_the_face_morph_targets(spoken, tmp_path):
    from vrz_cli.io.gltf.read import accessor_array, read_gltf

    glb = tmp_path / "said.glb"
    result = run("export-gltf", spoken["espeak"].folder, "-o", glb)
    assert result.exit_code == 0, result.stderr
    assert "validator: 0 errors" in result.stdout
    document = read_gltf(glb)
    meshes = [index for index, mesh in enumerate(document.json["meshes"]) if mesh.get("name") == "SpeechFace"]
    assert len(meshes) == 1
    mesh = document.json["meshes"][meshes[0]]
    assert len(mesh["primitives"][0]["targets"]) == len(face.FACE_BLEND_SHAPES)
    assert mesh["extras"]["targetNames"] == list(face.FACE_BLEND_SHAPES)
    face_node = next(index for index, node in enumerate(document.json["nodes"]) if node.get("mesh") == meshes[0])
    animation = next(item for item in document.json["animations"] if item["name"] == "SpeechAnimation")
    channel = next(channel for channel in animation["channels"] if channel["target"]["path"] == "weights")
    assert channel["target"]["node"] == face_node
    sampler = animation["samplers"][channel["sampler"]]
    times = accessor_array(document, sampler["input"])
    values = accessor_array(document, sampler["output"]).reshape(len(times), -1)
    written = spoken["espeak"]
    assert len(times) == len(written.time_codes)
    np.testing.assert_allclose(times, (written.time_codes - written.time_codes[0]) / written.time_codes_per_second,
                               atol=1e-6)
    columns = [written.channel_names.index(name) for name in face.FACE_BLEND_SHAPES]
    np.testing.assert_allclose(values, written.weights[:, columns], atol=1e-6)
    assert values[:, face.FACE_BLEND_SHAPES.index("mouthClose")].max() >= 0.95


def test_demo_makes_the_mannequin_speak(tmp_path):
    from vrz_cli.io.gltf.read import read_gltf

    result = run("demo", "-o", tmp_path / "demo")
    assert result.exit_code == 0, result.stderr
    speaking = tmp_path / "demo" / "walk_35_01_speaking"
    assert "made walk_35_01 say 'Hello, my name is Bob.'" in result.stdout
    assert f"validated {speaking / 'walk_35_01_speaking.usda'}: 0 errors" in result.stdout
    written = Written(speaking)
    samples, sample_rate = written.wav()
    assert len(samples) / sample_rate > 1.0
    closures = closure_frames_ok(written, "SpeechFace", "PP")
    assert len(closures) >= 2 and all(best >= 0.95 for _, best in closures)
    document = read_gltf(tmp_path / "demo" / "walk_35_01_speaking.glb")
    face_mesh = next(index for index, mesh in enumerate(document.json["meshes"]) if mesh["name"] == "SpeechFace")
    face_node = next(index for index, node in enumerate(document.json["nodes"]) if node.get("mesh") == face_mesh)
    assert any(channel["target"] == {"node": face_node, "path": "weights"}
               for animation in document.json["animations"] for channel in animation["channels"])


def test_glb_export_writes_the_wav_beside_with_its_start_offset(tmp_path):
    import json
    import struct

    from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
    from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
    from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync
    from vrz_cli.speech.tts import read_wav

    person = hanim_skeleton(tmp_path / "person", HanimSkeletonOptions(loa=1, skin=None)).asset_path.parent
    result = speech_sync(person, tmp_path / "says", SpeechSyncOptions(text="Bob met a friend.", add_face=True))
    glb = tmp_path / "says.glb"
    export_gltf(result.asset_path, glb, ExportGltfOptions())
    data = glb.read_bytes()
    document = json.loads(data[20:20 + struct.unpack_from("<I", data, 12)[0]])
    audio = document["extras"]["vrz"]["audio"][0]
    assert audio["uri"] == "says.wav" and (tmp_path / "says.wav").is_file()
    samples, rate = read_wav(tmp_path / "says.wav")
    fps = 60.0
    assert abs((audio["endTime"] - audio["startTime"]) - len(samples) / rate) <= 1.0 / fps
    assert audio["startTime"] >= 0.0
    weights_channels = [c for a in document["animations"] for c in a["channels"] if c["target"]["path"] == "weights"]
    assert weights_channels
    sampler = document["animations"][0]["samplers"][weights_channels[0]["sampler"]]
    assert document["accessors"][sampler["input"]]["max"][0] >= audio["endTime"] - 1.0 / fps, "weights cover the whole utterance"
