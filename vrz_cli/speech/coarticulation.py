"""Coarticulation: viseme segments to per-frame viseme weights (Cohen–Massaro).

Each viseme segment ``s`` (times in seconds, see :mod:`vrz_cli.speech.visemes`) has a
dominance function

    D_s(t) = α_s · exp(−θ_s · τ_s(t)^c)

and the weight of viseme ``v`` at time ``t`` is the dominance-weighted blend
of the segments' one-hot targets,

    F_v(t) = Σ_{s : viseme(s) = v} D_s(t) / Σ_s D_s(t),

so every frame's weights lie in [0, 1] and sum to 1. ``τ_s(t)`` is the
distance from ``t`` to the segment's *core*: its centre, widened for long
segments to ``[centre − h, centre + h]`` with ``h = max(0, duration/2 −
ramp)``. For segments shorter than ``2 · ramp`` (most phones) this is the
original model's distance to the centre; long vowels and pauses hold their
target in the middle instead of fading out (a deviation from Cohen and Massaro
1993 that keeps a one-second pause at rest).

**Hard rules.** Bilabials (``PP``) and labiodentals (``FF``) must be seen:
frames in the central ``full_weight_fraction`` of such a segment, and at least
the frame nearest its centre, get weight 1 for that viseme (0 for the others).

**Time.** Curves are sampled at ``frames_per_second`` (default 60); frame
``f`` is at ``f / frames_per_second`` seconds of *audio time*, from frame 0 to
the last frame at or before the audio's end. The visual track leads the audio
by :attr:`CoarticulationOptions.offset_seconds`: the visual lead (0–40 ms)
plus the video latency, minus the audio latency and the sound's travel time
to the listener (``distance / 343 m/s``). A viseme whose sound starts at audio
time ``T`` is shown from ``T − offset``; :func:`speech_curves` adds the
pre-roll frames that let the first sound's mouth shape lead it.

**Blend-shape weights.** :func:`target_weights` turns viseme curves (and an
emotion's envelope) into per-frame weights of the blend shapes of one or more
faces, through each face's viseme mapping (:class:`~vrz_cli.speech.visemes.FaceTargets`).
"""

from __future__ import annotations

import logging
import math
import re
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.speech.visemes import (
    VISEME_15_TO_9, VISEMES_9, VISEMES_15, FaceTargets, VisemeTrack, target_curves, utterance_viseme_track, viseme_track,
)

logger = logging.getLogger(__name__)

SPEED_OF_SOUND_M_PER_S = 343.0
MAX_VISUAL_LEAD_SECONDS = 0.040
# ITU-R BT.1359: sync errors become detectable at 45 ms audio lead, 125 ms audio lag.
DETECTABLE_AUDIO_LEAD_SECONDS = 0.045
DETECTABLE_AUDIO_LAG_SECONDS = 0.125

# α per viseme: visible closures dominate their neighbours, tongue-only
# consonants (kk, nn, DD) take their shape from the neighbouring vowels.
DEFAULT_DOMINANCE = MappingProxyType({
    "sil": 0.8, "PP": 3.0, "FF": 2.5, "TH": 1.5, "DD": 0.7, "kk": 0.5, "CH": 1.5, "SS": 1.2,
    "nn": 0.6, "RR": 1.0, "aa": 1.0, "E": 1.0, "ih": 1.0, "oh": 1.0, "ou": 1.2,
})
# θ per viseme overrides (1/s); unspecified visemes use ``rate_per_second``. Vowels
# spread their shape further (slower decay) than consonants, closures are quick.
DEFAULT_RATES = MappingProxyType({"PP": 100.0, "FF": 100.0, "aa": 40.0, "E": 40.0, "ih": 40.0, "oh": 40.0, "ou": 40.0})


@dataclass(frozen=True)
class CoarticulationOptions:
    """Every parameter of :func:`viseme_curves`; times in seconds, rates in 1/s.

    ``dominance`` maps 15-set visemes to α (> 0); ``rates`` maps visemes to θ
    overriding ``rate_per_second``; ``shape_exponent`` is c. Latencies are
    non-negative seconds, ``listener_distance_m`` metres.
    """

    frames_per_second: float = 60.0
    rate_per_second: float = 80.0
    shape_exponent: float = 1.0
    ramp_seconds: float = 0.06
    dominance: Mapping[str, float] = field(default_factory=lambda: DEFAULT_DOMINANCE)
    rates: Mapping[str, float] = field(default_factory=lambda: DEFAULT_RATES)
    full_weight_visemes: tuple[str, ...] = ("FF", "PP")
    full_weight_fraction: float = 0.5
    visual_lead_seconds: float = 0.02
    audio_latency_seconds: float = 0.0
    video_latency_seconds: float = 0.0
    listener_distance_m: float = 0.0
    speed_of_sound_m_per_s: float = SPEED_OF_SOUND_M_PER_S
    relative_cutoff: float = 1e-6

    def __post_init__(self) -> None:
        positive = {
            "frames_per_second": self.frames_per_second,
            "rate_per_second": self.rate_per_second,
            "shape_exponent": self.shape_exponent,
            "speed_of_sound_m_per_s": self.speed_of_sound_m_per_s,
            "relative_cutoff": self.relative_cutoff,
        }
        for name, value in positive.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise UsageError(f"{name} must be a positive number, got {value!r}")
        non_negative = {
            "ramp_seconds": self.ramp_seconds,
            "audio_latency_seconds": self.audio_latency_seconds,
            "video_latency_seconds": self.video_latency_seconds,
            "listener_distance_m": self.listener_distance_m,
        }
        for name, value in non_negative.items():
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise UsageError(f"{name} must be a non-negative number, got {value!r}")
        if not (0.0 <= self.visual_lead_seconds <= MAX_VISUAL_LEAD_SECONDS):
            raise UsageError(
                f"visual_lead_seconds must be between 0 and {MAX_VISUAL_LEAD_SECONDS}, got {self.visual_lead_seconds!r}"
            )
        if not (0.0 < self.full_weight_fraction <= 1.0):
            raise UsageError(f"full_weight_fraction must be in (0, 1], got {self.full_weight_fraction!r}")
        for mapping_name in ("dominance", "rates"):
            for viseme, value in getattr(self, mapping_name).items():
                if viseme not in VISEMES_15:
                    raise UsageError(f"{mapping_name} has unknown viseme {viseme!r}")
                if not (math.isfinite(value) and value > 0):
                    raise UsageError(f"{mapping_name}[{viseme!r}] must be positive, got {value!r}")
        for viseme in self.full_weight_visemes:
            if viseme not in VISEMES_15:
                raise UsageError(f"full_weight_visemes has unknown viseme {viseme!r}")

    @property
    def offset_seconds(self) -> float:
        """How much earlier than its sound a viseme is shown (negative: later)."""
        travel = self.listener_distance_m / self.speed_of_sound_m_per_s
        return self.visual_lead_seconds + self.video_latency_seconds - self.audio_latency_seconds - travel


@dataclass(frozen=True, eq=False)
class VisemeCurves:
    """Per-frame viseme weights: ``weights[f, v]`` for ``visemes[v]`` at frame ``f``.

    Frame ``f`` is at ``f / frames_per_second`` seconds of audio time;
    ``offset_seconds`` is the visual lead that was applied.
    """

    visemes: tuple[str, ...]
    frames_per_second: float
    weights: np.ndarray
    offset_seconds: float

    @property
    def frame_count(self) -> int:
        return int(self.weights.shape[0])

    @property
    def times(self) -> np.ndarray:
        """Audio time of each frame, seconds."""
        return np.arange(self.frame_count) / self.frames_per_second

    def column(self, viseme: str) -> np.ndarray:
        return self.weights[:, self.visemes.index(viseme)]


def frame_count_for(duration_seconds: float, frames_per_second: float) -> int:
    """Frames from t = 0 to the last frame at or before ``duration_seconds``."""
    return int(math.floor(duration_seconds * frames_per_second + 1e-9)) + 1


def viseme_curves(source, options: CoarticulationOptions | None = None, *, duration_seconds: float | None = None,
                  viseme_set: str = "15") -> VisemeCurves:
    """Per-frame weights for a :class:`~vrz_cli.speech.tts.Utterance` or a 15-set :class:`VisemeTrack`.

    ``duration_seconds`` defaults to the utterance's audio duration (or the
    track's last end). ``viseme_set="9"`` sums the 15-set columns into the
    nine classes after the hard rules.
    """
    options = options or CoarticulationOptions()
    if isinstance(source, VisemeTrack):
        track = source
        if track.viseme_set != "15":
            raise UsageError(f"viseme_curves needs a 15-set track, got set {track.viseme_set!r}")
        duration = float(track.ends[-1]) if duration_seconds is None and len(track.ends) else duration_seconds
    else:
        symbols, starts, ends = source.phone_arrays()
        track = viseme_track(symbols, starts, ends, source.phone_set, "15")
        duration = source.duration if duration_seconds is None else duration_seconds
    if duration is None or not math.isfinite(duration) or duration < 0:
        raise UsageError(f"duration_seconds must be a non-negative number, got {duration!r}")
    if viseme_set not in ("15", "9"):
        raise UsageError(f"unknown viseme set {viseme_set!r}; expected '15' or '9'")
    offset = options.offset_seconds
    if -offset > DETECTABLE_AUDIO_LEAD_SECONDS or offset > DETECTABLE_AUDIO_LAG_SECONDS:
        logger.warning("audio-visual offset %.0f ms is beyond the ITU-R BT.1359 detectability limits", offset * 1000)
    weights = _blend(track, duration, options)
    visemes = VISEMES_15
    if viseme_set == "9":
        aggregate = np.zeros((len(VISEMES_15), len(VISEMES_9)))
        for row, viseme in enumerate(VISEMES_15):
            aggregate[row, VISEMES_9.index(VISEME_15_TO_9[viseme])] = 1.0
        weights = weights @ aggregate
        visemes = VISEMES_9
    return VisemeCurves(visemes, float(options.frames_per_second), weights, offset)


def _blend(track: VisemeTrack, duration: float, options: CoarticulationOptions) -> np.ndarray:
    fps = float(options.frames_per_second)
    frame_total = frame_count_for(duration, fps)
    viseme_count = len(VISEMES_15)
    weights = np.zeros((frame_total, viseme_count))
    if len(track.visemes) == 0:
        weights[:, 0] = 1.0
        return weights
    column = {viseme: index for index, viseme in enumerate(VISEMES_15)}
    viseme_index = np.array([column[viseme] for viseme in track.visemes], dtype=np.int64)
    alpha_by_viseme = np.array([options.dominance.get(viseme, 1.0) for viseme in VISEMES_15])
    theta_by_viseme = np.array([options.rates.get(viseme, options.rate_per_second) for viseme in VISEMES_15])
    alpha = alpha_by_viseme[viseme_index]
    theta = theta_by_viseme[viseme_index]
    exponent = float(options.shape_exponent)

    starts = np.asarray(track.starts, dtype=np.float64) - options.offset_seconds
    ends = np.asarray(track.ends, dtype=np.float64) - options.offset_seconds
    centres = 0.5 * (starts + ends)
    half_core = np.maximum(0.0, 0.5 * (ends - starts) - options.ramp_seconds)
    # Beyond ``reach`` a segment's dominance is below relative_cutoff of the weakest α.
    log_ratio = np.log(alpha / (alpha_by_viseme.min() * options.relative_cutoff))
    reach = half_core + (log_ratio / theta) ** (1.0 / exponent)
    first = np.clip(np.ceil((centres - reach) * fps), 0, frame_total).astype(np.int64)
    last = np.clip(np.floor((centres + reach) * fps), -1, frame_total - 1).astype(np.int64)
    counts = np.maximum(0, last - first + 1)

    segment_of_pair = np.repeat(np.arange(len(counts)), counts)
    pair_offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    frame_of_pair = first[segment_of_pair] + pair_offsets
    times = frame_of_pair / fps
    tau = np.maximum(0.0, np.abs(times - centres[segment_of_pair]) - half_core[segment_of_pair])
    dominance = alpha[segment_of_pair] * np.exp(-theta[segment_of_pair] * tau ** exponent)

    numerator = np.bincount(
        frame_of_pair * viseme_count + viseme_index[segment_of_pair], weights=dominance,
        minlength=frame_total * viseme_count,
    ).reshape(frame_total, viseme_count)
    denominator = numerator.sum(axis=1)
    covered = denominator > 0.0
    weights[covered] = numerator[covered] / denominator[covered, None]
    # Frames out of every segment's reach: far from speech, hence at rest.
    weights[~covered, column["sil"]] = 1.0

    # Hard rules, FF before PP so that a bilabial wins a frame both want.
    for viseme in sorted(options.full_weight_visemes, key=lambda name: name == "PP"):
        chosen = np.flatnonzero(viseme_index == column[viseme])
        if len(chosen) == 0:
            continue
        half_hold = 0.5 * options.full_weight_fraction * (ends[chosen] - starts[chosen])
        hold_first = np.ceil((centres[chosen] - half_hold) * fps).astype(np.int64)
        hold_last = np.floor((centres[chosen] + half_hold) * fps).astype(np.int64)
        nearest = np.round(centres[chosen] * fps).astype(np.int64)
        hold_first = np.minimum(hold_first, nearest)
        hold_last = np.maximum(hold_last, nearest)
        hold_first = np.clip(hold_first, 0, frame_total)
        hold_last = np.clip(hold_last, -1, frame_total - 1)
        hold_counts = np.maximum(0, hold_last - hold_first + 1)
        held = np.repeat(hold_first, hold_counts) + (
            np.arange(hold_counts.sum()) - np.repeat(np.cumsum(hold_counts) - hold_counts, hold_counts)
        )
        weights[held] = 0.0
        weights[held, column[viseme]] = 1.0
    return weights


# --------------------------------------------------------------------------- emotions

EMOTIONS = ("happy", "sad", "angry", "surprised", "relaxed")

# Preset expression names that show the emotion on their own (VRM 1.0 / 0.x, generic rigs).
_EMOTION_PRESETS = MappingProxyType({
    "happy": ("happy", "joy", "smile"),
    "sad": ("sad", "sorrow"),
    "angry": ("angry", "anger"),
    "surprised": ("surprised", "surprise"),
    "relaxed": ("relaxed", "fun"),
})

# ARKit-style recipes: (canonical shape, weight).
_EMOTION_ARKIT = MappingProxyType({
    "happy": (("mouthSmile_L", 0.6), ("mouthSmile_R", 0.6), ("cheekSquint_L", 0.4), ("cheekSquint_R", 0.4),
              ("eyeSquint_L", 0.2), ("eyeSquint_R", 0.2)),
    "sad": (("mouthFrown_L", 0.6), ("mouthFrown_R", 0.6), ("browInnerUp", 0.7), ("eyeSquint_L", 0.1),
            ("eyeSquint_R", 0.1)),
    "angry": (("browDown_L", 0.8), ("browDown_R", 0.8), ("noseSneer_L", 0.4), ("noseSneer_R", 0.4),
              ("mouthPress_L", 0.2), ("mouthPress_R", 0.2)),
    "surprised": (("browInnerUp", 0.7), ("browOuterUp_L", 0.7), ("browOuterUp_R", 0.7), ("eyeWide_L", 0.6),
                  ("eyeWide_R", 0.6)),
    "relaxed": (("mouthSmile_L", 0.25), ("mouthSmile_R", 0.25), ("eyeSquint_L", 0.1), ("eyeSquint_R", 0.1)),
})

# Rocketbox-style faces (Microsoft Rocketbox avatars).
_EMOTION_ROCKETBOX = MappingProxyType({
    "happy": (("RsmileClose", 0.6), ("LsmileClose", 0.6), ("Rsquint", 0.2), ("Lsquint", 0.2)),
    "sad": (("RmouthSad", 0.6), ("LmouthSad", 0.6), ("Rsad", 0.6), ("Lsad", 0.6)),
    "angry": (("RbrowDown", 0.8), ("LbrowDown", 0.8), ("Rdisgust", 0.3), ("Ldisgust", 0.3)),
    "surprised": (("RbrowUp", 0.8), ("LbrowUp", 0.8), ("ReyeOpen", 0.5), ("LeyeOpen", 0.5)),
    "relaxed": (("RsmileClose", 0.25), ("LsmileClose", 0.25)),
})


@dataclass(frozen=True, eq=False)
class EmotionCurve:
    """An emotion's target weights over time: ``weights[f, k]`` for ``targets[k]``.

    ``envelope`` (frames,) is the attack/sustain/release curve in [0, 1]
    scaled by the intensity; ``weights = envelope[:, None] * target_weights``.
    Frames are at ``f / frames_per_second`` seconds.
    """

    emotion: str
    targets: tuple[str, ...]
    target_weights: np.ndarray
    frames_per_second: float
    envelope: np.ndarray
    weights: np.ndarray


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def emotion_envelope(
    duration_seconds: float,
    frames_per_second: float = 60.0,
    *,
    attack_seconds: float = 0.3,
    release_seconds: float = 0.4,
    intensity: float = 1.0,
) -> np.ndarray:
    """Attack (0 → intensity), sustain, release (→ 0 at the end); smoothstep ramps.

    When attack + release exceed the duration both are shortened in proportion.
    """
    for name, value in (("duration_seconds", duration_seconds), ("attack_seconds", attack_seconds),
                        ("release_seconds", release_seconds)):
        if not (math.isfinite(value) and value >= 0):
            raise UsageError(f"{name} must be a non-negative number, got {value!r}")
    if not (math.isfinite(frames_per_second) and frames_per_second > 0):
        raise UsageError(f"frames_per_second must be positive, got {frames_per_second!r}")
    if not (0.0 <= intensity <= 1.0):
        raise UsageError(f"intensity must be in [0, 1], got {intensity!r}")
    ramps = attack_seconds + release_seconds
    if ramps > duration_seconds and ramps > 0:
        scale = duration_seconds / ramps
        attack_seconds *= scale
        release_seconds *= scale
    times = np.arange(frame_count_for(duration_seconds, frames_per_second)) / frames_per_second
    rise = _smoothstep(times / attack_seconds) if attack_seconds > 0 else np.ones_like(times)
    fall = _smoothstep((duration_seconds - times) / release_seconds) if release_seconds > 0 else np.ones_like(times)
    return intensity * np.minimum(rise, fall)


def _normal_key(name: str) -> str:
    leaf = re.split(r"[.:|/]", name)[-1]
    leaf = re.sub(r"_h$", "", leaf)
    return re.sub(r"[^0-9a-z]", "", leaf.lower())


def _resolve_emotion_targets(emotion: str, target_names) -> list[tuple[str, float]]:
    keys: dict[str, str] = {}
    for name in target_names:
        keys.setdefault(_normal_key(name), name)
    for preset in _EMOTION_PRESETS[emotion]:
        for prefix in ("", "fclall", "vrm"):
            if prefix + preset in keys:
                return [(keys[prefix + preset], 1.0)]
    for recipes in (_EMOTION_ARKIT, _EMOTION_ROCKETBOX):
        found: dict[str, float] = {}
        for canonical, weight in recipes[emotion]:
            match = re.fullmatch(r"(.+)_([LR])", canonical)
            spellings = [canonical]
            if match:
                spellings = [match.group(1) + match.group(2), match.group(1) + ("Left" if match.group(2) == "L" else "Right")]
            for spelling in spellings:
                key = _normal_key(spelling)
                if key in keys:
                    found[keys[key]] = max(found.get(keys[key], 0.0), weight)
                    break
        if found:
            return sorted(found.items())
    return []


def emotion_curve(
    emotion: str,
    target_names,
    duration_seconds: float,
    *,
    frames_per_second: float = 60.0,
    intensity: float = 1.0,
    attack_seconds: float = 0.3,
    release_seconds: float = 0.4,
) -> EmotionCurve:
    """Weights showing ``emotion`` over an utterance of ``duration_seconds``.

    ``emotion`` is one of :data:`EMOTIONS`. Targets are chosen from
    ``target_names`` in this order: a preset expression of that name (VRM
    ``happy``/``joy``, ``sad``/``sorrow``, ``angry``, ``surprised``,
    ``relaxed``/``fun``, also ``Angry`` … on generic rigs), then an ARKit-style
    recipe (smiles, frowns, brows, eye widening), then a Rocketbox recipe. With
    none of them the curve has no targets (and a warning is logged).
    """
    if emotion not in EMOTIONS:
        raise UsageError(f"unknown emotion {emotion!r}; expected one of {', '.join(EMOTIONS)}")
    resolved = _resolve_emotion_targets(emotion, [str(name) for name in target_names])
    if not resolved:
        logger.warning("no morph target shows %r among %d targets", emotion, len(list(target_names)))
    envelope = emotion_envelope(
        duration_seconds, frames_per_second,
        attack_seconds=attack_seconds, release_seconds=release_seconds, intensity=intensity,
    )
    targets = tuple(name for name, _ in resolved)
    target_weights = np.array([weight for _, weight in resolved], dtype=np.float64)
    weights = envelope[:, None] * target_weights[None, :]
    return EmotionCurve(emotion, targets, target_weights, float(frames_per_second), envelope, weights)



# --------------------------------------------------------------------------- utterances and faces


def speech_curves(utterance, coarticulation: CoarticulationOptions) -> tuple[VisemeCurves, int]:
    """Viseme curves of ``utterance`` with a pre-roll for the visual lead: ``(curves, preroll_frames)``.

    A viseme heard at audio time ``T`` is shown from ``T − offset``, so with a
    positive offset the first sound's mouth shape starts before the audio
    does. The curves therefore begin ``preroll_frames = ceil(offset · fps)``
    frames before the audio (a silence; none for a negative offset); frame
    ``f`` is at audio time ``(f − preroll_frames) / fps`` seconds and the
    last frame is the last one at or before the audio's end.
    """
    fps = float(coarticulation.frames_per_second)
    preroll_frames = max(0, int(math.ceil(coarticulation.offset_seconds * fps - 1e-9)))
    track = utterance_viseme_track(utterance)
    if preroll_frames == 0:
        return viseme_curves(track, coarticulation, duration_seconds=utterance.duration), 0
    preroll = preroll_frames / fps
    shifted = VisemeTrack(
        ("sil",) + tuple(track.visemes),
        np.concatenate(([0.0], np.asarray(track.starts) + preroll)),
        np.concatenate(([preroll], np.asarray(track.ends) + preroll)),
        np.concatenate(([-1], np.asarray(track.phone_index))),
        track.viseme_set,
    )
    return viseme_curves(shifted, coarticulation, duration_seconds=utterance.duration + preroll), preroll_frames


def target_weights(curves: VisemeCurves, faces: list[FaceTargets], *, emotion: str | None, emotion_intensity: float,
                   duration_seconds: float, leading_names=(), leading_weights=None) -> tuple[tuple[str, ...], np.ndarray]:
    """Per-frame weights of every blend shape of ``faces``: ``(names, (frames, len(names)))``.

    ``names`` are ``leading_names`` (channels an animation already has), then
    each face's blend shapes not yet listed. A name shared by several faces
    gets the largest of their weights; ``emotion`` (shown at
    ``emotion_intensity`` over ``duration_seconds``) adds its expression
    targets on top, and everything is clipped to [0, 1]. Leading channels
    that are no blend shape of ``faces`` keep ``leading_weights`` (frames,
    len(leading_names)), or 0. A face's channels start from its default
    weights (glTF imports record them), so shapes the speech does not drive
    keep their resting value. Frames are those of ``curves``.
    """
    leading = list(dict.fromkeys(str(name) for name in leading_names))
    names = list(leading)
    for face in faces:
        names.extend(name for name in face.blend_shapes if name not in names)
    names = list(dict.fromkeys(names))
    column = {name: index for index, name in enumerate(names)}
    weights = np.zeros((curves.frame_count, len(names)))
    if leading_weights is not None:
        owned = {name for face in faces for name in face.blend_shapes}
        kept = [index for index, name in enumerate(leading) if name not in owned]
        weights[:, kept] = np.asarray(leading_weights, dtype=np.float64)[:, kept]
    for face in faces:
        columns = np.array([column[name] for name in face.blend_shapes], dtype=np.int64)
        face_weights = target_curves(curves.weights, face.mapping, face.blend_shapes)
        if len(face.default_weights) == len(face.blend_shapes):
            face_weights = np.maximum(face_weights, np.asarray(face.default_weights, dtype=np.float64))
        weights[:, columns] = np.maximum(weights[:, columns], face_weights)
    if emotion is not None:
        shown = np.zeros_like(weights)
        for face in faces:
            expression = emotion_curve(emotion, face.blend_shapes, duration_seconds,
                                       frames_per_second=curves.frames_per_second, intensity=emotion_intensity)
            if len(expression.targets) == 0:
                continue
            columns = np.array([column[name] for name in expression.targets], dtype=np.int64)
            frames = min(expression.weights.shape[0], weights.shape[0])
            shown[:frames, columns] = np.maximum(shown[:frames, columns], expression.weights[:frames])
        weights = weights + shown
    return tuple(names), np.clip(weights, 0.0, 1.0)
