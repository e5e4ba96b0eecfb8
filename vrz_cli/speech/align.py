"""Forced alignment of a recording to its text, at phone level, with pocketsphinx.

``align(wav_path, text)`` returns an :class:`~vrz_cli.speech.tts.Utterance` holding
the recording's own audio (16-bit mono at its own sample rate) and ARPAbet
phones (``phone_set="arpabet"``, CMUdict symbols without stress, ``SIL`` for
silence), times in seconds from the first sample.

How it works (pocketsphinx 5.x, PyPI ``pocketsphinx``, which ships the
en-us acoustic model and CMUdict; nothing is downloaded):

1. The audio is resampled to the model's 16 kHz (band-limited, by FFT) and
   padded with 0.3 s of silence at both ends, so that the grammar's closing
   silence always has frames to match; times are shifted back afterwards.
2. A first pass decodes with a grammar that is exactly the text's words
   (``set_align_text``). Lattice rescoring (``bestpath``) is off and the beams
   are wide (1e-80): with pocketsphinx's defaults a tenth of eSpeak sentences
   lost their last words.
3. A second pass (``set_alignment``) runs a Viterbi alignment over the HMM
   states of those words and gives phone boundaries on a 10 ms grid.

Words missing from CMUdict get a pronunciation from eSpeak NG (its phonemes
mapped to ARPAbet through :mod:`vrz_cli.speech.visemes`) when eSpeak is installed.

**Mismatch checks** (:class:`~vrz_cli.errors.BadDataError`, naming the file):
the first pass must reach the end of the word sequence; and no more than
:data:`MAX_UNCOVERED_SPEECH_SECONDS` of loud audio (within 25 dB of the
recording's speech level) may be aligned to silence, which catches text that
covers only part of the recording.
"""

from __future__ import annotations

import logging
import os
import re
import threading
import unicodedata

import numpy as np

from vrz_cli.errors import BadDataError, ExternalToolError, UsageError
from vrz_cli.speech import visemes
from vrz_cli.speech.tts import Utterance, contiguous_timeline, phones_from_arrays, read_wav

logger = logging.getLogger(__name__)

INSTALL_COMMAND = "pip install pocketsphinx"
MODEL_SAMPLE_RATE = 16000
FRAME_SECONDS = 0.01
PADDING_SECONDS = 0.3
MAX_UNCOVERED_SPEECH_SECONDS = 0.25
LOUD_SPEECH_DB = -25.0
SILENCE_PHONE = "SIL"

_DECODER_LOCK = threading.Lock()
_DECODER = None


def _decoder():
    """The process-wide pocketsphinx decoder (building one takes about 0.5 s)."""
    global _DECODER
    if _DECODER is None:
        try:
            from pocketsphinx import Decoder
        except ImportError:
            raise ExternalToolError(f"pocketsphinx is not installed; install it with: {INSTALL_COMMAND}") from None
        _DECODER = Decoder(
            samprate=MODEL_SAMPLE_RATE,
            loglevel="FATAL",
            bestpath=False,
            beam=1e-80,
            pbeam=1e-80,
            wbeam=1e-60,
            # Dither keeps digital silence (TTS audio) out of log(0); a fixed seed keeps it reproducible.
            dither=True,
            seed=1,
        )
    return _DECODER


def resample_audio(samples: np.ndarray, source_rate: int, target_rate: int) -> np.ndarray:
    """Audio ``samples`` (1-D, any dtype) at ``source_rate`` resampled to ``target_rate`` (samples per second).

    Band-limited, by FFT over the whole signal at once: frequencies above the
    lower Nyquist limit are dropped. float64 out, in the input's amplitude units.
    """
    samples = np.asarray(samples, dtype=np.float64)
    if source_rate == target_rate or len(samples) == 0:
        return samples.copy()
    count = len(samples)
    target_count = max(1, int(round(count * target_rate / source_rate)))
    spectrum = np.fft.rfft(samples)
    kept = np.zeros(target_count // 2 + 1, dtype=np.complex128)
    shared = min(len(kept), len(spectrum))
    kept[:shared] = spectrum[:shared]
    return np.fft.irfft(kept, target_count) * (target_count / count)


def normalise_words(text: str) -> list[str]:
    """Lower-case ASCII words (letters, digits, apostrophes) as CMUdict spells them."""
    decomposed = unicodedata.normalize("NFKD", text.replace("\u2019", "'").replace("\u2018", "'"))
    ascii_text = "".join(character for character in decomposed if not unicodedata.combining(character)).lower()
    words = re.sub(r"[^a-z0-9']+", " ", ascii_text).split()
    return [word.strip("'") for word in words if word.strip("'")]


def _ensure_pronunciations(decoder, words: list[str], where) -> None:
    missing = sorted({word for word in words if decoder.lookup_word(word) is None})
    if not missing:
        return
    # eSpeak (ctypes) is loaded only for words the aligner's dictionary lacks.
    from vrz_cli.speech import espeak

    unknown = []
    for word in missing:
        try:
            mnemonics = espeak.text_to_phonemes(word)
        except ExternalToolError:
            mnemonics = []
        arpabet = [phone for phone in visemes.to_arpabet(mnemonics, "espeak") if phone not in ("SIL", "Q")]
        # Phones CMUdict's model does not have.
        arpabet = [{"DX": "D", "AX": "AH", "AXR": "ER", "EL": "L", "EM": "M", "EN": "N", "IX": "IH",
                    "UX": "UW", "HV": "HH", "NX": "N"}.get(phone, phone) for phone in arpabet]
        if arpabet:
            decoder.add_word(word, " ".join(arpabet), True)
            logger.debug("pronunciation of %r from eSpeak: %s", word, " ".join(arpabet))
        else:
            unknown.append(word)
    if unknown:
        raise UsageError(
            f"no pronunciation for {', '.join(repr(word) for word in unknown)} (not in CMUdict,"
            f" and eSpeak NG is not available: apt-get install espeak-ng libespeak-ng1)",
            where=where,
        )


def _decode(decoder, audio_bytes: bytes) -> None:
    decoder.start_utt()
    decoder.process_raw(audio_bytes, full_utt=True)
    decoder.end_utt()


def _uncovered_speech_seconds(samples16: np.ndarray, symbols, starts, ends) -> float:
    """Seconds of loud audio (10 ms frames) inside phones aligned as silence."""
    hop = int(MODEL_SAMPLE_RATE * FRAME_SECONDS)
    count = len(samples16) // hop
    if count == 0:
        return 0.0
    frames = samples16[: count * hop].reshape(count, hop)
    power = np.mean(frames * frames, axis=1)
    speech_level = np.percentile(power, 95.0)
    loud = power > speech_level * 10.0 ** (LOUD_SPEECH_DB / 10.0)
    frame_times = (np.arange(count) + 0.5) * FRAME_SECONDS
    silent_phone = np.array([symbol == SILENCE_PHONE for symbol in symbols], dtype=bool)
    phone_of_frame = np.clip(np.searchsorted(ends, frame_times, side="right"), 0, len(symbols) - 1)
    return float(np.count_nonzero(loud & silent_phone[phone_of_frame]) * FRAME_SECONDS)


def align(wav_path: str | os.PathLike, text: str) -> Utterance:
    """Force-align the recording ``wav_path`` to ``text``; phones in ARPAbet, seconds.

    Raises :class:`BadDataError` (with the file) for an unreadable WAV or for
    audio that does not match the text, :class:`UsageError` for empty text,
    :class:`ExternalToolError` when pocketsphinx is missing.
    """
    words = normalise_words(text if isinstance(text, str) else "")
    if not words:
        raise UsageError(f"nothing to align: the text has no words ({text!r})")
    samples, sample_rate = read_wav(wav_path)
    if len(samples) < sample_rate * 0.05:
        raise BadDataError(f"the recording is too short to align ({len(samples)!r} samples)", where=wav_path)
    duration = len(samples) / float(sample_rate)
    samples16 = resample_audio(samples, sample_rate, MODEL_SAMPLE_RATE)
    padding = np.zeros(int(PADDING_SECONDS * MODEL_SAMPLE_RATE))
    padded = np.clip(np.round(np.concatenate((padding, samples16, padding))), -32768, 32767).astype("<i2")
    audio_bytes = padded.tobytes()

    with _DECODER_LOCK:
        decoder = _decoder()
        _ensure_pronunciations(decoder, words, wav_path)
        try:
            decoder.set_align_text(" ".join(words))
        except RuntimeError as error:
            raise BadDataError(f"pocketsphinx cannot build an alignment grammar: {error}", where=wav_path) from None
        _decode(decoder, audio_bytes)
        hypothesis = decoder.hyp()
        recognised = hypothesis.hypstr.split() if hypothesis is not None else []
        if recognised != words:
            matched = 0
            for expected, got in zip(words, recognised):
                if expected != got:
                    break
                matched += 1
            raise BadDataError(
                f"the audio does not match the text: alignment reached only {matched!r} of {len(words)!r} words"
                f" (stopped before {words[matched] if matched < len(words) else words[-1]!r})",
                where=wav_path,
            )
        try:
            decoder.set_alignment()
        except RuntimeError as error:
            raise BadDataError(f"phone alignment failed: {error}", where=wav_path) from None
        _decode(decoder, audio_bytes)
        alignment = decoder.get_alignment()
        phone_entries = [(entry.name, entry.start) for entry in alignment.phones()] if alignment is not None else []
        decoder.activate_search()
    if not phone_entries:
        raise BadDataError("the audio does not match the text: no phone alignment", where=wav_path)

    symbols = [re.sub(r"[0-9]+$", "", name) for name, _ in phone_entries]
    starts = np.array([start for _, start in phone_entries], dtype=np.float64) * FRAME_SECONDS - PADDING_SECONDS
    symbols, starts, ends = contiguous_timeline(symbols, starts, duration, SILENCE_PHONE)
    # Merge neighbouring silences (the padding's, the grammar's optional ones).
    keep = np.ones(len(symbols), dtype=bool)
    for index in range(1, len(symbols)):
        if symbols[index] == SILENCE_PHONE and symbols[index - 1] == SILENCE_PHONE:
            keep[index] = False
    first_of_run = np.flatnonzero(keep)
    merged_ends = np.append(starts[first_of_run[1:]], duration)
    symbols = tuple(symbols[index] for index in first_of_run)
    starts = starts[first_of_run]
    ends = merged_ends

    uncovered = _uncovered_speech_seconds(samples16, symbols, starts, ends)
    if uncovered > MAX_UNCOVERED_SPEECH_SECONDS:
        raise BadDataError(
            f"the audio does not match the text: {uncovered:.2f} s of speech are aligned to silence"
            f" (the text may cover only part of the recording)",
            where=wav_path,
        )
    return Utterance(
        text=text,
        engine="pocketsphinx",
        voice="recording",
        phone_set="arpabet",
        phones=phones_from_arrays(symbols, starts, ends),
        sample_rate=sample_rate,
        samples=samples,
    )
