"""Speech engines (eSpeak NG in process, Festival server and batch) and forced alignment.

These tests run the real engines: Debian ``espeak-ng libespeak-ng1 festival
festvox-kallpc16k`` and PyPI ``pocketsphinx`` must be installed.
"""

from __future__ import annotations

import difflib
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from vrz_cli.speech import align
from vrz_cli.speech import engines
from vrz_cli.speech import tts
from vrz_cli.speech import espeak as tts_espeak
from vrz_cli.speech import festival as tts_festival
from vrz_cli.speech import visemes
from vrz_cli.errors import BadDataError, ExternalToolError, UsageError

# Pangrams plus sentences for the sounds pangrams miss (affricates, r-coloured and
# reduced vowels, syllabic consonants, glottal stops, numbers).
PANGRAMS = (
    "The quick brown fox jumps over the lazy dog.",
    "Pack my box with five dozen liquor jugs.",
    "How vexingly quick daft zebras jump!",
    "Sphinx of black quartz, judge my vow.",
    "Bright vixens jump; dozy fowl quack.",
    "Waltz, bad nymph, for quick jigs vex.",
    "A mad boxer shot a quick, gloved jab to the jaw of his dizzy opponent.",
    "Treasure, pleasure, measure and leisure; the azure beige garage.",
    "Ahoy! Our boy enjoys the noise of toys. The cow found the house now.",
    "Where are you going? Your ear, their hair, sure, tour, cure, fire, hour.",
    "Thirty-three thousand thinkers, thumbs and bath. This, that, these, those.",
    "Uh-huh, hmm. Yes, yellow, button, little, bottle, kitten, rhythm, prism.",
    "The year 2024 cost 3.5 million dollars; call 555-0199 at 10:30 p.m.",
    "Which church judge chose cheap cheese? Bird, word, heard, nurse, her, fur.",
    "Cat, bat, hat. Car, far, start. Pot, hot, lot. Bought, caught, thought. Put, foot, book.",
)
SENTENCE = "We promptly judged antique ivory buckles for the next prize."


def assert_covering_timeline(utterance: tts.Utterance) -> None:
    symbols, starts, ends = utterance.phone_arrays()
    assert len(symbols) > 3
    assert starts[0] == 0.0
    assert np.all(ends > starts), "every phone has a positive duration"
    np.testing.assert_array_equal(starts[1:], ends[:-1])
    assert abs(ends[-1] - utterance.duration) <= 1.0 / utterance.sample_rate
    assert utterance.samples.dtype == np.int16 and utterance.samples.ndim == 1
    assert np.abs(utterance.samples.astype(np.int32)).max() > 1000, "there is audible speech"


def frame_power(samples: np.ndarray, sample_rate: int, start: float, end: float) -> float:
    segment = samples[int(round(start * sample_rate)): int(round(end * sample_rate))].astype(np.float64)
    return float(np.mean(segment * segment)) if len(segment) else 0.0


# ----------------------------------------------------------------------------- eSpeak


def test_espeak_phones_cover_the_audio():
    utterance = tts.synthesize(SENTENCE)
    assert utterance.engine == "espeak" and utterance.voice == "en-us" and utterance.phone_set == "espeak"
    assert utterance.sample_rate == 22050
    assert_covering_timeline(utterance)
    assert utterance.wav_bytes[:4] == b"RIFF"
    samples, rate = tts.read_wav(utterance.wav_bytes)
    assert rate == 22050 and np.array_equal(samples, utterance.samples)


def test_espeak_is_deterministic():
    first = tts.synthesize(SENTENCE)
    second = tts.synthesize(SENTENCE)
    assert first.wav_bytes == second.wav_bytes
    assert first.phones == second.phones


def test_espeak_twenty_words_are_fast():
    text = "We promptly judged antique ivory buckles for the next prize, and the job requires extra pluck and zeal."
    tts.synthesize(text)
    timings = []
    for _ in range(5):
        started = time.perf_counter()
        tts.synthesize(text)
        timings.append(time.perf_counter() - started)
    # About 20 ms on an idle core; generous for a shared CI machine.
    assert min(timings) < 0.1


def test_stop_correction_moves_stops_back_over_their_closure_silence():
    text = "Hello big top, a quick bat. Kate kept a cute pet, but Pat took it back."
    raw = tts_espeak.synthesize_chunk(text, correct_stops=False)
    corrected = tts_espeak.synthesize_chunk(text)
    assert raw.symbols == corrected.symbols
    assert np.array_equal(raw.samples, corrected.samples)
    stops = visemes.stop_mask(raw.symbols, "espeak")
    moved = corrected.starts < raw.starts
    # Only stops move, never later, and most unvoiced stops do.
    assert not np.any(moved & ~stops)
    assert np.all(corrected.starts <= raw.starts)
    unvoiced = np.array([symbol.rstrip("#2") in ("p", "t", "k", "tS") for symbol in raw.symbols])
    assert np.count_nonzero(moved & unvoiced) >= 0.8 * np.count_nonzero(unvoiced[1:])
    shift = raw.starts - corrected.starts
    # At least the minimum closure, unless the phone before would become too short.
    bounded = np.isclose(corrected.starts[1:], raw.starts[:-1] + tts_espeak.MIN_PREVIOUS_PHONE_SECONDS)
    assert np.all((shift[1:] >= tts_espeak.MIN_CLOSURE_SECONDS) | bounded | ~moved[1:])
    assert np.all(shift[moved] <= tts_espeak.MAX_CLOSURE_SECONDS + 1e-9)
    assert np.median(shift[moved]) > 0.025
    # The time the stops gained is silence in the audio; the phone before keeps its sound.
    samples, rate = corrected.samples, corrected.sample_rate
    loud = np.percentile(samples.astype(np.float64) ** 2, 99)
    for index in np.flatnonzero(moved):
        gained = frame_power(samples, rate, corrected.starts[index], raw.starts[index] - 0.002)
        assert gained < loud * 1e-4, (raw.symbols[index], gained / loud)
        before = frame_power(samples, rate, corrected.starts[index] - 0.01, corrected.starts[index])
        if raw.symbols[index - 1][0] not in "_":
            assert before > gained, raw.symbols[index]
    # Phones stay contiguous.
    np.testing.assert_array_equal(corrected.starts[1:], corrected.ends[:-1])


@settings(max_examples=40, deadline=None)
@given(
    closure=st.floats(0.012, 0.15),
    release_offset=st.floats(0.0, 0.0009),
    sample_rate=st.sampled_from([16000, 22050, 48000]),
)
def test_correct_stop_onsets_finds_the_silence(closure, release_offset, sample_rate):
    rng = np.random.default_rng(0)
    vowel_end = 0.3
    release = vowel_end + closure + release_offset
    total = release + 0.2
    samples = np.zeros(int(total * sample_rate), dtype=np.int16)
    vowel = slice(int(0.05 * sample_rate), int(vowel_end * sample_rate))
    samples[vowel] = (8000 * np.sin(np.arange(vowel.stop - vowel.start) * 0.05)).astype(np.int16)
    burst = slice(int(release * sample_rate), len(samples))
    samples[burst] = rng.integers(-6000, 6000, size=burst.stop - burst.start)
    starts = np.array([0.0, 0.05, release])
    corrected = tts_espeak.correct_stop_onsets(["_", "a", "t"], starts, samples, sample_rate,
                                               np.array([False, False, True]))
    assert corrected[0] == 0.0 and corrected[1] == 0.05
    expected = max(vowel_end, release - tts_espeak.MAX_CLOSURE_SECONDS)
    assert abs(corrected[2] - expected) <= 0.0015


def test_espeak_reads_utf8_text_in_its_own_languages():
    french = tts.synthesize("Le garçon a mangé une crème brûlée à Noël.", voice="fr")
    assert_covering_timeline(french)
    assert french.voice == "fr"
    english = tts.synthesize("Café naïve façade.")
    assert_covering_timeline(english)


def test_long_text_is_chunked_per_sentence_with_exact_offsets():
    sentences = [f"Sentence number {index} is about a {word} in the park." for index, word in
                 enumerate(["dog", "cat", "bird", "boat", "map", "pie"] * 4)]
    text = " ".join(sentences)
    chunks = tts.split_sentences(text, 120)
    assert len(chunks) > 5
    joined = tts.synthesize(text, max_chunk_characters=120)
    assert_covering_timeline(joined)
    pieces = [tts_espeak.synthesize_chunk(chunk) for chunk in chunks]
    assert np.array_equal(joined.samples, np.concatenate([piece.samples for piece in pieces]))
    offset = 0
    symbols, starts, _ = joined.phone_arrays()
    index = 0
    for piece in pieces:
        count = len(piece.symbols)
        assert symbols[index:index + count] == piece.symbols
        np.testing.assert_allclose(starts[index:index + count], piece.starts + offset / piece.sample_rate,
                                   atol=1e-9)
        index += count
        offset += len(piece.samples)


@settings(max_examples=60, deadline=None)
@given(
    words=st.lists(st.text(alphabet="abcdefghij", min_size=1, max_size=12), min_size=1, max_size=80),
    stops=st.lists(st.sampled_from(["", ".", "!", "?", ";", ","]), min_size=80, max_size=80),
    limit=st.integers(14, 200),
)
def test_split_sentences_keeps_every_word_and_the_limit(words, stops, limit):
    # Words (at most 13 characters with their punctuation) fit the limit, so none is cut.
    text = " ".join(word + stop for word, stop in zip(words, stops))
    chunks = tts.split_sentences(text, limit)
    assert " ".join(chunks).split() == text.split()
    assert all(0 < len(chunk) <= limit for chunk in chunks)


@pytest.mark.slow
def test_ten_thousand_words_are_spoken_not_refused():
    words = ("the quick brown fox jumps over the lazy dog and then it runs home . " * 700).split()
    text = " ".join(words)
    assert len(text.split()) >= 10_000
    utterance = tts.synthesize(text)
    assert_covering_timeline(utterance)
    assert utterance.duration > 2000.0


# ----------------------------------------------------------------------------- Festival


@pytest.fixture(scope="module")
def festival_server():
    with tts_festival.FestivalServer() as server:
        yield server


def socket_table(pid: int) -> list[tuple[str, str, str]]:
    """(local, remote, state) hex fields of every TCP socket the process holds."""
    inodes = set()
    for name in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{name}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    rows = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            if fields[9] in inodes:
                rows.append((fields[1], fields[2], fields[3]))
    return rows


def test_festival_server_is_loopback_only_and_stops_cleanly():
    server = tts_festival.FestivalServer()
    server.start()
    try:
        assert server.running
        assert server.listen_address[0] == "127.0.0.1"
        utterance = tts.join_chunks("Hello there.", "festival", [server.synthesize_chunk("Hello there.")])
        assert_covering_timeline(utterance)
        rows = socket_table(server.pid)
        assert len(rows) == 2, rows
        loopback = "0100007F"
        for local, remote, state in rows:
            assert local.split(":")[0] == loopback and remote.split(":")[0] == loopback
            assert state != "0A", "nothing listens"
        pid = server.pid
    finally:
        status = server.stop()
    assert status == 0
    assert not server.running
    assert not os.path.exists(f"/proc/{pid}") or "zombie" in Path(f"/proc/{pid}/status").read_text()


def test_festival_phones_cover_the_audio(festival_server):
    chunk = festival_server.synthesize_chunk(SENTENCE)
    utterance = tts.join_chunks(SENTENCE, "festival", [chunk])
    assert utterance.phone_set == "radio" and utterance.sample_rate == 16000
    assert utterance.voice == "kal_diphone"
    assert_covering_timeline(utterance)
    assert utterance.phones[0].symbol == "pau" and utterance.phones[-1].symbol == "pau"


def test_festival_engine_and_batch_agree():
    warm = tts.synthesize(SENTENCE, engine="festival")
    cold = tts.synthesize(SENTENCE, engine="festival-batch")
    assert_covering_timeline(warm)
    assert_covering_timeline(cold)
    assert [phone.symbol for phone in warm.phones] == [phone.symbol for phone in cold.phones]
    np.testing.assert_allclose([phone.end for phone in warm.phones], [phone.end for phone in cold.phones],
                               atol=1e-6)
    assert warm.wav_bytes == cold.wav_bytes


def test_warm_server_requests_are_faster_than_cold_batch(festival_server):
    festival_server.synthesize_chunk("Warm up.")
    warm, cold = [], []
    for _ in range(3):
        started = time.perf_counter()
        festival_server.synthesize_chunk(SENTENCE)
        warm.append(time.perf_counter() - started)
    for _ in range(2):
        started = time.perf_counter()
        tts_festival.synthesize_chunk_batch(SENTENCE)
        cold.append(time.perf_counter() - started)
    assert np.median(warm) < 0.5 * np.median(cold), (warm, cold)


def test_festival_transliterates_accents_and_refuses_other_scripts(festival_server):
    assert tts_festival.festival_text("Café naïve, Straße — 5 €") == "Cafe naive, Strasse  -  5  euros "
    accented = festival_server.synthesize_chunk("Café")
    plain = festival_server.synthesize_chunk("Cafe")
    assert accented.symbols == plain.symbols
    with pytest.raises(UsageError, match="日本"):
        tts.synthesize("Hello 日本", engine="festival")
    quoted = festival_server.synthesize_chunk('He said "no" \\ twice.')
    assert len(quoted.symbols) > 5


def test_festival_wordless_chunks_become_a_pause(festival_server):
    chunk = festival_server.synthesize_chunk("...")
    assert chunk.symbols == ("pau",) and chunk.sample_rate == 16000
    assert chunk.ends[-1] == pytest.approx(tts_festival.WORDLESS_PAUSE_SECONDS)
    assert not chunk.samples.any()
    # The server survived and still speaks.
    assert len(festival_server.synthesize_chunk("Still here.").symbols) > 5


def test_festival_unknown_voice_is_a_usage_error(festival_server):
    with pytest.raises(UsageError, match="'no_such_voice'"):
        festival_server.synthesize_chunk("Hello.", voice="no_such_voice")
    with pytest.raises(UsageError, match="voice names"):
        festival_server.synthesize_chunk("Hello.", voice="kal) (quit")


# ----------------------------------------------------------------------------- errors and registry


@pytest.mark.parametrize("engine", ["espeak", "festival", "festival-batch"])
@pytest.mark.parametrize("text", ["", "   \n\t "])
def test_empty_text_is_a_usage_error(engine, text):
    with pytest.raises(UsageError, match="empty"):
        tts.synthesize(text, engine=engine)


def test_missing_espeak_library_names_the_install_command():
    with pytest.raises(ExternalToolError, match="apt-get install espeak-ng libespeak-ng1") as raised:
        tts_espeak.synthesize_chunk("Hello.", library="libespeak-ng-missing.so.9")
    assert raised.value.exit_code == 1
    with pytest.raises(ExternalToolError, match="apt-get install espeak-ng libespeak-ng1"):
        tts_espeak.synthesize_chunk("Hello.", library="libm.so.6")


def test_missing_festival_names_the_install_command():
    with pytest.raises(ExternalToolError, match="apt-get install festival festvox-kallpc16k"):
        tts_festival.FestivalServer("festival-missing-binary").start()
    with pytest.raises(ExternalToolError, match="apt-get install festival festvox-kallpc16k"):
        tts_festival.synthesize_chunk_batch("Hello.", executable="festival-missing-binary")
    with pytest.raises(ExternalToolError, match="apt-get install festival festvox-kallpc16k"):
        tts_festival.FestivalServer("/bin/false").start()


def tone_engine(text: str, voice: str | None) -> tts.SynthesisChunk:
    """A test engine: one 0.1 s tone per word (ARPAbet ``M AA``), silence around them, 16 kHz."""
    rate = 16000
    words = text.split()
    symbols, starts = ["SIL"], [0.0]
    for index in range(len(words)):
        symbols += ["M", "AA"]
        starts += [0.05 + 0.1 * index, 0.08 + 0.1 * index]
    total = 0.1 + 0.1 * len(words)
    symbols.append("SIL")
    starts.append(total - 0.05)
    time = np.arange(int(round(total * rate))) / rate
    samples = (8000 * np.sin(2 * np.pi * 220 * time)).astype(np.int16)
    starts = np.array(starts)
    ends = np.append(starts[1:], len(samples) / rate)
    return tts.SynthesisChunk(tuple(symbols), starts, ends, samples, rate, voice or "tone", "arpabet")


@pytest.fixture
def registry(monkeypatch):
    """The engine registry, restored after the test."""
    monkeypatch.setattr(engines, "_ENGINES", dict(engines._ENGINES))
    return engines


def test_a_registered_engine_speaks_through_the_library(registry):
    assert {"espeak", "festival", "festival-batch"} <= set(tts.available_engines())
    registry.register_engine("tone", tone_engine)
    assert "tone" in tts.available_engines() and tts.engine_function("tone") is tone_engine
    utterance = tts.synthesize("Ma ma. Ma ma ma.", engine="tone", max_chunk_characters=6)
    assert utterance.engine == "tone" and utterance.voice == "tone" and utterance.phone_set == "arpabet"
    assert_covering_timeline(utterance)
    assert [phone.symbol for phone in utterance.phones].count("AA") == 5
    # A "module:function" target is imported on first use, like the built-in engines.
    registry.register_engine("tone-by-name", f"{__name__}:tone_engine")
    assert tts.engine_function("tone-by-name") is tone_engine


def test_engine_registration_is_checked(registry):
    with pytest.raises(UsageError, match="'Tone'"):
        registry.register_engine("Tone", tone_engine)
    with pytest.raises(UsageError, match="package.module:function"):
        registry.register_engine("tone", "no-colon")
    with pytest.raises(UsageError, match="function"):
        registry.register_engine("tone", 42)
    assert "tone" not in registry.available_engines()


def test_importing_the_registry_loads_no_engine():
    """Listing engines imports neither eSpeak's ctypes binding nor Festival's module (so no server starts)."""
    code = ("import sys, vrz_cli.speech.tts as t; t.available_engines(); t.engine_function;"
            " print(' '.join(m for m in ('vrz_cli.speech.espeak', 'vrz_cli.speech.festival') if m in sys.modules))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == ""
    # The registry alone (as the command line imports it) does not even load numpy.
    bare = "import sys, vrz_cli.speech.engines as e; e.available_engines(); print('numpy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", bare], capture_output=True, text=True, check=True).stdout.strip() == "False"


def test_unknown_engine_and_voice():
    with pytest.raises(UsageError, match="'klatt'"):
        tts.synthesize("Hello.", engine="klatt")
    with pytest.raises(UsageError, match="'xx-nowhere'"):
        tts.synthesize("Hello.", voice="xx-nowhere")
    assert set(tts.available_engines()) >= {"espeak", "festival", "festival-batch"}


def test_corrupt_wav_is_bad_data_naming_the_file(tmp_path):
    path = tmp_path / "broken.wav"
    path.write_bytes(b"RIFF\x10\x00\x00\x00WAVEjunk\xff\xff\xff\xff")
    with pytest.raises(BadDataError) as raised:
        tts.read_wav(path)
    assert str(path) in str(raised.value)
    path.write_bytes(b"not a wave file at all")
    with pytest.raises(BadDataError, match="broken.wav"):
        align.align(path, "hello")


# ----------------------------------------------------------------------------- alignment


@pytest.fixture(scope="module")
def espeak_recording(tmp_path_factory):
    utterance = tts.synthesize(SENTENCE)
    path = tmp_path_factory.mktemp("align") / "sentence.wav"
    utterance.write_wav(path)
    return utterance, path


def first_visemes(utterance: tts.Utterance) -> list[str]:
    return [visemes.phone_class(phone.symbol, utterance.phone_set).visemes[0] for phone in utterance.phones]


def test_alignment_onsets_match_espeak_within_20_ms(espeak_recording):
    """Phones are matched by order: both sequences map to their first 15-set viseme, the
    longest common subsequence (difflib's matching blocks) pairs them, silences are left out."""
    reference, path = espeak_recording
    aligned = align.align(path, SENTENCE)
    assert aligned.phone_set == "arpabet" and aligned.engine == "pocketsphinx"
    assert np.array_equal(aligned.samples, reference.samples) and aligned.sample_rate == reference.sample_rate
    assert_covering_timeline(aligned)
    expected, got = first_visemes(reference), first_visemes(aligned)
    matcher = difflib.SequenceMatcher(a=expected, b=got, autojunk=False)
    errors = []
    for block in matcher.get_matching_blocks():
        for step in range(block.size):
            i, j = block.a + step, block.b + step
            if expected[i] != "sil":
                errors.append(aligned.phones[j].start - reference.phones[i].start)
    speech_phones = sum(1 for name in expected if name != "sil")
    assert len(errors) >= 0.8 * speech_phones
    assert np.median(np.abs(errors)) <= 0.020


def test_alignment_rejects_text_that_does_not_match(espeak_recording):
    _, path = espeak_recording
    with pytest.raises(BadDataError, match="does not match the text") as raised:
        align.align(path, "The quick brown fox jumps over the lazy dog.")
    assert str(path) in str(raised.value)
    with pytest.raises(BadDataError, match="aligned to silence"):
        align.align(path, "We promptly judged")
    with pytest.raises(UsageError):
        align.align(path, " ... ")
