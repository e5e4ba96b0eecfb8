"""The speech-engine registry: engine name -> chunk synthesiser.

An engine is a function ``(text, voice) -> SynthesisChunk``
(:class:`vrz_cli.speech.tts.SynthesisChunk`): ``text`` is one chunk of at most
a few hundred characters (:func:`vrz_cli.speech.tts.split_sentences`),
``voice`` an engine voice name or None for the engine's default. It returns
the chunk's audio (int16 mono) and its contiguous phone timeline in seconds
from the chunk's first sample.

An engine is registered either as the function itself or as a
``"package.module:function"`` target that is imported on first use. The
built-in engines are registered the second way, so that importing this
registry (the CLI does, to offer ``--engine`` choices) loads neither numpy
nor an engine's library (eSpeak NG through ctypes) nor starts Festival:

* ``"espeak"``: eSpeak NG in process (:mod:`vrz_cli.speech.espeak`);
* ``"festival"``: Festival through its warm loopback server;
* ``"festival-batch"``: one cold Festival process per chunk
  (both :mod:`vrz_cli.speech.festival`).

:func:`register_engine` adds (or replaces) an engine; it is then available to
:func:`vrz_cli.speech.tts.synthesize`, to
:class:`vrz_cli.speech_sync.SpeechSyncOptions` and, when registered before the
command line is built, to ``vrz speech-sync --engine``.
"""

from __future__ import annotations

import importlib
import re
from typing import Callable, Union

from vrz_cli.errors import UsageError

EngineFunction = Callable[[str, Union[str, None]], object]

# Engine name -> the function, or the "module:function" naming it.
_ENGINES: dict[str, Union[str, EngineFunction]] = {}

_NAME = re.compile(r"[a-z][a-z0-9_-]*")
_TARGET = re.compile(r"[A-Za-z_][\w.]*:[A-Za-z_]\w*")


def register_engine(name: str, target: str | EngineFunction) -> None:
    """Make engine ``name`` call ``target``: a function ``(text, voice) -> SynthesisChunk``
    or a ``"package.module:function"`` string naming one (imported on first use).

    ``name`` is a lower-case identifier (letters, digits, ``-`` and ``_``);
    registering a name again replaces its engine.
    """
    if not (isinstance(name, str) and _NAME.fullmatch(name)):
        raise UsageError(f"engine names are lower-case identifiers, got {name!r}")
    if isinstance(target, str):
        if not _TARGET.fullmatch(target):
            raise UsageError(f"engine target must look like 'package.module:function', got {target!r}")
    elif not callable(target):
        raise UsageError(f"engine target must be a function or a 'package.module:function' string, got {target!r}")
    _ENGINES[name] = target


def available_engines() -> tuple[str, ...]:
    """Registered engine names, sorted (whether or not their software is installed)."""
    return tuple(sorted(_ENGINES))


def engine_function(name: str) -> EngineFunction:
    """The chunk synthesiser of engine ``name``, its module imported on first use."""
    try:
        target = _ENGINES[name]
    except (KeyError, TypeError):
        raise UsageError(f"unknown speech engine {name!r}; expected one of {', '.join(available_engines())}") from None
    if isinstance(target, str):
        # Looked up at every call (not cached), so the module's function can be replaced.
        module_name, function_name = target.split(":")
        return getattr(importlib.import_module(module_name), function_name)
    return target


register_engine("espeak", "vrz_cli.speech.espeak:synthesize_chunk")
register_engine("festival", "vrz_cli.speech.festival:synthesize_chunk")
register_engine("festival-batch", "vrz_cli.speech.festival:synthesize_chunk_batch")
