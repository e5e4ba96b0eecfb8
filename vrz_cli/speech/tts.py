"""Text-to-speech: common types, text chunking and the engine registry.

An :class:`Utterance` is speech audio plus its phone timeline. Times are
**seconds from the start of the audio** (the first sample is t = 0). Audio is
mono, 16-bit signed PCM (``int16``) at ``sample_rate`` samples per second.
Phones are contiguous and sorted: ``phones[0].start == 0``, each phone starts
where the previous one ends, and the last one ends at the audio's duration
(``len(samples) / sample_rate``) within one sample. Phone symbols belong to the
utterance's ``phone_set``: ``"espeak"`` (eSpeak NG mnemonics), ``"radio"`` and
``"mrpa"`` (Festival), ``"sampa"`` (MBROLA) or ``"arpabet"`` (CMUdict, as
pocketsphinx reports them); :mod:`vrz_cli.speech.visemes` maps each to visemes.

Engines are functions ``(text, voice) -> SynthesisChunk`` found by name in the
registry of :mod:`vrz_cli.speech.engines` (:func:`register_engine`,
:func:`available_engines`, :func:`engine_function`, re-exported here); the
built-in ``"espeak"`` (in process), ``"festival"`` (warm server) and
``"festival-batch"`` (one cold process per chunk) are imported on first use,
so ``import vrz_cli`` never loads a speech library. :func:`synthesize` splits
long text into sentence chunks, synthesises them one by one and joins audio and
phones with exact time offsets (whole samples).
"""

from __future__ import annotations

import functools
import io
import logging
import os
import re
import struct
import wave
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.io.inputs import open_regular_file
from vrz_cli.speech.engines import available_engines, engine_function, register_engine

__all__ = [
    "PHONE_SETS", "DEFAULT_MAX_CHUNK_CHARACTERS", "Phone", "SynthesisChunk", "Utterance", "phones_from_arrays",
    "wav_bytes_from_samples", "read_wav", "split_sentences", "register_engine", "available_engines",
    "engine_function", "synthesize", "join_chunks", "contiguous_timeline",
]

logger = logging.getLogger(__name__)

PHONE_SETS = ("espeak", "radio", "mrpa", "sampa", "arpabet")

# The longest chunk handed to an engine in one call. Sentences are grouped up to
# this length so that per-call overhead stays small for short sentences, and a
# single run-on "sentence" longer than this is split at word boundaries.
DEFAULT_MAX_CHUNK_CHARACTERS = 600

MAX_WAV_BYTES = 2 << 30
"""Largest WAV file read (2 GiB): about 3 h of 48 kHz stereo 16-bit audio."""

# A sentence ends at . ! ? ; : or an ellipsis (and CJK full stops), closing quotes or
# brackets included, before white space; or at a blank line.
_SENTENCE_END = re.compile(r"(?<=[.!?;:\u2026\u3002\uff01\uff1f])[\"'\u201d\u2019)\]]*\s+|\n\s*\n")


@dataclass(frozen=True)
class Phone:
    """One phone: ``symbol`` from ``start`` to ``end``, seconds from audio start."""

    symbol: str
    start: float
    end: float

    @property
    def duration(self) -> float:
        return self.end - self.start


@dataclass(frozen=True, eq=False)
class SynthesisChunk:
    """What an engine returns for one chunk of text.

    ``symbols`` (N) with ``starts``/``ends`` (N, seconds from the chunk's first
    sample, contiguous, last end = chunk duration), ``samples`` (int16 mono) at
    ``sample_rate``; ``voice`` and ``phone_set`` as actually used.
    """

    symbols: tuple[str, ...]
    starts: np.ndarray
    ends: np.ndarray
    samples: np.ndarray
    sample_rate: int
    voice: str
    phone_set: str


@dataclass(frozen=True, eq=False)
class Utterance:
    """Speech audio with its phone timeline (see the module docstring for units).

    ``samples`` is a 1-D ``int16`` array at ``sample_rate``; ``wav_bytes`` is the
    same audio as a RIFF/WAVE file (16-bit PCM mono), built on first access.
    """

    text: str
    engine: str
    voice: str
    phone_set: str
    phones: tuple[Phone, ...]
    sample_rate: int
    samples: np.ndarray

    def __post_init__(self) -> None:
        if self.phone_set not in PHONE_SETS:
            raise UsageError(f"unknown phone set {self.phone_set!r}; expected one of {', '.join(PHONE_SETS)}")
        samples = np.ascontiguousarray(self.samples, dtype=np.int16).reshape(-1)
        samples.setflags(write=False)
        object.__setattr__(self, "samples", samples)

    @property
    def duration(self) -> float:
        """Audio duration in seconds."""
        return len(self.samples) / float(self.sample_rate)

    @functools.cached_property
    def wav_bytes(self) -> bytes:
        return wav_bytes_from_samples(self.samples, self.sample_rate)

    def phone_arrays(self) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
        """``(symbols, starts, ends)``; times as float64 seconds."""
        symbols = tuple(phone.symbol for phone in self.phones)
        starts = np.fromiter((phone.start for phone in self.phones), dtype=np.float64, count=len(self.phones))
        ends = np.fromiter((phone.end for phone in self.phones), dtype=np.float64, count=len(self.phones))
        return symbols, starts, ends

    def write_wav(self, path: str | os.PathLike) -> None:
        """Write the audio as a 16-bit PCM mono WAV file."""
        with open(path, "wb") as stream:
            stream.write(self.wav_bytes)


def phones_from_arrays(symbols, starts, ends) -> tuple[Phone, ...]:
    """Phone tuple from parallel sequences (times in seconds)."""
    return tuple(Phone(str(symbol), float(start), float(end)) for symbol, start, end in zip(symbols, starts, ends))


# --------------------------------------------------------------------------- WAV


def wav_bytes_from_samples(samples: np.ndarray, sample_rate: int) -> bytes:
    """A RIFF/WAVE file (16-bit PCM, mono) holding ``samples``; deterministic."""
    buffer = io.BytesIO()
    with wave.open(buffer, "wb") as writer:
        writer.setnchannels(1)
        writer.setsampwidth(2)
        writer.setframerate(int(sample_rate))
        writer.writeframes(np.ascontiguousarray(samples, dtype="<i2").tobytes())
    return buffer.getvalue()


def read_wav(source: str | os.PathLike | bytes, where: str | os.PathLike | None = None) -> tuple[np.ndarray, int]:
    """Samples (int16, mono) and sample rate of a PCM WAV file or WAV bytes.

    Multi-channel audio is averaged to mono; 8-, 24- and 32-bit PCM are
    converted to 16 bits. Anything unreadable raises :class:`BadDataError`
    naming ``where`` (the path by default); so does a path that is not a
    regular file (FIFO, device) or is larger than :data:`MAX_WAV_BYTES`.
    """
    if isinstance(source, (bytes, bytearray)):
        stream = io.BytesIO(source)
        location = where if where is not None else "<wav bytes>"
    else:
        location = where if where is not None else source
        # A FIFO or device would block or stream forever: only a regular file is opened.
        stream = open_regular_file(source, what="audio file", max_bytes=MAX_WAV_BYTES, where=location)
    try:
        with stream, wave.open(stream, "rb") as reader:
            channels = reader.getnchannels()
            width = reader.getsampwidth()
            sample_rate = reader.getframerate()
            frame_count = reader.getnframes()
            raw = reader.readframes(frame_count)
    except (wave.Error, EOFError, struct.error, RuntimeError, ValueError, OverflowError, MemoryError) as error:
        # The wave module signals corrupt chunk headers with all of these.
        detail = str(error) or f"corrupt chunk structure, {type(error).__name__}"
        raise BadDataError(f"not a readable PCM WAV file ({detail})", where=location) from None
    if sample_rate <= 0 or channels <= 0:
        raise BadDataError(f"WAV header has sample rate {sample_rate!r} and {channels!r} channels", where=location)
    usable = len(raw) // (width * channels) * (width * channels)
    if usable < len(raw) or usable < frame_count * width * channels:
        logger.warning("%s: WAV data is truncated (%d of %d frames)", location, usable // (width * channels), frame_count)
    raw = raw[:usable]
    if width == 1:
        values = (np.frombuffer(raw, dtype=np.uint8).astype(np.int32) - 128) << 8
    elif width == 2:
        values = np.frombuffer(raw, dtype="<i2").astype(np.int32)
    elif width == 3:
        triples = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 3).astype(np.int32)
        values = (triples[:, 0] | (triples[:, 1] << 8) | (triples[:, 2] << 16))
        values = np.where(values >= 1 << 23, values - (1 << 24), values) >> 8
    elif width == 4:
        values = np.frombuffer(raw, dtype="<i4").astype(np.int64) >> 16
    else:
        raise BadDataError(f"unsupported WAV sample width {width!r} bytes", where=location)
    values = values.reshape(-1, channels)
    mono = values[:, 0] if channels == 1 else np.round(values.mean(axis=1))
    return np.clip(mono, -32768, 32767).astype(np.int16), int(sample_rate)


# --------------------------------------------------------------------------- text


def split_sentences(text: str, max_characters: int = DEFAULT_MAX_CHUNK_CHARACTERS) -> list[str]:
    """Split ``text`` into chunks of whole sentences, each at most ``max_characters``.

    Sentences end at ``. ! ? ; :`` (and their CJK forms) followed by white
    space, or at a blank line. Consecutive short sentences share a chunk; a
    sentence longer than ``max_characters`` is cut at white space (or, with no
    white space, hard). Joining the chunks with single spaces gives the
    original words in order.
    """
    if max_characters < 1:
        raise UsageError(f"max_characters must be at least 1, got {max_characters!r}")
    sentences = [piece.strip() for piece in _SENTENCE_END.split(text)]
    sentences = [piece for piece in sentences if piece]
    pieces: list[str] = []
    for sentence in sentences:
        sentence = re.sub(r"\s+", " ", sentence)
        while len(sentence) > max_characters:
            cut = sentence.rfind(" ", 0, max_characters + 1)
            if cut <= 0:
                cut = max_characters
            pieces.append(sentence[:cut].strip())
            sentence = sentence[cut:].strip()
        if sentence:
            pieces.append(sentence)
    chunks: list[str] = []
    current = ""
    for piece in pieces:
        if current and len(current) + 1 + len(piece) > max_characters:
            chunks.append(current)
            current = piece
        else:
            current = f"{current} {piece}" if current else piece
    if current:
        chunks.append(current)
    return chunks


# --------------------------------------------------------------------------- synthesis


def synthesize(
    text: str,
    engine: str = "espeak",
    voice: str | None = None,
    *,
    max_chunk_characters: int = DEFAULT_MAX_CHUNK_CHARACTERS,
) -> Utterance:
    """Speak ``text`` with ``engine``, a name in :func:`available_engines` (``"espeak"``, ``"festival"``,
    ``"festival-batch"`` or one added with :func:`register_engine`).

    ``voice`` is an engine voice name (None: the engine's default, US English).
    Text is chunked per sentence (see :func:`split_sentences`); each chunk's
    phones are shifted by the number of samples before it, so times stay
    exact to the sample. Empty text raises :class:`UsageError`; a missing
    engine raises :class:`~vrz_cli.errors.ExternalToolError` with the install
    command.
    """
    if not isinstance(text, str):
        raise UsageError(f"text must be a string, got {type(text).__name__!r}")
    if not text.strip():
        raise UsageError(f"nothing to say: the text is empty ({text!r})")
    synthesize_chunk = engine_function(engine)
    chunks = split_sentences(text, max_chunk_characters)
    results = [synthesize_chunk(chunk, voice) for chunk in chunks]
    return join_chunks(text, engine, results)


def join_chunks(text: str, engine: str, results: list[SynthesisChunk]) -> Utterance:
    """Concatenate chunk audio and phone timelines into one utterance."""
    if not results:
        raise UsageError(f"nothing to say: the text is empty ({text!r})")
    sample_rate = results[0].sample_rate
    for result in results[1:]:
        if result.sample_rate != sample_rate or result.phone_set != results[0].phone_set:
            raise BadDataError(
                f"engine {engine!r} changed format between chunks: {result.sample_rate!r} Hz {result.phone_set!r}"
                f" after {sample_rate!r} Hz {results[0].phone_set!r}"
            )
    lengths = np.array([len(result.samples) for result in results], dtype=np.int64)
    # Offsets in whole samples, so that joining never accumulates float error.
    offsets = np.concatenate(([0], np.cumsum(lengths)[:-1])) / float(sample_rate)
    symbols: list[str] = []
    for result in results:
        symbols.extend(result.symbols)
    starts = np.concatenate([result.starts + offset for result, offset in zip(results, offsets)])
    samples = np.concatenate([result.samples for result in results]).astype(np.int16)
    # Ends from the next start, so that the timeline stays exactly contiguous across chunks.
    ends = np.append(starts[1:], len(samples) / float(sample_rate))
    return Utterance(
        text=text,
        engine=engine,
        voice=results[0].voice,
        phone_set=results[0].phone_set,
        phones=phones_from_arrays(symbols, starts, ends),
        sample_rate=sample_rate,
        samples=samples,
    )


def contiguous_timeline(
    symbols: list[str] | tuple[str, ...],
    starts: np.ndarray,
    total_seconds: float,
    silence_symbol: str,
) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """Phones from onsets: each ends where the next starts, the last at ``total_seconds``.

    Onsets are clipped to ``[0, total_seconds]`` and made non-decreasing;
    phones of zero length are dropped; a ``silence_symbol`` phone fills any gap
    before the first onset.
    """
    starts = np.clip(np.asarray(starts, dtype=np.float64), 0.0, total_seconds)
    starts = np.maximum.accumulate(starts) if len(starts) else starts
    ends = np.append(starts[1:], total_seconds) if len(starts) else starts
    keep = ends > starts
    kept_symbols = [symbol for symbol, flag in zip(symbols, keep) if flag]
    starts, ends = starts[keep], ends[keep]
    if len(starts) == 0:
        return (silence_symbol,), np.array([0.0]), np.array([float(total_seconds)])
    if starts[0] > 0.0:
        kept_symbols.insert(0, silence_symbol)
        ends = np.concatenate(([starts[0]], ends))
        starts = np.concatenate(([0.0], starts))
    return tuple(kept_symbols), starts, ends
