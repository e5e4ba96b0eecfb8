"""Identifiers and unique names, pure Python.

USD prim, joint and token names must be identifiers (``[A-Za-z_][A-Za-z0-9_]*``).
:func:`valid_identifier` makes one from any text exactly as OpenUSD's
``TfMakeValidIdentifier`` does, without importing pxr, so naming stays in
``core`` and the same text always gives the same name. :func:`unique_names`
is the one rule for telling names apart: the first occurrence keeps its
name, later ones get ``_2``, ``_3``, … .
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["first_claims", "make_identifier", "unique_names", "valid_identifier"]


def _allowed(byte: int, first: bool) -> bool:
    return (65 <= byte <= 90) or (97 <= byte <= 122) or byte == 95 or (not first and 48 <= byte <= 57)


# Byte translation tables: allowed bytes map to themselves, the rest to "_".
_FIRST = bytes(byte if _allowed(byte, True) else 95 for byte in range(256))
_REST = bytes(byte if _allowed(byte, False) else 95 for byte in range(256))


def valid_identifier(text: str) -> str:
    """``text`` as an identifier, the way ``TfMakeValidIdentifier`` makes one.

    Every byte of the UTF-8 encoding outside ``A-Z a-z 0-9 _`` becomes ``_``
    (so ``é``, two bytes, becomes ``__``); a leading digit becomes ``_``
    (``1abc`` → ``_abc``); the empty string becomes ``_``. OpenUSD reads the
    text as a C string after its first character, so it stops at a NUL
    character there; so does this.
    """
    data = text.encode("utf-8", "surrogatepass")
    if not data:
        return "_"
    rest = data[1:].split(b"\0", 1)[0]
    return (data[:1].translate(_FIRST) + rest.translate(_REST)).decode("ascii")


def make_identifier(text: str, prefix: str) -> str:
    """A valid identifier from ``text``; ``prefix`` goes before a text that does not start with a letter or ``_``.

    ``make_identifier("01_01", "clip_")`` is ``"clip_01_01"``; the result is
    then made valid with :func:`valid_identifier` (``"Left Arm"`` → ``"Left_Arm"``).
    """
    if not text or not (text[0].isalpha() or text[0] == "_"):
        text = f"{prefix}{text}"
    return valid_identifier(text)


def unique_names(bases: Iterable[str], taken: set[str] | None = None, *, avoid_bases: bool = False) -> list[str]:
    """``bases`` made distinct, order kept: a repeated name gets the first free suffix ``_2``, ``_3``, … .

    ``taken`` holds names already in use and is updated in place with the
    results, so several calls can share one namespace. With ``avoid_bases``,
    a suffixed name never equals one of ``bases`` either (``a, a, a_2`` gives
    ``a, a_3, a_2`` rather than a second ``a_2`` later). Deterministic.
    """
    bases = list(bases)
    taken = set() if taken is None else taken
    reserved = set(bases) if avoid_bases else set()
    # Suffixes below next_suffix[base] were taken when tried and stay taken,
    # so the search resumes there: linear time for many equal names.
    next_suffix: dict[str, int] = {}
    result: list[str] = []
    for base in bases:
        candidate = base
        if candidate in taken:
            suffix = next_suffix.get(base, 2)
            candidate = f"{base}_{suffix}"
            while candidate in taken or candidate in reserved:
                suffix += 1
                candidate = f"{base}_{suffix}"
            next_suffix[base] = suffix + 1
        taken.add(candidate)
        result.append(candidate)
    return result


def first_claims(names: Iterable[str]) -> tuple[str, ...]:
    """Each non-empty name kept where it first occurs; later repeats become ``""`` (unmapped)."""
    seen: set[str] = set()
    result = []
    for name in names:
        result.append(name if name and name not in seen else "")
        seen.add(name)
    return tuple(result)
