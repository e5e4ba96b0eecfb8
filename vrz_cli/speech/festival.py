"""Festival (Debian ``festival`` + a voice such as ``festvox-kallpc16k``).

Two modes, both returning the wave and the ``Segment`` relation (phone names
and end times, seconds) in one round trip:

* **Server mode** (:class:`FestivalServer`, the ``"festival"`` engine): one
  warm Festival process answers Scheme requests over loopback TCP. Stock
  ``festival --server`` cannot be used for this: it always binds its port on
  every interface (``INADDR_ANY``, 0.0.0.0) and only filters clients by
  ``server_access_list`` afterwards. vrz instead listens itself on
  ``127.0.0.1`` on a free port, starts ``festival --batch`` with a small Scheme
  loop that connects back to that port (one connection to write replies, one
  to read requests), checks a random token on both, and closes the listening
  socket: from then on nothing listens at all, and the two connections exist
  only on the loopback interface. Closing them ends the process.
* **Batch mode** (:func:`synthesize_chunk_batch`, the ``"festival-batch"``
  engine): a cold ``festival --batch`` per chunk, like ``text2wave``.

Phones come in the voice's phone set: ``radio`` for the US voices (kal, slt),
``mrpa`` for the British ones. Each phone starts where the previous one ends;
the first starts at 0.

**Duration.** Festival's wave runs on past the last segment end: with the kal
voice by 20-30 ms (330-480 samples at 16 kHz), the tail of the final
pause-pause diphone. vrz keeps every sample and stretches the last phone (a
pause) to the end of the wave; should a wave ever be shorter than the segment
times, it is padded with zeros up to the last end. Either way the last phone
ends exactly at the WAV duration.

**Text.** Festival's English front end reads ASCII. Accented Latin letters
lose their accents (``café`` -> ``cafe``), a few letters and symbols are
spelled out (``ß`` -> ``ss``, ``€`` -> ``euros``); any other non-ASCII
character raises :class:`~vrz_cli.errors.UsageError` naming it. Festival
crashes on text without a word (``...``), so such a chunk becomes a 0.3 s
pause without asking it.
"""

from __future__ import annotations

import atexit
import logging
import os
import re
import secrets
import shutil
import socket
import subprocess
import tempfile
import threading
import time
import unicodedata

import numpy as np

from vrz_cli.errors import ExternalToolError, UsageError
from vrz_cli.speech.tts import SynthesisChunk, read_wav

logger = logging.getLogger(__name__)

DEFAULT_EXECUTABLE = "festival"
INSTALL_COMMAND = "apt-get install festival festvox-kallpc16k"
START_TIMEOUT_SECONDS = 20.0
# Per request: a fixed allowance plus time proportional to the text length.
REQUEST_TIMEOUT_SECONDS = 30.0
REQUEST_SECONDS_PER_CHARACTER = 0.05
STOP_TIMEOUT_SECONDS = 5.0
# Festival dies on text without a single word ("...", "-"); such chunks become this pause.
WORDLESS_PAUSE_SECONDS = 0.3

_PHONE_SETS = {"radio": "radio", "mrpa": "mrpa"}

_TRANSLITERATIONS = {
    "ß": "ss", "æ": "ae", "Æ": "AE", "ø": "o", "Ø": "O", "œ": "oe", "Œ": "OE", "ł": "l", "Ł": "L",
    "đ": "d", "Đ": "D", "þ": "th", "Þ": "Th", "ð": "dh", "Ð": "Dh", "ı": "i", "ĸ": "k",
    "\u201c": '"', "\u201d": '"', "\u201e": '"', "\u00ab": '"', "\u00bb": '"',
    "\u2018": "'", "\u2019": "'", "\u201a": "'", "\u2032": "'", "\u2033": '"',
    "\u2013": "-", "\u2014": " - ", "\u2212": "-", "\u2026": "...", "\u00a0": " ", "\u2009": " ", "\u202f": " ",
    "€": " euros ", "£": " pounds ", "¥": " yen ", "¢": " cents ", "°": " degrees ", "×": " times ",
    "÷": " divided by ", "±": " plus or minus ", "%": " percent ", "&": " and ", "©": " copyright ",
    "®": " registered ", "™": " trademark ", "§": " section ", "¶": " paragraph ", "·": " ",
    "¿": "", "¡": "",
}

# The Scheme side. Replies: "VRZ-OK <phone set> <sample rate> <voice>", one "<end> <name>" line per
# segment, then "VRZ-END"; or "VRZ-ERROR" when the request failed (details on stderr).
_SCHEME_DEFINITIONS = (
    """(define (vrz_reply utt out)
  (format out "VRZ-OK %s %d %s\\n"
          (car (cdr (car (PhoneSet.description '(name)))))
          (cadr (assoc 'sample_rate (wave.info (utt.wave utt))))
          current-voice)
  (mapcar
   (lambda (seg) (format out "%f %s\\n" (item.feat seg "end") (item.name seg)))
   (utt.relation.items utt 'Segment))
  (format out "VRZ-END\\n")
  (fflush out))""",
    """(define (vrz_synth text wavepath voice out)
  (if voice (eval (list (intern (string-append "voice_" voice)))))
  (let ((utt (utt.synth (eval (list 'Utterance 'Text text)))))
    (utt.save.wave utt wavepath 'riff)
    (vrz_reply utt out)))""",
    """(define (vrz_voices out)
  (format out "VRZ-VOICES %s" current-voice)
  (mapcar (lambda (v) (format out " %s" v)) (voice.list))
  (format out "\\n")
  (fflush out))""",
    """(define (vrz_serve port token)
  (set! vrz_out (fopen (list "tcp" "127.0.0.1" port "") "w"))
  (format vrz_out "VRZ-READY %s\\n" token)
  (fflush vrz_out)
  (set! vrz_in (fopen (list "tcp" "127.0.0.1" port "") "r"))
  (let ((request (readfp vrz_in)))
    (while (not (equal? request (eof-val)))
      (unwind-protect
        (eval request)
        (begin (format vrz_out "VRZ-ERROR\\n") (fflush vrz_out)))
      (set! request (readfp vrz_in)))))""",
)


def festival_text(text: str) -> str:
    """``text`` as Festival's English front end can read it (see the module docstring)."""
    mapped = "".join(_TRANSLITERATIONS.get(character, character) for character in text)
    decomposed = unicodedata.normalize("NFKD", mapped)
    stripped = "".join(character for character in decomposed if not unicodedata.combining(character))
    stripped = re.sub(r"[\t\r\n\f\v]+", " ", stripped)
    unsupported = sorted({character for character in stripped if ord(character) > 126 or ord(character) < 32})
    if unsupported:
        raise UsageError(
            f"Festival's English voices cannot read the characters {''.join(unsupported)!r}"
            f" (code points {', '.join(f'U+{ord(c):04X}' for c in unsupported)}); use the 'espeak' engine"
            f" with a voice for that language"
        )
    return stripped


def _has_words(text: str) -> bool:
    return re.search(r"[A-Za-z0-9]", text) is not None


def _silence_like(reference: SynthesisChunk, seconds: float = WORDLESS_PAUSE_SECONDS) -> SynthesisChunk:
    """A pause in the format (rate, phone set, voice) of ``reference``."""
    length = int(round(seconds * reference.sample_rate))
    silence = "pau" if reference.phone_set == "radio" else "#"
    return SynthesisChunk(
        symbols=(silence,),
        starts=np.array([0.0]),
        ends=np.array([length / float(reference.sample_rate)]),
        samples=np.zeros(length, dtype=np.int16),
        sample_rate=reference.sample_rate,
        voice=reference.voice,
        phone_set=reference.phone_set,
    )


def _scheme_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _check_voice(voice: str | None) -> None:
    if voice is not None and not re.fullmatch(r"[A-Za-z0-9_]+", voice):
        raise UsageError(f"Festival voice names are letters, digits and '_', got {voice!r}")


def _parse_reply(lines: list[str], where: str) -> tuple[str, int, str, list[str], np.ndarray]:
    header = lines[0].split()
    if len(header) != 4 or header[0] != "VRZ-OK":
        raise ExternalToolError(f"unexpected reply from Festival: {lines[0]!r}", where=where)
    phone_set_name, sample_rate, voice = header[1], int(header[2]), header[3]
    symbols: list[str] = []
    ends: list[float] = []
    for line in lines[1:]:
        end_text, _, name = line.partition(" ")
        symbols.append(name)
        ends.append(float(end_text))
    phone_set = _PHONE_SETS.get(phone_set_name)
    if phone_set is None:
        raise ExternalToolError(
            f"Festival voice uses phone set {phone_set_name!r}; vrz maps only {', '.join(_PHONE_SETS)}", where=where
        )
    return phone_set, sample_rate, voice, symbols, np.asarray(ends, dtype=np.float64)


def _chunk_from_reply(lines: list[str], wav_path: str, where: str) -> SynthesisChunk:
    phone_set, sample_rate, voice, symbols, ends = _parse_reply(lines, where)
    samples, wav_rate = read_wav(wav_path)
    if wav_rate != sample_rate:
        raise ExternalToolError(f"Festival wave is {wav_rate!r} Hz but the voice reports {sample_rate!r} Hz", where=where)
    if len(ends) == 0:
        ends = np.array([len(samples) / float(sample_rate)])
        symbols = ["pau"]
    ends = np.maximum.accumulate(ends)
    # Keep the whole wave; pad only if it ends before the segments (see the module docstring).
    segment_length = int(round(ends[-1] * sample_rate))
    if len(samples) < segment_length:
        samples = np.concatenate((samples, np.zeros(segment_length - len(samples), dtype=np.int16)))
    total_seconds = len(samples) / float(sample_rate)
    ends[-1] = total_seconds
    ends = np.minimum(ends, total_seconds)
    starts = np.concatenate(([0.0], ends[:-1]))
    keep = ends > starts
    symbols = [symbol for symbol, flag in zip(symbols, keep) if flag]
    return SynthesisChunk(
        symbols=tuple(symbols),
        starts=starts[keep],
        ends=ends[keep],
        samples=samples,
        sample_rate=sample_rate,
        voice=voice,
        phone_set=phone_set,
    )


class FestivalServer:
    """A warm Festival process reached over loopback only (see the module docstring).

    Use as a context manager, or call :meth:`start` and :meth:`stop`.
    Requests are serialised. ``executable`` is the Festival binary to run
    (a missing one raises :class:`ExternalToolError` with the install command).
    """

    def __init__(self, executable: str = DEFAULT_EXECUTABLE, *, start_timeout: float = START_TIMEOUT_SECONDS):
        self.executable = executable
        self.start_timeout = float(start_timeout)
        self._process: subprocess.Popen | None = None
        self._request_socket: socket.socket | None = None
        self._reply_socket: socket.socket | None = None
        self._reply_stream = None
        self._directory: str | None = None
        self._stderr = None
        self._lock = threading.Lock()
        self._counter = 0
        self.listen_address: tuple[str, int] | None = None
        self.default_voice: str | None = None
        self.voices: tuple[str, ...] = ()
        self.started_seconds: float | None = None

    # -- lifecycle

    @property
    def running(self) -> bool:
        return self._process is not None and self._process.poll() is None

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process is not None else None

    @property
    def returncode(self) -> int | None:
        return self._process.returncode if self._process is not None else None

    def __enter__(self) -> "FestivalServer":
        self.start()
        return self

    def __exit__(self, *exc_info) -> None:
        self.stop()

    def start(self) -> "FestivalServer":
        """Start Festival and connect to it; returns self. A no-op when running."""
        with self._lock:
            if self.running:
                return self
            self._close_all()
            started = time.perf_counter()
            self._directory = tempfile.mkdtemp(prefix="vrz-festival-")
            self._stderr = open(os.path.join(self._directory, "stderr.txt"), "w+b")
            token = secrets.token_hex(16)
            listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
            try:
                listener.bind(("127.0.0.1", 0))
                listener.listen(2)
                listener.settimeout(self.start_timeout)
                self.listen_address = listener.getsockname()
                command = [
                    self.executable, "--batch", *_SCHEME_DEFINITIONS,
                    f"(vrz_serve {self.listen_address[1]} {_scheme_string(token)})",
                ]
                try:
                    self._process = subprocess.Popen(
                        command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self._stderr,
                        cwd=self._directory,
                    )
                except FileNotFoundError:
                    raise ExternalToolError(
                        f"Festival executable {self.executable!r} not found; install it with: {INSTALL_COMMAND}"
                    ) from None
                except PermissionError:
                    raise ExternalToolError(
                        f"Festival executable {self.executable!r} is not executable; install it with: {INSTALL_COMMAND}"
                    ) from None
                self._reply_socket = self._accept(listener)
                self._reply_stream = self._reply_socket.makefile("rb")
                ready = self._read_line(self.start_timeout)
                if ready != f"VRZ-READY {token}":
                    raise ExternalToolError(f"Festival did not complete the handshake (sent {ready!r})")
                self._request_socket = self._accept(listener)
            except BaseException:
                listener.close()
                self._close_all()
                raise
            listener.close()
            try:
                # Proves that the request connection reaches the same process.
                self._send("(vrz_voices vrz_out)")
                reply = self._read_line(self.start_timeout).split()
                if not reply or reply[0] != "VRZ-VOICES":
                    raise ExternalToolError(f"Festival answered {' '.join(reply)!r} to a voice query")
                self.default_voice = reply[1] if len(reply) > 1 else None
                self.voices = tuple(reply[2:])
                if not self.voices:
                    raise ExternalToolError(f"Festival has no voice installed; install one with: {INSTALL_COMMAND}")
            except BaseException:
                self._close_all()
                raise
            self.started_seconds = time.perf_counter() - started
            logger.debug("Festival server pid %s ready in %.3f s", self.pid, self.started_seconds)
            return self

    def _accept(self, listener: socket.socket) -> socket.socket:
        deadline = time.monotonic() + self.start_timeout
        while True:
            listener.settimeout(0.1)
            try:
                connection, peer = listener.accept()
            except socket.timeout:
                if self._process.poll() is not None:
                    raise ExternalToolError(
                        f"Festival exited with status {self._process.returncode!r} before connecting:"
                        f" {self._stderr_tail()}; install it with: {INSTALL_COMMAND}"
                    ) from None
                if time.monotonic() > deadline:
                    raise ExternalToolError(f"Festival did not connect within {self.start_timeout:.0f} s") from None
                continue
            if peer[0] != "127.0.0.1":  # pragma: no cover - the listener is loopback only
                connection.close()
                continue
            connection.settimeout(None)
            return connection

    def stop(self) -> int | None:
        """End the process (closing its connections lets it exit by itself); returns its status."""
        with self._lock:
            return self._close_all()

    def _close_all(self) -> int | None:
        for stream in (self._reply_stream,):
            if stream is not None:
                stream.close()
        for connection in (self._request_socket, self._reply_socket):
            if connection is not None:
                try:
                    connection.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
                connection.close()
        self._reply_stream = self._request_socket = self._reply_socket = None
        status = None
        process, self._process = self._process, None
        if process is not None:
            try:
                status = process.wait(timeout=STOP_TIMEOUT_SECONDS)
            except subprocess.TimeoutExpired:
                process.terminate()
                try:
                    status = process.wait(timeout=STOP_TIMEOUT_SECONDS)
                except subprocess.TimeoutExpired:
                    process.kill()
                    status = process.wait()
        if self._stderr is not None:
            self._stderr.close()
            self._stderr = None
        if self._directory is not None:
            shutil.rmtree(self._directory, ignore_errors=True)
            self._directory = None
        return status

    # -- protocol

    def _send(self, expression: str) -> None:
        self._request_socket.sendall(expression.encode("ascii") + b"\n")

    def _read_line(self, timeout: float) -> str:
        self._reply_socket.settimeout(timeout)
        try:
            raw = self._reply_stream.readline()
        except (socket.timeout, TimeoutError):
            raise ExternalToolError(f"Festival did not answer within {timeout:.0f} s") from None
        if not raw:
            raise ExternalToolError(f"Festival closed the connection: {self._stderr_tail()}")
        return raw.decode("ascii", "replace").rstrip("\r\n")

    def _stderr_tail(self) -> str:
        if self._stderr is None:
            return "(no output)"
        self._stderr.flush()
        self._stderr.seek(0)
        text = self._stderr.read().decode("utf-8", "replace").strip()
        self._stderr.seek(0, os.SEEK_END)
        return text[-400:] if text else "(no output)"

    def synthesize_chunk(self, text: str, voice: str | None = None) -> SynthesisChunk:
        """Speak one chunk (ASCII after :func:`festival_text`); phones in the voice's phone set."""
        _check_voice(voice)
        prepared = festival_text(text)
        self.start()
        if voice is not None and voice not in self.voices:
            raise UsageError(f"Festival has no voice {voice!r}; installed: {', '.join(self.voices)}")
        if not _has_words(prepared):
            return _silence_like(self.synthesize_chunk("a", voice))
        with self._lock:
            if not self.running:
                raise ExternalToolError(f"Festival server is not running: {self._stderr_tail()}")
            self._counter += 1
            wav_path = os.path.join(self._directory, f"chunk{self._counter}.wav")
            voice_argument = _scheme_string(voice) if voice is not None else "nil"
            self._send(f"(vrz_synth {_scheme_string(prepared)} {_scheme_string(wav_path)} {voice_argument} vrz_out)")
            timeout = REQUEST_TIMEOUT_SECONDS + REQUEST_SECONDS_PER_CHARACTER * len(prepared)
            lines = [self._read_line(timeout)]
            if lines[0] == "VRZ-ERROR":
                raise ExternalToolError(f"Festival failed on {text[:60]!r}: {self._stderr_tail()}")
            while lines[-1] != "VRZ-END":
                lines.append(self._read_line(timeout))
            try:
                return _chunk_from_reply(lines[:-1], wav_path, "festival server")
            finally:
                if os.path.exists(wav_path):
                    os.unlink(wav_path)


_WARM_SERVER: FestivalServer | None = None
_WARM_LOCK = threading.Lock()


def warm_server(executable: str = DEFAULT_EXECUTABLE) -> FestivalServer:
    """The process-wide warm :class:`FestivalServer`, started on first use, stopped at exit."""
    global _WARM_SERVER
    with _WARM_LOCK:
        if _WARM_SERVER is None or _WARM_SERVER.executable != executable:
            if _WARM_SERVER is not None:
                _WARM_SERVER.stop()
            _WARM_SERVER = FestivalServer(executable)
        server = _WARM_SERVER
    return server.start()


def shutdown_warm_server() -> None:
    """Stop the warm server if one is running."""
    global _WARM_SERVER
    with _WARM_LOCK:
        server, _WARM_SERVER = _WARM_SERVER, None
    if server is not None:
        server.stop()


atexit.register(shutdown_warm_server)


def synthesize_chunk(text: str, voice: str | None = None, *, executable: str = DEFAULT_EXECUTABLE) -> SynthesisChunk:
    """The ``"festival"`` engine: one chunk through the warm server."""
    return warm_server(executable).synthesize_chunk(text, voice)


def synthesize_chunk_batch(
    text: str, voice: str | None = None, *, executable: str = DEFAULT_EXECUTABLE
) -> SynthesisChunk:
    """The ``"festival-batch"`` engine: one cold ``festival --batch`` run for one chunk."""
    _check_voice(voice)
    prepared = festival_text(text)
    if not _has_words(prepared):
        return _silence_like(synthesize_chunk_batch("a", voice, executable=executable))
    directory = tempfile.mkdtemp(prefix="vrz-festival-")
    try:
        wav_path = os.path.join(directory, "chunk.wav")
        voice_argument = _scheme_string(voice) if voice is not None else "nil"
        command = [
            executable, "--batch", *_SCHEME_DEFINITIONS,
            "(set! vrz_out t)",
            f"(vrz_synth {_scheme_string(prepared)} {_scheme_string(wav_path)} {voice_argument} t)",
        ]
        timeout = REQUEST_TIMEOUT_SECONDS + REQUEST_SECONDS_PER_CHARACTER * len(prepared)
        try:
            completed = subprocess.run(
                command, stdin=subprocess.DEVNULL, capture_output=True, timeout=timeout, cwd=directory
            )
        except FileNotFoundError:
            raise ExternalToolError(
                f"Festival executable {executable!r} not found; install it with: {INSTALL_COMMAND}"
            ) from None
        except PermissionError:
            raise ExternalToolError(
                f"Festival executable {executable!r} is not executable; install it with: {INSTALL_COMMAND}"
            ) from None
        except subprocess.TimeoutExpired:
            raise ExternalToolError(f"festival --batch did not finish within {timeout:.0f} s") from None
        lines = completed.stdout.decode("ascii", "replace").splitlines()
        stderr = completed.stderr.decode("utf-8", "replace").strip()[-400:]
        if "VRZ-END" not in lines or not any(line.startswith("VRZ-OK") for line in lines):
            if voice is not None and "unbound variable" in stderr and "voice_" in stderr:
                raise UsageError(f"Festival has no voice {voice!r}: {stderr}")
            raise ExternalToolError(
                f"festival --batch failed (status {completed.returncode!r}): {stderr or '(no output)'}"
            )
        first = next(index for index, line in enumerate(lines) if line.startswith("VRZ-OK"))
        last = lines.index("VRZ-END", first)
        return _chunk_from_reply(lines[first:last], wav_path, "festival --batch")
    finally:
        shutil.rmtree(directory, ignore_errors=True)
