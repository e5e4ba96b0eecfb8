"""Joint mapping files: a user's own naming convention as a small TOML file.

:func:`load_mapping_file` reads and validates one into a
:class:`~vrz_cli.hanim.presets.MappingPreset`, optionally extending a
built-in preset; errors carry the file and line.
"""

from __future__ import annotations

import os
import re
import tomllib
from pathlib import Path

from vrz_cli.errors import BadDataError
from vrz_cli.io.inputs import read_toml
from vrz_cli.hanim.names import canonical_joint_name, is_known_joint
from vrz_cli.hanim.presets import PRESETS, MappingPreset


_TABLE_HEADER = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(?:#.*)?$")
_MAPPING_FILE_KEYS = ("base", "name", "description", "joints")


def _entry_lines(text: str) -> dict[tuple[str, ...], int]:
    """Line numbers (1-based) of the top-level keys and the ``[joints]`` entries.

    tomllib reports no positions for valid documents, so each line is parsed
    on its own; that copes with quoted keys, escapes and comments. Keys are
    ``("base",)`` or ``("joints", source)``.
    """
    lines: dict[tuple[str, ...], int] = {}
    table: str | None = None
    for number, line in enumerate(text.splitlines(), start=1):
        header = _TABLE_HEADER.match(line)
        if header:
            table = header.group(1).strip().strip("\"'")
            lines.setdefault((table,), number)
            continue
        if "=" not in line:
            continue
        try:
            parsed = tomllib.loads(line)
        except (tomllib.TOMLDecodeError, RecursionError):
            continue
        if table is None:
            for key, value in parsed.items():
                lines.setdefault((key,), number)
                if key == "joints" and isinstance(value, dict):
                    for source in value:
                        lines.setdefault(("joints", source), number)
        elif table == "joints":
            for source in parsed:
                lines.setdefault(("joints", source), number)
    return lines


def load_mapping_file(path: str | os.PathLike) -> MappingPreset:
    """Read a joint mapping from a small TOML file.

    Format::

        # vrz joint mapping
        base = "cmu-mb"          # optional: a preset to extend
        name = "my-rig"          # optional, default: the file name's stem
        description = "…"        # optional
        [joints]
        "My Hips" = "humanoid_root"
        Spine3 = "vt6"
        RHipJoint = ""            # recognised, but no H-Anim joint

    Targets are exact HAnim 2.0 joint names; ``""`` declares a source joint
    that has no counterpart. An entry replaces the base preset's entry for the
    same source joint and any base entry with the same target. Raises
    UsageError if the file cannot be read, BadDataError (with the file and
    line) for invalid TOML, an unknown key, preset or H-Anim name, or two
    entries with the same target. The file is read by
    :func:`vrz_cli.io.inputs.read_toml`: a FIFO or device is refused, text
    that is not UTF-8 and nesting too deep to parse are bad data at a line.
    """
    path = Path(path)
    document, text = read_toml(path, what="joint mapping file")
    lines = _entry_lines(text)

    def fail(message: str, *key: str) -> BadDataError:
        return BadDataError(message, where=path, line=lines.get(key) or lines.get(key[:1]))

    for key in document:
        if key not in _MAPPING_FILE_KEYS:
            raise fail(f"unknown key {key!r} in joint mapping file; expected one of {list(_MAPPING_FILE_KEYS)}", key)
    for key in ("base", "name", "description"):
        if key in document and not isinstance(document[key], str):
            raise fail(f"{key!r} must be a string, got {document[key]!r}", key)
    base = document.get("base")
    if base is not None and base not in PRESETS:
        raise fail(f"unknown base preset {base!r}; presets are {sorted(PRESETS)}", "base")
    entries = document.get("joints", {})
    if not isinstance(entries, dict):
        raise fail(f"'joints' must be a table of source = \"hanim_name\", got {entries!r}", "joints")

    claimed: dict[str, str] = {}
    for source, target in entries.items():
        if not isinstance(target, str):
            raise fail(f"H-Anim joint name for {source!r} must be a string, got {target!r}", "joints", source)
        if target and not is_known_joint(target):
            suggestion = canonical_joint_name(target)
            hint = f" (did you mean {suggestion!r}?)" if suggestion else ""
            raise fail(f"unknown H-Anim joint {target!r} for {source!r}{hint}", "joints", source)
        if target and target in claimed:
            raise fail(
                f"H-Anim joint {target!r} is mapped from both {claimed[target]!r} and {source!r}", "joints", source
            )
        if target:
            claimed[target] = source

    joints: dict[str, str] = {}
    aliases: dict[str, str] = {}
    unmapped: set[str] = set()
    if base is not None:
        base_preset = PRESETS[base]
        joints = {source: target for source, target in base_preset.joints.items() if target not in claimed}
        joints = {source: target for source, target in joints.items() if source not in entries}
        aliases = {
            alias: source
            for alias, source in base_preset.aliases.items()
            if source in joints and alias not in entries
        }
        unmapped = {source for source in base_preset.unmapped if source not in entries}
    for source, target in entries.items():
        if target:
            joints[source] = target
        else:
            unmapped.add(source)
    name = document.get("name") or path.stem
    description = document.get("description") or (
        f"joint mapping file {path.name}" + (f", extending preset {base!r}" if base else "")
    )
    return MappingPreset(
        name=name, description=description, joints=joints, aliases=aliases, unmapped=frozenset(unmapped)
    )
