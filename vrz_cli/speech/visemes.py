"""Phones to visemes, and visemes to the morph targets a face actually has.

**Viseme sets.** ``"15"``: the OpenXR / Oculus set ``sil PP FF TH DD kk CH SS
nn RR aa E ih oh ou``. ``"9"``: nine classes by place of articulation and
vowel shape, each a union of 15-set visemes (:data:`VISEME_15_TO_9`).

**Phone sets.** Festival ``radio`` (US) and ``mrpa`` (British), eSpeak NG
mnemonics (``espeak``, English voices), MBROLA ``sampa`` (us1/en1) and
``arpabet`` (CMUdict, pocketsphinx; stress digits ignored). Each symbol has an
ARPAbet equivalent, one to three ARPAbet phones, and gets its visemes from the
ARPAbet table; the documented table is ``docs/visemes.md``.

**Diphthongs and compound phones** (``aI``, ``AY``, eSpeak ``A@`` = AA R …)
cover two or three visemes. Time is split at fixed fractions of the phone's
duration: 60 % / 40 % for two parts (the nucleus gets the larger share), 40 % /
30 % / 30 % for three.

**Targets.** :func:`viseme_mapping_for` looks at a mesh's morph target names
and returns, per 15-set viseme, a list of ``(target name, weight)`` with
weights in [0, 1]: direct 15-set names (``aa``, ``viseme_aa``, ``V_AA``,
``vrc.v_aa``; ``viseme_I``/``O``/``U`` for ih/oh/ou), VRM expressions (1.0 ``aa ih ou ee oh``; 0.x ``a i u e o``;
VRoid ``Fcl_MTH_A``), ARKit-style shapes (``jawOpen``, ``mouthClose``,
``mouthFunnel``, ``mouthPucker``, ``mouthSmile_L`` …, also ``…Left``) and the
Rocketbox set (``AE_AA``, ``AO_a``, ``Ax_E``, ``TD_I``, ``UH_OO``, ``UW_U``,
``H_EST``, ``FV``, ``S``, ``SH_CH``, ``MPB_Up``/``MPB_Down``, ``KG``).
"""

from __future__ import annotations

import logging
import math
import re
from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType
from typing import Mapping

import numpy as np

from vrz_cli.errors import BadDataError, UsageError

logger = logging.getLogger(__name__)

VISEMES_15 = ("sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou")
VISEMES_9 = ("sil", "bilabial", "labiodental", "dental_alveolar", "postalveolar", "velar", "open", "front", "rounded")
VISEME_SETS = MappingProxyType({"15": VISEMES_15, "9": VISEMES_9})

VISEME_15_TO_9 = MappingProxyType({
    "sil": "sil",
    "PP": "bilabial",
    "FF": "labiodental",
    "TH": "dental_alveolar",
    "DD": "dental_alveolar",
    "SS": "dental_alveolar",
    "nn": "dental_alveolar",
    "CH": "postalveolar",
    "kk": "velar",
    "aa": "open",
    "E": "front",
    "ih": "front",
    "RR": "rounded",
    "oh": "rounded",
    "ou": "rounded",
})

# Fractions of a phone's duration given to each of its visemes.
SPLIT_FRACTIONS = MappingProxyType({1: (1.0,), 2: (0.6, 0.4), 3: (0.4, 0.3, 0.3)})

# Manner classes. "stop" and "affricate" have a closure; eSpeak reports them late.
MANNERS = ("pause", "vowel", "diphthong", "stop", "affricate", "fricative", "nasal", "approximant", "flap", "glottal")

# ARPAbet phone -> (manner, 15-set visemes). The master table.
_ARPABET = {
    "AA": ("vowel", ("aa",)),
    "AE": ("vowel", ("aa",)),
    "AH": ("vowel", ("aa",)),
    "AO": ("vowel", ("oh",)),
    "AX": ("vowel", ("E",)),
    "AXR": ("vowel", ("RR",)),
    "EH": ("vowel", ("E",)),
    "ER": ("vowel", ("RR",)),
    "IH": ("vowel", ("ih",)),
    "IX": ("vowel", ("ih",)),
    "IY": ("vowel", ("ih",)),
    "UH": ("vowel", ("ou",)),
    "UW": ("vowel", ("ou",)),
    "UX": ("vowel", ("ou",)),
    "AW": ("diphthong", ("aa", "ou")),
    "AY": ("diphthong", ("aa", "ih")),
    "EY": ("diphthong", ("E", "ih")),
    "OW": ("diphthong", ("oh", "ou")),
    "OY": ("diphthong", ("oh", "ih")),
    "P": ("stop", ("PP",)),
    "B": ("stop", ("PP",)),
    "T": ("stop", ("DD",)),
    "D": ("stop", ("DD",)),
    "K": ("stop", ("kk",)),
    "G": ("stop", ("kk",)),
    "CH": ("affricate", ("CH",)),
    "JH": ("affricate", ("CH",)),
    "F": ("fricative", ("FF",)),
    "V": ("fricative", ("FF",)),
    "TH": ("fricative", ("TH",)),
    "DH": ("fricative", ("TH",)),
    "S": ("fricative", ("SS",)),
    "Z": ("fricative", ("SS",)),
    "SH": ("fricative", ("CH",)),
    "ZH": ("fricative", ("CH",)),
    "HH": ("fricative", ("kk",)),
    "HV": ("fricative", ("kk",)),
    "M": ("nasal", ("PP",)),
    "EM": ("nasal", ("PP",)),
    "N": ("nasal", ("nn",)),
    "EN": ("nasal", ("nn",)),
    "NX": ("nasal", ("nn",)),
    "NG": ("nasal", ("kk",)),
    "L": ("approximant", ("nn",)),
    "EL": ("approximant", ("nn",)),
    "R": ("approximant", ("RR",)),
    "W": ("approximant", ("ou",)),
    "Y": ("approximant", ("ih",)),
    "DX": ("flap", ("DD",)),
    "Q": ("glottal", ("kk",)),
    "SIL": ("pause", ("sil",)),
}

# Per phone set: symbol -> ARPAbet equivalent (space-separated ARPAbet phones).
_RADIO = {
    "aa": "AA", "ae": "AE", "ah": "AH", "ao": "AO", "aw": "AW", "ax": "AX", "axr": "AXR", "ay": "AY",
    "b": "B", "ch": "CH", "d": "D", "dh": "DH", "dx": "DX", "eh": "EH", "el": "EL", "em": "EM", "en": "EN",
    "er": "ER", "ey": "EY", "f": "F", "g": "G", "hh": "HH", "hv": "HV", "ih": "IH", "iy": "IY", "jh": "JH",
    "k": "K", "l": "L", "m": "M", "n": "N", "nx": "NX", "ng": "NG", "ow": "OW", "oy": "OY", "p": "P",
    "r": "R", "s": "S", "sh": "SH", "t": "T", "th": "TH", "uh": "UH", "uw": "UW", "v": "V", "w": "W",
    "y": "Y", "z": "Z", "zh": "ZH", "pau": "SIL", "h#": "SIL", "brth": "SIL",
}

_MRPA = {
    "uh": "AH", "e": "EH", "a": "AE", "o": "AA", "i": "IH", "u": "UH", "ii": "IY", "uu": "UW", "oo": "AO",
    "aa": "AA", "@@": "ER", "ai": "AY", "ei": "EY", "oi": "OY", "au": "AW", "ou": "OW", "e@": "EH AX",
    "i@": "IH AX", "u@": "UH AX", "@": "AX", "p": "P", "t": "T", "k": "K", "b": "B", "d": "D", "g": "G",
    "s": "S", "z": "Z", "sh": "SH", "zh": "ZH", "f": "F", "v": "V", "th": "TH", "dh": "DH", "ch": "CH",
    "jh": "JH", "h": "HH", "m": "M", "n": "N", "ng": "NG", "l": "L", "y": "Y", "r": "R", "w": "W",
    "#": "SIL",
}

# MBROLA SAMPA: us1 (US) and en1 (British) together.
_SAMPA = {
    "p": "P", "b": "B", "t": "T", "d": "D", "k": "K", "g": "G", "tS": "CH", "dZ": "JH", "f": "F", "v": "V",
    "T": "TH", "D": "DH", "s": "S", "z": "Z", "S": "SH", "Z": "ZH", "h": "HH", "m": "M", "n": "N", "N": "NG",
    "l": "L", "r": "R", "r\\": "R", "w": "W", "j": "Y", "4": "DX", "?": "Q",
    "i": "IY", "i:": "IY", "I": "IH", "E": "EH", "e": "EH", "{": "AE", "A": "AA", "A:": "AA", "Q": "AA",
    "V": "AH", "O": "AO", "O:": "AO", "U": "UH", "u": "UW", "u:": "UW", "@": "AX", "3": "ER", "3:": "ER",
    "3`": "ER", "@`": "AXR", "eI": "EY", "aI": "AY", "OI": "OY", "@U": "OW", "oU": "OW", "aU": "AW",
    "I@": "IH AX", "e@": "EH AX", "U@": "UH AX", "_": "SIL", "#": "SIL",
}

# eSpeak NG English mnemonics (en, en-us, en-gb-x-rp, en-gb-scotland voices).
_ESPEAK = {
    "p": "P", "b": "B", "t": "T", "d": "D", "k": "K", "g": "G", "t2": "T", "d2": "D", "t#": "DX", "d#": "DX",
    "tS": "CH", "dZ": "JH", "f": "F", "v": "V", "T": "TH", "D": "DH", "s": "S", "z": "Z", "S": "SH", "Z": "ZH",
    "h": "HH", "x": "HH", "C": "HH", "m": "M", "m-": "EM", "n": "N", "n-": "EN", "N": "NG", "l": "L", "l/": "L",
    "l#": "L", "@L": "EL", "r": "R", "r-": "R", "w": "W", "w#": "W", "hw": "W", "j": "Y", ";": "Y", "?": "Q",
    "a": "AE", "aa": "AE", "a#": "AX", "A:": "AA", "A@": "AA R", "0": "AA", "V": "AH", "VR": "AH R",
    "e": "EH", "E": "EH", "E2": "EH", "e@": "EH R", "eI": "EY", "3": "ER", "3:": "ER", "@": "AX", "@2": "AX",
    "@5": "AX", "@-": "AX", "i": "IY", "i:": "IY", "i@": "IY AX", "i@3": "IY ER", "I": "IH", "I#": "IH",
    "I2": "IH", "IR": "IH R", "O:": "AO", "O": "AO", "O2": "AO", "O@": "AO R", "o@": "AO R", "OI": "OY",
    "oU": "OW", "U": "UH", "U@": "UH R", "u:": "UW", "aI": "AY", "aI2": "AY", "aI@": "AY AX",
    "aI3": "AY ER", "aU": "AW", "aU@": "AW AX",
    "_": "SIL", "_:": "SIL", "_!": "SIL", "_!_": "SIL", "||": "SIL", "_^_": "SIL",
}

_ARPABET_SYMBOLS = {symbol: symbol for symbol in _ARPABET}
_ARPABET_SYMBOLS.update({"+NSN+": "SIL", "+SPN+": "SIL", "+BREATH+": "SIL", "+COUGH+": "SIL", "PAU": "SIL"})

PHONE_TABLES = MappingProxyType({
    "radio": MappingProxyType(_RADIO),
    "mrpa": MappingProxyType(_MRPA),
    "sampa": MappingProxyType(_SAMPA),
    "espeak": MappingProxyType(_ESPEAK),
    "arpabet": MappingProxyType(_ARPABET_SYMBOLS),
})


@dataclass(frozen=True)
class PhoneClass:
    """How one phone looks: manner, ARPAbet equivalent, visemes with time fractions."""

    symbol: str
    phone_set: str
    manner: str
    arpabet: tuple[str, ...]
    visemes: tuple[str, ...]
    fractions: tuple[float, ...]

    @property
    def visemes_9(self) -> tuple[str, ...]:
        return tuple(VISEME_15_TO_9[viseme] for viseme in self.visemes)


def _normalise(symbol: str, phone_set: str) -> str:
    if phone_set == "arpabet":
        return re.sub(r"[0-9]+$", "", symbol.strip().upper())
    if phone_set == "radio":
        return symbol.strip().lower()
    return symbol.strip()


def _build(symbol: str, phone_set: str, arpabet_text: str) -> PhoneClass:
    arpabet = tuple(arpabet_text.split())
    visemes: list[str] = []
    manners: list[str] = []
    for phone in arpabet:
        manner, phone_visemes = _ARPABET[phone]
        manners.append(manner)
        visemes.extend(phone_visemes)
    if len(arpabet) == 1:
        manner = manners[0]
    else:
        manner = "diphthong" if manners[0] in ("vowel", "diphthong") else manners[0]
    fractions = SPLIT_FRACTIONS[len(visemes)]
    return PhoneClass(symbol, phone_set, manner, arpabet, tuple(visemes), fractions)


@lru_cache(maxsize=4096)
def _lookup(symbol: str, phone_set: str) -> PhoneClass | None:
    table = PHONE_TABLES[phone_set]
    key = _normalise(symbol, phone_set)
    if key in table:
        return _build(symbol, phone_set, table[key])
    # eSpeak marks variants with trailing digits, '#', '-', '/' or ':'.
    if phone_set == "espeak":
        base = re.sub(r"[0-9#\-/]+$", "", key)
        if base in table:
            return _build(symbol, phone_set, table[base])
        if base.startswith("_"):
            return _build(symbol, phone_set, "SIL")
    return None


def has_entry(symbol: str, phone_set: str) -> bool:
    """True if ``symbol`` is in the table of ``phone_set`` exactly (after case/stress normalising)."""
    _check_phone_set(phone_set)
    return _normalise(symbol, phone_set) in PHONE_TABLES[phone_set]


def phone_class(symbol: str, phone_set: str, *, strict: bool = False) -> PhoneClass:
    """The :class:`PhoneClass` of ``symbol``.

    Unknown symbols raise :class:`BadDataError` with ``strict``; otherwise they
    are shown as ``sil`` (with a warning), so a foreign-language phone never
    stops an animation.
    """
    _check_phone_set(phone_set)
    found = _lookup(symbol, phone_set)
    if found is not None:
        return found
    if strict:
        raise BadDataError(f"no viseme for phone {symbol!r} in phone set {phone_set!r}")
    _warn_unknown(symbol, phone_set)
    return PhoneClass(symbol, phone_set, "pause", ("SIL",), ("sil",), (1.0,))


@lru_cache(maxsize=256)
def _warn_unknown(symbol: str, phone_set: str) -> None:
    logger.warning("phone %r is not in the %s viseme table; shown as silence", symbol, phone_set)


def _check_phone_set(phone_set: str) -> None:
    if phone_set not in PHONE_TABLES:
        raise UsageError(f"unknown phone set {phone_set!r}; expected one of {', '.join(PHONE_TABLES)}")


def stop_mask(symbols, phone_set: str) -> np.ndarray:
    """Boolean mask of the stops and affricates (phones with a closure) among ``symbols``."""
    return np.array([phone_class(symbol, phone_set).manner in ("stop", "affricate") for symbol in symbols], dtype=bool)


def to_arpabet(symbols, phone_set: str) -> list[str]:
    """ARPAbet phones for ``symbols`` (compound phones expand to several)."""
    result: list[str] = []
    for symbol in symbols:
        result.extend(phone_class(symbol, phone_set).arpabet)
    return result


@dataclass(frozen=True, eq=False)
class VisemeTrack:
    """Viseme segments: ``visemes[i]`` from ``starts[i]`` to ``ends[i]`` (seconds).

    ``phone_index[i]`` is the phone each segment comes from; ``viseme_set`` is
    ``"15"`` or ``"9"``.
    """

    visemes: tuple[str, ...]
    starts: np.ndarray
    ends: np.ndarray
    phone_index: np.ndarray
    viseme_set: str


def viseme_track(symbols, starts, ends, phone_set: str, viseme_set: str = "15", *, strict: bool = False) -> VisemeTrack:
    """Split phones (times in seconds) into viseme segments, diphthongs into two or three."""
    if viseme_set not in VISEME_SETS:
        raise UsageError(f"unknown viseme set {viseme_set!r}; expected '15' or '9'")
    starts = np.asarray(starts, dtype=np.float64)
    ends = np.asarray(ends, dtype=np.float64)
    classes = [phone_class(symbol, phone_set, strict=strict) for symbol in symbols]
    counts = np.array([len(item.visemes) for item in classes], dtype=np.int64)
    phone_index = np.repeat(np.arange(len(classes)), counts)
    fractions = np.array([fraction for item in classes for fraction in item.fractions], dtype=np.float64)
    # Cumulative fraction at each part's start, restarting at every phone.
    cumulative = np.cumsum(fractions)
    phone_first = np.concatenate(([0], np.cumsum(counts)[:-1])) if len(counts) else np.zeros(0, np.int64)
    before_phone = np.repeat(cumulative[phone_first] - fractions[phone_first], counts) if len(counts) else cumulative
    start_fraction = cumulative - fractions - before_phone
    end_fraction = cumulative - before_phone
    durations = (ends - starts)[phone_index]
    segment_starts = starts[phone_index] + start_fraction * durations
    segment_ends = starts[phone_index] + end_fraction * durations
    # The last part ends exactly where its phone ends, without rounding drift.
    last_part = np.append(phone_index[1:] != phone_index[:-1], True) if len(phone_index) else phone_index.astype(bool)
    segment_ends = np.where(last_part, ends[phone_index], segment_ends)
    names = [viseme for item in classes for viseme in item.visemes]
    if viseme_set == "9":
        names = [VISEME_15_TO_9[name] for name in names]
    return VisemeTrack(tuple(names), segment_starts, segment_ends, phone_index, viseme_set)


def utterance_viseme_track(utterance, viseme_set: str = "15", *, strict: bool = False) -> VisemeTrack:
    """:func:`viseme_track` of a :class:`vrz_cli.speech.tts.Utterance`."""
    symbols, starts, ends = utterance.phone_arrays()
    return viseme_track(symbols, starts, ends, utterance.phone_set, viseme_set, strict=strict)



def utterance_phone_visemes(utterance) -> list[str]:
    """The 15-set visemes of each phone of ``utterance``; a phone split over several joined by ``+``."""
    return ["+".join(phone_class(phone.symbol, utterance.phone_set).visemes) for phone in utterance.phones]


# --------------------------------------------------------------------------- targets

# ARKit-style recipes: 15-set viseme -> ((canonical target, weight), ...).
ARKIT_RECIPES = MappingProxyType({
    "sil": (),
    "PP": (("mouthPress_L", 0.6), ("mouthPress_R", 0.6), ("mouthRollLower", 0.25), ("mouthRollUpper", 0.15),
           ("mouthClose", 0.15)),
    "FF": (("mouthRollLower", 0.7), ("mouthUpperUp_L", 0.2), ("mouthUpperUp_R", 0.2), ("jawOpen", 0.05)),
    "TH": (("jawOpen", 0.15), ("tongueOut", 0.5), ("mouthStretch_L", 0.1), ("mouthStretch_R", 0.1)),
    "DD": (("jawOpen", 0.2), ("mouthStretch_L", 0.15), ("mouthStretch_R", 0.15)),
    "kk": (("jawOpen", 0.3), ("mouthStretch_L", 0.2), ("mouthStretch_R", 0.2)),
    "CH": (("mouthFunnel", 0.6), ("jawOpen", 0.15), ("mouthShrugUpper", 0.2)),
    "SS": (("mouthStretch_L", 0.35), ("mouthStretch_R", 0.35), ("mouthSmile_L", 0.15), ("mouthSmile_R", 0.15),
           ("jawOpen", 0.05)),
    "nn": (("jawOpen", 0.15), ("mouthStretch_L", 0.1), ("mouthStretch_R", 0.1)),
    "RR": (("mouthFunnel", 0.35), ("mouthPucker", 0.3), ("jawOpen", 0.15)),
    "aa": (("jawOpen", 0.7), ("mouthLowerDown_L", 0.3), ("mouthLowerDown_R", 0.3)),
    "E": (("jawOpen", 0.4), ("mouthStretch_L", 0.4), ("mouthStretch_R", 0.4), ("mouthSmile_L", 0.1),
          ("mouthSmile_R", 0.1)),
    "ih": (("jawOpen", 0.25), ("mouthSmile_L", 0.4), ("mouthSmile_R", 0.4), ("mouthStretch_L", 0.3),
           ("mouthStretch_R", 0.3)),
    "oh": (("jawOpen", 0.45), ("mouthFunnel", 0.6)),
    "ou": (("mouthPucker", 0.8), ("mouthFunnel", 0.4), ("jawOpen", 0.15)),
})

# VRM expressions (1.0 names; 0.x "a i u e o" are translated when detected).
VRM_RECIPES = MappingProxyType({
    "sil": (),
    "PP": (),
    "FF": (("ih", 0.3),),
    "TH": (("ee", 0.3), ("ih", 0.2)),
    "DD": (("ee", 0.3), ("aa", 0.1)),
    "kk": (("aa", 0.3), ("ee", 0.2)),
    "CH": (("ou", 0.4), ("ih", 0.3)),
    "SS": (("ih", 0.5),),
    "nn": (("ee", 0.25), ("ih", 0.15)),
    "RR": (("ou", 0.5), ("oh", 0.2)),
    "aa": (("aa", 1.0),),
    "E": (("ee", 1.0),),
    "ih": (("ih", 1.0),),
    "oh": (("oh", 1.0),),
    "ou": (("ou", 1.0),),
})

ROCKETBOX_RECIPES = MappingProxyType({
    "sil": (),
    "PP": (("MPB_Up", 1.0), ("MPB_Down", 1.0), ("MPB", 1.0)),
    "FF": (("FV", 1.0),),
    "TH": (("TD_I", 0.7),),
    "DD": (("TD_I", 1.0),),
    "kk": (("KG", 1.0),),
    "CH": (("SH_CH", 1.0),),
    "SS": (("S", 1.0),),
    "nn": (("TD_I", 0.7),),
    "RR": (("UH_OO", 0.6),),
    "aa": (("AE_AA", 1.0),),
    "E": (("Ax_E", 1.0),),
    "ih": (("TD_I", 1.0),),
    "oh": (("AO_a", 1.0),),
    "ou": (("UW_U", 1.0),),
})

_VRM0_TO_VRM1 = MappingProxyType({"a": "aa", "i": "ih", "u": "ou", "e": "ee", "o": "oh"})


def _key(name: str) -> str:
    """Lower-case alphanumerics only: ``mouthSmile_L`` -> ``mouthsmilel``."""
    return re.sub(r"[^0-9a-z]", "", name.lower())


def _leaf(name: str) -> str:
    """The name without a namespace (``h_expressions.AE_AA_h`` -> ``AE_AA_h``)."""
    return re.split(r"[.:|/]", name)[-1]


def _canonical_keys(canonical: str) -> tuple[str, ...]:
    """Accepted spellings of an ARKit name: ``mouthSmile_L`` and ``mouthSmileLeft``."""
    match = re.fullmatch(r"(.+)_([LR])", canonical)
    if match:
        base, side = match.groups()
        word = "left" if side == "L" else "right"
        return (_key(base + side), _key(base + word))
    return (_key(canonical),)


def _index(target_names) -> dict[str, str]:
    """Normalised key -> original target name (first occurrence wins)."""
    index: dict[str, str] = {}
    for name in target_names:
        for key in {_key(name), _key(_leaf(name))}:
            index.setdefault(key, name)
    return index


def _match_15(target_names) -> dict[str, str]:
    found: dict[str, str] = {}
    prefixes = ("vrcv", "viseme", "v", "")
    wanted = {viseme.lower(): viseme for viseme in VISEMES_15}
    # Oculus / Ready Player Me spell the last three vowels I, O, U.
    wanted.update({"i": "ih", "o": "oh", "u": "ou"})
    for name in target_names:
        key = _key(_leaf(name))
        for prefix in prefixes:
            if key.startswith(prefix) and key[len(prefix):] in wanted:
                found.setdefault(wanted[key[len(prefix):]], name)
                break
    return found


def _match_vrm(target_names) -> dict[str, str]:
    found: dict[str, str] = {}
    for name in target_names:
        key = _key(_leaf(name))
        for prefix in ("fclmth", "vrm", ""):
            if not key.startswith(prefix):
                continue
            rest = key[len(prefix):]
            if rest in ("aa", "ih", "ou", "ee", "oh"):
                found.setdefault(rest, name)
                break
            if rest in _VRM0_TO_VRM1:
                found.setdefault(_VRM0_TO_VRM1[rest], name)
                break
    return found


def _match_rocketbox(target_names) -> dict[str, str]:
    found: dict[str, str] = {}
    wanted = {_key(target): target for recipe in ROCKETBOX_RECIPES.values() for target, _ in recipe}
    for name in target_names:
        leaf = _leaf(name)
        key = _key(re.sub(r"_h$", "", leaf))
        if key.startswith("t") and key not in wanted and key[1:] in wanted and leaf.startswith("t_"):
            key = key[1:]
        if key in wanted:
            found.setdefault(wanted[key], name)
    return found


def _match_canonical(target_names, recipes) -> dict[str, str]:
    index = _index(target_names)
    found: dict[str, str] = {}
    for recipe in recipes.values():
        for canonical, _ in recipe:
            for key in _canonical_keys(canonical):
                if key in index:
                    found.setdefault(canonical, index[key])
                    break
    return found


def _apply_recipes(recipes, found: dict[str, str]) -> dict[str, list[tuple[str, float]]]:
    mapping: dict[str, list[tuple[str, float]]] = {}
    for viseme in VISEMES_15:
        entries: dict[str, float] = {}
        for canonical, weight in recipes[viseme]:
            if canonical in found:
                target = found[canonical]
                entries[target] = max(entries.get(target, 0.0), float(weight))
        mapping[viseme] = sorted(entries.items())
    return mapping


def viseme_mapping_for(target_names) -> tuple[str, dict[str, list[tuple[str, float]]], tuple[str, ...]]:
    """How to show each 15-set viseme with the morph targets ``target_names``.

    Returns ``(set_name, mapping, missing_visemes)``: ``set_name`` is
    ``"viseme15"``, ``"rocketbox"``, ``"arkit"``, ``"vrm"`` or ``"none"``;
    ``mapping[viseme]`` lists ``(target name as given, weight in [0, 1])``
    (empty for ``sil``: the neutral face); ``missing_visemes`` are the visemes
    other than ``sil`` with no target at all. The set with the most matched
    visemes wins; ties prefer the more specific set in the order above.
    """
    names = [str(name) for name in target_names]
    candidates = []

    direct = _match_15(names)
    consonants = sum(1 for viseme in ("PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR") if viseme in direct)
    if consonants >= 3:
        mapping = {viseme: ([(direct[viseme], 1.0)] if viseme in direct and viseme != "sil" else []) for viseme in VISEMES_15}
        candidates.append(("viseme15", mapping))
    rocketbox = _match_rocketbox(names)
    if len(rocketbox) >= 4:
        candidates.append(("rocketbox", _apply_recipes(ROCKETBOX_RECIPES, rocketbox)))
    arkit = _match_canonical(names, ARKIT_RECIPES)
    if "jawOpen" in arkit and len(arkit) >= 3:
        candidates.append(("arkit", _apply_recipes(ARKIT_RECIPES, arkit)))
    vrm = _match_vrm(names)
    if len(vrm) >= 3:
        candidates.append(("vrm", _apply_recipes(VRM_RECIPES, vrm)))

    if not candidates:
        empty = {viseme: [] for viseme in VISEMES_15}
        return "none", empty, tuple(viseme for viseme in VISEMES_15 if viseme != "sil")

    def covered(candidate) -> int:
        return sum(1 for viseme, entries in candidate[1].items() if entries)

    # max() keeps the first of equals: the order above is the tie-break.
    set_name, mapping = max(candidates, key=covered)
    missing = tuple(viseme for viseme in VISEMES_15 if viseme != "sil" and not mapping[viseme])
    return set_name, mapping, missing


def target_weight_matrix(mapping, target_names) -> np.ndarray:
    """(15, T) matrix: row ``v`` holds viseme ``v``'s weight for each of ``target_names``."""
    column = {name: index for index, name in enumerate(target_names)}
    matrix = np.zeros((len(VISEMES_15), len(target_names)), dtype=np.float64)
    for row, viseme in enumerate(VISEMES_15):
        for target, weight in mapping.get(viseme, ()):
            if target in column:
                matrix[row, column[target]] = weight
    return matrix


def target_curves(viseme_weights: np.ndarray, mapping, target_names) -> np.ndarray:
    """Per-frame target weights from per-frame 15-set viseme weights.

    ``viseme_weights`` is (frames, 15) in :data:`VISEMES_15` order; the result
    is (frames, len(target_names)), each column clipped to [0, 1]. A target
    used by several visemes gets the weighted sum of their contributions.
    """
    matrix = target_weight_matrix(mapping, target_names)
    return np.clip(np.asarray(viseme_weights, dtype=np.float64) @ matrix, 0.0, 1.0)



# --------------------------------------------------------------------------- a face's viseme set


@dataclass(frozen=True)
class FaceTargets:
    """How one mesh shows visemes: ``mapping[viseme]`` lists ``(blend shape, weight)``.

    ``mesh_path`` is the mesh's scene path; ``blend_shapes`` its blend-shape
    names in channel order; ``mapping`` has every 15-set viseme as a key;
    ``missing`` the visemes other than ``sil`` with no target; ``authored`` is
    True when the mapping came from an existing viseme set (VisemeSetAPI);
    ``convention`` is the kind of targets (``viseme15``, ``arkit``, ``vrm``,
    ``rocketbox``, ``vrz-face``, ``none`` or the set's vocabulary);
    ``generated`` marks the parametric head; ``default_weights`` the resting
    weight of each blend shape (empty when not recorded).
    """

    mesh_path: str
    blend_shapes: tuple[str, ...]
    mapping: Mapping[str, tuple[tuple[str, float], ...]]
    missing: tuple[str, ...]
    authored: bool
    convention: str
    generated: bool = False
    default_weights: tuple[float, ...] = ()

    @property
    def has_visemes(self) -> bool:
        return any(self.mapping.get(viseme) for viseme in VISEMES_15 if viseme != "sil")


def missing_visemes(mapping) -> tuple[str, ...]:
    """The visemes other than ``sil`` that ``mapping`` gives no target."""
    return tuple(viseme for viseme in VISEMES_15 if viseme != "sil" and not mapping.get(viseme))


def visemes_for_name(name: str) -> tuple[str, ...]:
    """15-set visemes a viseme-set name stands for: a 15-set name (any case), VRM ``ee``, or a 9-set class."""
    if name in VISEMES_15:
        return (name,)
    if name == "ee":
        return ("E",)
    if name in VISEMES_9:
        return tuple(viseme for viseme in VISEMES_15 if VISEME_15_TO_9[viseme] == name)
    lowered = {viseme.lower(): viseme for viseme in VISEMES_15}
    if name.lower() in lowered:
        return (lowered[name.lower()],)
    return ()


def viseme_set_mapping(names, targets, weights, blend_shapes, where=None) -> dict[str, tuple[tuple[str, float], ...]]:
    """The mapping of a stored viseme set: parallel ``names``, ``targets`` (blend shapes) and ``weights``.

    Names are read by :func:`visemes_for_name`; unknown names are skipped with
    a warning. Targets must be among ``blend_shapes`` and weights finite and
    non-negative, else :class:`BadDataError` naming ``where``. A target listed
    twice for one viseme keeps its largest weight. Keys are every 15-set
    viseme; entries are sorted by target name.
    """
    names, targets, weights = list(names), list(targets), list(weights)
    if not len(names) == len(targets) == len(weights):
        raise BadDataError(
            f"VisemeSetAPI arrays differ in length: {len(names)!r} names, {len(targets)!r} targets,"
            f" {len(weights)!r} weights", where=where)
    known = set(blend_shapes)
    collected: dict[str, dict[str, float]] = {viseme: {} for viseme in VISEMES_15}
    for name, target, weight in zip(names, targets, weights):
        if target not in known:
            raise BadDataError(f"viseme:targets names {target!r}, which is not one of the mesh's skel:blendShapes",
                               where=where)
        if not (math.isfinite(weight) and weight >= 0.0):
            raise BadDataError(f"viseme:targetWeights has {weight!r} for {name!r}", where=where)
        visemes = visemes_for_name(name)
        if not visemes:
            logger.warning("%s: viseme name %r is not a known viseme; ignored", where, name)
        for viseme in visemes:
            collected[viseme][target] = max(collected[viseme].get(target, 0.0), weight)
    return {viseme: tuple(sorted(entries.items())) for viseme, entries in collected.items()}
