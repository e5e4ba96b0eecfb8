"""Cohen–Massaro coarticulation: closures, lead, bounds and emotion curves."""

from __future__ import annotations

import json
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.speech import coarticulation as co
from vrz_cli.speech import tts
from vrz_cli.speech import visemes
from vrz_cli.errors import UsageError

BILABIAL_TEXT = "Bob made a big map of Memphis, maybe by the pub. Pam's puppy bumped a blimp."


@pytest.fixture(scope="module")
def bilabial_utterance():
    return tts.synthesize(BILABIAL_TEXT)


def make_track(names, durations, start=0.0):
    ends = start + np.cumsum(durations)
    starts = np.concatenate(([start], ends[:-1]))
    return visemes.VisemeTrack(tuple(names), starts, ends, np.arange(len(names)), "15")


def segment_frames(curves, start, end):
    """Frames whose (visual) time lies inside [start, end) shifted by the curves' offset."""
    times = curves.times + curves.offset_seconds
    return np.flatnonzero((times >= start) & (times < end))


def test_every_bilabial_of_real_speech_closes(bilabial_utterance):
    curves = co.viseme_curves(bilabial_utterance)
    track = visemes.utterance_viseme_track(bilabial_utterance)
    pp = curves.column("PP")
    bilabials = [index for index, name in enumerate(track.visemes) if name == "PP"]
    assert len(bilabials) >= 15
    for index in bilabials:
        frames = segment_frames(curves, track.starts[index] - 1 / 60, track.ends[index] + 1 / 60)
        assert frames.size and pp[frames].max() >= 0.95, (index, track.starts[index])
    labiodentals = [index for index, name in enumerate(track.visemes) if name == "FF"]
    assert labiodentals
    for index in labiodentals:
        frames = segment_frames(curves, track.starts[index] - 1 / 60, track.ends[index] + 1 / 60)
        assert curves.column("FF")[frames].max() >= 0.95


viseme_names = st.sampled_from(visemes.VISEMES_15)


@settings(max_examples=80, deadline=None)
@given(
    names=st.lists(viseme_names, min_size=1, max_size=30),
    data=st.data(),
    fps=st.sampled_from([24.0, 30.0, 60.0, 90.0]),
    lead=st.floats(0.0, 0.04),
)
def test_closures_bounds_and_sums_hold_for_any_track(names, data, fps, lead):
    # Segments at least one frame long, so that two full-weight segments never share their nearest frame.
    durations = data.draw(st.lists(st.floats(1.05 / fps, 0.6), min_size=len(names), max_size=len(names)))
    track = make_track(names, durations)
    options = co.CoarticulationOptions(frames_per_second=fps, visual_lead_seconds=lead)
    curves = co.viseme_curves(track, options)
    weights = curves.weights
    assert weights.shape == (co.frame_count_for(track.ends[-1], fps), 15)
    assert weights.min() >= 0.0 and weights.max() <= 1.0
    np.testing.assert_allclose(weights.sum(axis=1), 1.0, atol=1e-9)
    for index, name in enumerate(names):
        if name not in ("PP", "FF"):
            continue
        visual_start = track.starts[index] - lead
        visual_end = track.ends[index] - lead
        centre_frame = int(round(0.5 * (visual_start + visual_end) * fps))
        if not 0 <= centre_frame < curves.frame_count:
            continue  # the segment's middle is before frame 0 or after the last frame
        frames = np.arange(int(np.floor(visual_start * fps)), int(np.ceil(visual_end * fps)) + 1)
        frames = frames[(frames >= 0) & (frames < curves.frame_count)]
        assert curves.column(name)[frames].max() >= 0.95, (index, name)


def test_visual_lead_moves_onsets_by_the_configured_amount():
    track = make_track(["sil", "aa", "PP", "aa", "SS", "ou", "PP", "E", "sil"],
                       [0.3, 0.15, 0.08, 0.2, 0.1, 0.15, 0.07, 0.2, 0.3])
    fps = 1000.0
    onsets = {}
    for lead in (0.0, 0.025, 0.04):
        curves = co.viseme_curves(track, co.CoarticulationOptions(frames_per_second=fps, visual_lead_seconds=lead))
        pp = curves.column("PP")
        rising = np.flatnonzero((pp[1:] >= 0.5) & (pp[:-1] < 0.5)) + 1
        onsets[lead] = rising / fps
        audio_starts = track.starts[[2, 6]]
        assert len(rising) == 2
        # The mouth starts closing before the sound, by at most the lead plus the coarticulation ramp.
        assert np.all(onsets[lead] <= audio_starts + 0.5 * 0.075)
        assert np.all(onsets[lead] >= audio_starts - lead - 0.06)
    np.testing.assert_allclose(onsets[0.0] - onsets[0.025], 0.025, atol=1.5 / fps)
    np.testing.assert_allclose(onsets[0.0] - onsets[0.04], 0.04, atol=1.5 / fps)


def test_latency_folding_gives_one_offset():
    folded = co.CoarticulationOptions(visual_lead_seconds=0.02, audio_latency_seconds=0.03,
                                      video_latency_seconds=0.05, listener_distance_m=3.43)
    # Lead 20 ms, video 50 ms later, audio 30 ms later and 10 ms on its way to the listener.
    assert folded.offset_seconds == pytest.approx(0.03)
    track = make_track(["sil", "PP", "aa", "sil"], [0.3, 0.08, 0.2, 0.3])
    plain = co.CoarticulationOptions(visual_lead_seconds=0.03)
    np.testing.assert_allclose(co.viseme_curves(track, folded).weights, co.viseme_curves(track, plain).weights,
                               atol=1e-9)
    late = co.CoarticulationOptions(visual_lead_seconds=0.0, audio_latency_seconds=0.2)
    assert late.offset_seconds == pytest.approx(-0.2)


@pytest.mark.parametrize("field, value", [
    ("visual_lead_seconds", 0.05), ("visual_lead_seconds", -0.01), ("frames_per_second", 0.0),
    ("rate_per_second", -5.0), ("shape_exponent", float("nan")), ("audio_latency_seconds", -0.1),
    ("full_weight_fraction", 0.0), ("dominance", {"XX": 1.0}), ("rates", {"PP": 0.0}),
    ("full_weight_visemes", ("ZZ",)),
])
def test_bad_options_are_usage_errors(field, value):
    with pytest.raises(UsageError) as raised:
        co.CoarticulationOptions(**{field: value})
    shown = next(iter(value)) if isinstance(value, (dict, tuple)) else value
    if isinstance(value, dict):
        shown = next(iter(value.items()))[0] if field == "dominance" else next(iter(value.values()))
    assert repr(shown) in str(raised.value)


def test_default_mappings_are_immutable():
    options = co.CoarticulationOptions()
    with pytest.raises(TypeError):
        options.dominance["PP"] = 0.1
    assert co.CoarticulationOptions().dominance["PP"] == co.DEFAULT_DOMINANCE["PP"]


def test_long_pause_rests_and_long_vowel_holds():
    track = make_track(["aa", "sil", "oh"], [0.5, 2.0, 0.6])
    curves = co.viseme_curves(track, co.CoarticulationOptions(visual_lead_seconds=0.0))
    times = curves.times
    middle_of_pause = (times > 0.8) & (times < 2.2)
    assert curves.column("sil")[middle_of_pause].min() > 0.999
    middle_of_vowel = (times > 2.6) & (times < 3.0)
    assert curves.column("oh")[middle_of_vowel].min() > 0.99


def test_coarticulation_blends_short_consonants_with_vowels():
    track = make_track(["ou", "kk", "aa"], [0.2, 0.05, 0.2])
    fast = co.CoarticulationOptions(frames_per_second=1000.0, visual_lead_seconds=0.0)
    curves = co.viseme_curves(track, fast)
    centre = 225
    # The neighbouring vowels show through a short tongue-only consonant...
    assert 0.0 < curves.column("ou")[centre] and 0.0 < curves.column("aa")[centre]
    assert curves.column("kk")[centre] < 1.0
    # ...and more so when its dominance is lower.
    weak = co.CoarticulationOptions(frames_per_second=1000.0, visual_lead_seconds=0.0,
                                    dominance={**co.DEFAULT_DOMINANCE, "kk": 0.05})
    assert co.viseme_curves(track, weak).column("kk")[centre] < curves.column("kk")[centre] - 0.2
    # Anticipation: the next vowel starts to show before its sound.
    assert curves.column("aa")[240] > 0.05


def test_nine_set_curves(bilabial_utterance):
    curves = co.viseme_curves(bilabial_utterance, viseme_set="9")
    assert curves.visemes == visemes.VISEMES_9
    np.testing.assert_allclose(curves.weights.sum(axis=1), 1.0, atol=1e-9)
    assert curves.column("bilabial").max() == 1.0


def test_curves_are_deterministic_and_fast(bilabial_utterance):
    first = co.viseme_curves(bilabial_utterance)
    second = co.viseme_curves(bilabial_utterance)
    assert np.array_equal(first.weights, second.weights)
    # An hour of speech-like segments in well under a second (no per-frame loops).
    rng = np.random.default_rng(5)
    names = rng.choice(np.array(visemes.VISEMES_15), size=40_000)
    durations = rng.uniform(0.03, 0.15, size=40_000)
    import time
    started = time.perf_counter()
    curves = co.viseme_curves(make_track(list(names), durations))
    elapsed = time.perf_counter() - started
    assert curves.frame_count == co.frame_count_for(float(np.sum(durations)), 60.0)
    assert curves.frame_count > 60 * 3500
    np.testing.assert_allclose(curves.weights.sum(axis=1), 1.0, atol=1e-9)
    assert elapsed < 3.0


# ----------------------------------------------------------------------------- emotions


def test_envelope_attack_sustain_release():
    envelope = co.emotion_envelope(2.0, 100.0, attack_seconds=0.3, release_seconds=0.5, intensity=0.8)
    assert envelope.shape == (201,)
    assert envelope[0] == 0.0 and envelope[-1] == 0.0
    assert envelope.max() == pytest.approx(0.8)
    assert np.all(np.diff(envelope[:31]) >= 0) and np.all(np.diff(envelope[150:]) <= 0)
    np.testing.assert_allclose(envelope[30:150], 0.8)
    short = co.emotion_envelope(0.4, 100.0, attack_seconds=0.3, release_seconds=0.5)
    assert short[0] == 0.0 and short[-1] == 0.0 and 0.0 < short.max() <= 1.0


def test_emotion_targets_for_different_faces(shared_data):
    arkit = ["jawOpen", "mouthSmileLeft", "mouthSmileRight", "browInnerUp", "browDown_L", "browDown_R",
             "eyeWide_L", "eyeWide_R", "browOuterUp_L", "browOuterUp_R", "mouthFrown_L", "mouthFrown_R"]
    happy = co.emotion_curve("happy", arkit, 1.0)
    assert set(happy.targets) == {"mouthSmileLeft", "mouthSmileRight"}
    assert happy.weights.shape == (61, 2) and happy.weights.max() == pytest.approx(0.6)
    assert set(co.emotion_curve("surprised", arkit, 1.0).targets) == {
        "browInnerUp", "browOuterUp_L", "browOuterUp_R", "eyeWide_L", "eyeWide_R"}
    vrm = co.emotion_curve("sad", ["aa", "ih", "happy", "sad", "blink"], 1.0)
    assert vrm.targets == ("sad",) and vrm.weights.max() == pytest.approx(1.0)
    assert co.emotion_curve("happy", ["Joy", "A"], 1.0).targets == ("Joy",)

    data = (shared_data / "gltf" / "RobotExpressive.glb").read_bytes()
    document = json.loads(data[20: 20 + struct.unpack("<I", data[12:16])[0]])
    robot = [name for mesh in document["meshes"] for name in mesh.get("extras", {}).get("targetNames", [])]
    assert co.emotion_curve("angry", robot, 1.0).targets == ("Angry",)
    assert co.emotion_curve("happy", robot, 1.0).targets == ()


def test_unknown_emotion_is_a_usage_error():
    with pytest.raises(UsageError, match="'ecstatic'"):
        co.emotion_curve("ecstatic", ["happy"], 1.0)


# ----------------------------------------------------------------------------- utterances on faces


def _utterance(symbols, starts, total, phone_set="arpabet"):
    ends = np.append(np.asarray(starts[1:], dtype=float), total)
    samples = np.zeros(int(round(total * 16000)), dtype=np.int16)
    return tts.Utterance("Mama.", "test", "v", phone_set, tts.phones_from_arrays(symbols, starts, ends), 16000, samples)


def test_speech_curves_lead_the_audio_by_whole_preroll_frames():
    utterance = _utterance(["SIL", "M", "AA", "SIL"], [0.0, 0.1, 0.3, 0.6], 0.8)
    lead = co.CoarticulationOptions(frames_per_second=50.0, visual_lead_seconds=0.03)
    curves, preroll = co.speech_curves(utterance, lead)
    assert preroll == 2, "ceil(0.03 s x 50 fps)"
    assert curves.frame_count == co.frame_count_for(0.8 + 2 / 50, 50.0)
    plain, none = co.speech_curves(utterance, co.CoarticulationOptions(frames_per_second=50.0, visual_lead_seconds=0.0))
    assert none == 0 and plain.frame_count == co.frame_count_for(0.8, 50.0)
    _, zero = co.speech_curves(utterance, co.CoarticulationOptions(frames_per_second=50.0, visual_lead_seconds=0.0,
                                                                      audio_latency_seconds=0.1))
    assert zero == 0, "a negative offset has no pre-roll"


def test_target_weights_merge_faces_and_keep_other_channels():
    utterance = _utterance(["SIL", "M", "AA", "SIL"], [0.0, 0.1, 0.3, 0.6], 0.8)
    curves, _ = co.speech_curves(utterance, co.CoarticulationOptions(frames_per_second=50.0, visual_lead_seconds=0.0))
    empty = {viseme: () for viseme in visemes.VISEMES_15}
    head = visemes.FaceTargets("/Head", ("jawOpen", "mouthClose"),
                               {**empty, "PP": (("mouthClose", 1.0),), "aa": (("jawOpen", 0.8),)}, (), True, "arkit")
    teeth = visemes.FaceTargets("/Teeth", ("jawOpen",), {**empty, "aa": (("jawOpen", 1.0),)}, (), True, "arkit",
                                default_weights=(0.25,))
    kept = np.full((curves.frame_count, 2), 0.5)
    names, weights = co.target_weights(curves, [head, teeth], emotion=None, emotion_intensity=1.0,
                                       duration_seconds=0.8, leading_names=("blink", "jawOpen"), leading_weights=kept)
    assert names == ("blink", "jawOpen", "mouthClose")
    assert weights.shape == (curves.frame_count, 3)
    np.testing.assert_array_equal(weights[:, 0], 0.5)
    assert weights[:, 1].min() >= 0.25, "the teeth's resting weight"
    assert weights[:, 1].max() == pytest.approx(1.0), "the larger of the two faces' jawOpen"
    assert weights[:, 2].max() == pytest.approx(1.0), "the bilabial closes the lips"
    assert np.all((weights >= 0.0) & (weights <= 1.0))
