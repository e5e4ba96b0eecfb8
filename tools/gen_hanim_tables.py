"""Generate ``vrz_cli/hanim/tables.py`` from the HAnim 2.0 hierarchy tables.

The source is ``hanim-2.0-hierarchy.md`` (ISO/IEC 19774-1:2019, clause 4.9.6,
one fenced block per level of articulation). Each table line reads::

    [LOA-n] joint : segment : site, site, ...   *NOTE*

indented (with ``|`` guides) under its parent. The package cannot read the
markdown at run time, so this script turns it into a plain Python module.

Quirks of the tables and how they are handled:

* ``l_talus(l_hindfoot)`` and ``l_carpal (l_hand)``: the first name is the
  segment, the one in brackets an alias.
* ``*MISMATCH a/b*`` notes say that segment ``a`` is called ``b`` at another
  level; the other name becomes an alias of the segment on that line.
* ``*MISMATCH x (no _1)*`` notes mark the LOA-4 foot joints that rename a
  lower-LOA joint by appending ``_1`` (``l_tarsometatarsal`` becomes
  ``l_tarsometatarsal_1``); the old name is recorded as ``renamed_from``.
* A segment or alias of a sided joint (``l_``/``r_``) carrying the other
  side's prefix is a typo (``r_midcarpal_2 : l_trapezoid``,
  ``r_talus(l_hindfoot)``); it is fixed and listed in ``FIXES``.
* The file is not pure UTF-8 (a cp1252 dash in the figure captions), so it is
  decoded as latin-1; the table lines are ASCII.

Usage::

    python tools/gen_hanim_tables.py [hierarchy.md] [--check]

Without a path the reference is looked up in ``<repo>/../shared/reference``.
``--check`` exits with status 1 if the shipped module differs from what the
tables generate.
"""

from __future__ import annotations

import argparse
import hashlib
import re
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DEFAULT_SOURCE = REPO.parent / "shared" / "reference" / "hanim-2.0-hierarchy.md"
OUTPUT = REPO / "vrz_cli" / "hanim" / "tables.py"

EXPECTED_COUNTS = {0: 1, 1: 18, 2: 71, 3: 94, 4: 146}

_HEADING_LOA = re.compile(r"^#+.*\bLOA-(\d)\s+hierarchy\b")
_ENTRY = re.compile(r"\[LOA-(\d)\]\s*(.*)$")
_NOTE = re.compile(r"\*([^*]*)\*")
_SEGMENT = re.compile(r"^(\w+)\s*(?:\(\s*(\w+)\s*\))?$")
_SEGMENT_RENAME_NOTE = re.compile(r"^MISMATCH\s+(\w+)/(\w+)$")
_JOINT_RENAME_NOTE = re.compile(r"^MISMATCH\s+\w+\s+\((?:no|not)\s+_1\)$")
_SIDE = re.compile(r"^([lr])_")


class TableError(ValueError):
    """The hierarchy file does not have the expected structure."""


def _other_side(prefix: str) -> str:
    return "r_" if prefix == "l_" else "l_"


def _fix_side(name: str, side: str | None) -> str:
    """``name`` with the joint's side prefix if it carries the other one."""
    if side is None or not name.startswith(_other_side(side)):
        return name
    return side + name[2:]


def parse_tables(text: str) -> tuple[dict[int, list[dict]], list[tuple]]:
    """Rows per LOA (parents first, file order) and the list of fixes applied.

    A row is a dict with keys ``name``, ``parent``, ``segment``,
    ``segment_aliases``, ``sites``, ``table_loa`` (the ``[LOA-n]`` tag) and
    ``renamed_from``. A fix is ``(loa, joint, field, old, new)``.
    """
    tables: dict[int, list[dict]] = {}
    fixes: list[tuple] = []
    section_loa: int | None = None
    in_block = False
    stack: list[tuple[int, str]] = []
    for line_number, line in enumerate(text.splitlines(), start=1):
        heading = _HEADING_LOA.match(line)
        if heading and not in_block:
            section_loa = int(heading.group(1))
            continue
        if line.strip().startswith("```"):
            in_block = not in_block
            stack = []
            continue
        if not in_block or section_loa is None:
            continue
        entry = _ENTRY.search(line)
        if entry is None:
            continue
        column = entry.start()
        notes = [note.strip() for note in _NOTE.findall(entry.group(2))]
        fields = [part.strip() for part in _NOTE.sub("", entry.group(2)).split(":")]
        if len(fields) < 2 or not fields[0] or not fields[1]:
            raise TableError(f"line {line_number}: expected 'joint : segment', got {line.strip()!r}")
        name = fields[0]
        segment_match = _SEGMENT.match(fields[1])
        if segment_match is None:
            raise TableError(f"line {line_number}: cannot read segment {fields[1]!r}")
        side_match = _SIDE.match(name)
        side = side_match.group(0) if side_match else None
        loa = section_loa
        segment = segment_match.group(1)
        aliases = [segment_match.group(2)] if segment_match.group(2) else []
        fixed = _fix_side(segment, side)
        if fixed != segment:
            fixes.append((loa, name, "segment", segment, fixed))
            segment = fixed
        for index, alias in enumerate(aliases):
            fixed = _fix_side(alias, side)
            if fixed != alias:
                fixes.append((loa, name, "segment_alias", alias, fixed))
                aliases[index] = fixed
        renamed_from = None
        for note in notes:
            pair = _SEGMENT_RENAME_NOTE.match(note)
            if pair:
                prefix = side or ""
                stem = segment[len(prefix):]
                if stem not in pair.groups():
                    raise TableError(f"line {line_number}: note {note!r} does not name segment {segment!r}")
                other = pair.group(2) if stem == pair.group(1) else pair.group(1)
                if prefix + other not in aliases:
                    aliases.append(prefix + other)
            elif _JOINT_RENAME_NOTE.match(note):
                if not name.endswith("_1"):
                    raise TableError(f"line {line_number}: rename note {note!r} on joint {name!r} without _1")
                renamed_from = name[:-2]
        sites = [site.strip() for site in fields[2].split(",")] if len(fields) > 2 else []
        sites = [site for site in sites if site]
        while stack and stack[-1][0] >= column:
            stack.pop()
        parent = stack[-1][1] if stack else None
        stack.append((column, name))
        tables.setdefault(loa, []).append(
            {
                "name": name,
                "parent": parent,
                "segment": segment,
                "segment_aliases": tuple(aliases),
                "sites": tuple(sites),
                "table_loa": int(entry.group(1)),
                "renamed_from": renamed_from,
            }
        )
    _check(tables)
    return tables, fixes


def _check(tables: dict[int, list[dict]]) -> None:
    counts = {loa: len(rows) for loa, rows in sorted(tables.items())}
    if counts != EXPECTED_COUNTS:
        raise TableError(f"joint counts per LOA are {counts}, expected {EXPECTED_COUNTS}")
    for loa, rows in tables.items():
        seen: set[str] = set()
        for row in rows:
            if row["name"] in seen:
                raise TableError(f"LOA-{loa}: joint {row['name']!r} listed twice")
            if row["parent"] is not None and row["parent"] not in seen:
                raise TableError(f"LOA-{loa}: parent of {row['name']!r} is not listed before it")
            seen.add(row["name"])
        roots = [row["name"] for row in rows if row["parent"] is None]
        if roots != ["humanoid_root"]:
            raise TableError(f"LOA-{loa}: roots are {roots}, expected ['humanoid_root']")


def render_module(tables: dict[int, list[dict]], fixes: list[tuple], source_sha256: str) -> str:
    """The text of ``vrz_cli/hanim/tables.py``; a pure function of its inputs."""
    out = [
        '"""HAnim 2.0 joint : segment : site tables per level of articulation (LOA 0-4).',
        "",
        "Generated by tools/gen_hanim_tables.py from hanim-2.0-hierarchy.md",
        "(ISO/IEC 19774-1:2019, clause 4.9.6). Do not edit; regenerate instead.",
        "",
        "``TABLES[loa]`` lists the joints of one LOA parents first, in table order.",
        "Each row is ``(joint, parent, segment, segment_aliases, sites, table_loa,",
        "renamed_from)``: ``table_loa`` is the ``[LOA-n]`` tag of the line and",
        "``renamed_from`` the lower-LOA name of an LOA-4 foot joint the standard",
        "renames. ``FIXES`` lists the typos corrected on the way, as",
        "``(loa, joint, field, old, new)``.",
        '"""',
        "",
        f'SOURCE_SHA256 = "{source_sha256}"',
        "",
        "TABLES = {",
    ]
    for loa in sorted(tables):
        out.append(f"    {loa}: (")
        for row in tables[loa]:
            values = (
                row["name"],
                row["parent"],
                row["segment"],
                row["segment_aliases"],
                row["sites"],
                row["table_loa"],
                row["renamed_from"],
            )
            out.append(f"        {values!r},")
        out.append("    ),")
    out.append("}")
    out.append("")
    out.append("FIXES = (")
    for fix in fixes:
        out.append(f"    {tuple(fix)!r},")
    out.append(")")
    out.append("")
    return "\n".join(out)


def generate(source: Path) -> str:
    """Module text generated from the markdown file at ``source``."""
    raw = Path(source).read_bytes()
    tables, fixes = parse_tables(raw.decode("latin-1"))
    return render_module(tables, fixes, hashlib.sha256(raw).hexdigest())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("source", nargs="?", type=Path, default=DEFAULT_SOURCE)
    parser.add_argument("--check", action="store_true", help="compare with the shipped module instead of writing it")
    parser.add_argument("--output", type=Path, default=OUTPUT)
    args = parser.parse_args(argv)
    text = generate(args.source)
    if args.check:
        current = args.output.read_text(encoding="utf-8") if args.output.exists() else ""
        if current != text:
            sys.stderr.write(f"{args.output} is out of date; run tools/gen_hanim_tables.py\n")
            return 1
        return 0
    args.output.write_text(text, encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
