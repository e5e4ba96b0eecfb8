"""H-Anim (ISO/IEC 19774-1:2019, HAnim 2.0) joint tables and names.

* **The standard's tables** for the levels of articulation LOA 0–4: joints
  parents first, each with its parent, the segment it moves and the segment's
  sites (:func:`joints`, :func:`joint_names`). The data is generated from the
  standard's hierarchy tables by ``tools/gen_hanim_tables.py`` into
  :mod:`vrz_cli.hanim.tables`. Counts: LOA-0 1, LOA-1 18, LOA-2 71, LOA-3 94,
  LOA-4 146 joints.
* **Names**: exact HAnim 2.0 names, older HAnim 1.1/200x names
  (:func:`canonical_joint_name`), sites and their kinds (:func:`site_kind`).

H-Anim conventions used throughout the package: metres, +Y up, the humanoid
faces +Z and its left side is at +X. Joint names are per LOA: the standard
renames a few segments between levels (``l_hindfoot``/``l_talus``,
``l_hand``/``l_carpal``, ``l_middistal``/``l_tarsal_proximal_phalanx``) and at
LOA-4 replaces the single toe chain ``l_tarsometatarsal`` →
``l_metatarsophalangeal`` → ``l_tarsal_interphalangeal`` by five toes whose
first ray carries the same names with ``_1`` appended.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.hanim import tables as hanim_tables

HANIM_VERSION = "2.0"
LEVELS_OF_ARTICULATION = (0, 1, 2, 3, 4)

#: site_kind() values and the HAnimSite ``hanim:siteKind`` token for each.
USD_SITE_KINDS = {
    "end_effector": "endEffector",
    "viewpoint": "viewpoint",
    "landmark": "landmark",
    "other": "landmark",
}


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class HAnimJoint:
    """One joint of one LOA table.

    ``segment`` is the segment the joint moves, as that LOA's table names it;
    ``segment_aliases`` are the names the standard uses for the same segment
    elsewhere (``l_talus`` for ``l_hindfoot``). ``sites`` are the segment's
    standard sites listed in that table. ``loa`` is the lowest level whose
    table contains this joint name. ``renamed_from`` is the lower-LOA name of
    an LOA-4 foot joint the standard renames (``l_tarsometatarsal_1`` was
    ``l_tarsometatarsal``), else None.
    """

    name: str
    parent: str | None
    segment: str
    segment_aliases: tuple[str, ...] = ()
    sites: tuple[str, ...] = ()
    loa: int = 0
    renamed_from: str | None = None


def _build_tables() -> dict[int, tuple[HAnimJoint, ...]]:
    first_level: dict[str, int] = {}
    for loa in LEVELS_OF_ARTICULATION:
        for row in hanim_tables.TABLES[loa]:
            first_level.setdefault(row[0], loa)
    tables = {}
    for loa in LEVELS_OF_ARTICULATION:
        tables[loa] = tuple(
            HAnimJoint(
                name=name,
                parent=parent,
                segment=segment,
                segment_aliases=tuple(aliases),
                sites=tuple(sites),
                loa=first_level[name],
                renamed_from=renamed_from,
            )
            for name, parent, segment, aliases, sites, _table_loa, renamed_from in hanim_tables.TABLES[loa]
        )
    return tables


_TABLES = _build_tables()
_BY_NAME = {loa: {joint.name: joint for joint in table} for loa, table in _TABLES.items()}
#: Every HAnim 2.0 joint name, in order of first appearance (LOA 0 first).
ALL_JOINT_NAMES: tuple[str, ...] = tuple(
    dict.fromkeys(joint.name for loa in LEVELS_OF_ARTICULATION for joint in _TABLES[loa])
)
_ALL_JOINTS = frozenset(ALL_JOINT_NAMES)
_SEGMENTS = frozenset(
    name for table in _TABLES.values() for joint in table for name in (joint.segment, *joint.segment_aliases)
)
_TABLE_SITES = frozenset(site for table in _TABLES.values() for joint in table for site in joint.sites)

#: The LOA-3 joints LOA-4 replaces, with their LOA-4 counterparts. The first
#: and last are renames the standard marks; the ball-of-foot joint continues
#: the same first ray, so it is paired with ``_metatarsophalangeal_1``.
LOA4_FOOT_RENAMES = {
    f"{side}{stem}": f"{side}{stem}_1"
    for side in ("l_", "r_")
    for stem in ("tarsometatarsal", "metatarsophalangeal", "tarsal_interphalangeal")
}


def _check_loa(loa: int) -> int:
    if isinstance(loa, bool) or not isinstance(loa, (int, np.integer)) or int(loa) not in LEVELS_OF_ARTICULATION:
        raise UsageError(f"H-Anim level of articulation must be an integer 0-4, got {loa!r}")
    return int(loa)


def joints(loa: int) -> tuple[HAnimJoint, ...]:
    """The joints of one level of articulation (0–4), parents first."""
    return _TABLES[_check_loa(loa)]


def joint_names(loa: int) -> tuple[str, ...]:
    """Joint names of one level of articulation, parents first."""
    return tuple(joint.name for joint in joints(loa))


def joint_info(name: str, loa: int | None = None) -> HAnimJoint | None:
    """The table entry of an exact HAnim 2.0 joint name.

    With ``loa``, the entry of that LOA's table (None if the joint is not at
    that level); without, the entry of the lowest LOA that has the joint.
    """
    if loa is not None:
        return _BY_NAME[_check_loa(loa)].get(name)
    for level in LEVELS_OF_ARTICULATION:
        entry = _BY_NAME[level].get(name)
        if entry is not None:
            return entry
    return None


def missing_joints(hanim_joint_names: Iterable[str], loa: int) -> tuple[str, ...]:
    """Joints of ``loa`` that are not among ``hanim_joint_names``, parents first."""
    present = set(hanim_joint_names)
    return tuple(name for name in joint_names(loa) if name not in present)


def joint_at_loa(name: str, loa: int) -> str | None:
    """The name of joint ``name`` in the table of ``loa``, following the LOA-4 foot renames.

    ``joint_at_loa("l_tarsometatarsal", 4)`` is ``"l_tarsometatarsal_1"`` and
    the reverse at LOA 2–3. None if the joint does not exist at that level.
    """
    loa = _check_loa(loa)
    if name in _BY_NAME[loa]:
        return name
    renamed = LOA4_FOOT_RENAMES.get(name)
    if renamed is not None and renamed in _BY_NAME[loa]:
        return renamed
    for old, new in LOA4_FOOT_RENAMES.items():
        if new == name and old in _BY_NAME[loa]:
            return old
    return None


# ---------------------------------------------------------------------------
# Names: joints, segments, sites
# ---------------------------------------------------------------------------


def _legacy_aliases() -> dict[str, str]:
    """HAnim 1.1 / 200x joint names and their HAnim 2.0 equivalents.

    The 1.1 foot was ankle → subtalar → midtarsal → metatarsal. ``l_midtarsal``
    sat between hind- and forefoot and becomes the midfoot joint
    ``l_tarsometatarsal``; ``l_metatarsal`` moved the toes and becomes the ball
    of the foot. 1.1 fingers were counted 0–3 from the carpometacarpal joint
    (thumb 1–3 from it); vertebrae, skullbase, eyes, jaw, clavicles, shoulders
    and elbows kept their names.
    """
    aliases = {"HumanoidRoot": "humanoid_root"}
    for side in ("l_", "r_"):
        aliases.update(
            {
                f"{side}ankle": f"{side}talocrural",
                f"{side}subtalar": f"{side}talocalcaneonavicular",
                f"{side}midtarsal": f"{side}tarsometatarsal",
                f"{side}metatarsal": f"{side}metatarsophalangeal",
                f"{side}wrist": f"{side}radiocarpal",
                f"{side}thumb1": f"{side}carpometacarpal_1",
                f"{side}thumb2": f"{side}metacarpophalangeal_1",
                f"{side}thumb3": f"{side}carpal_interphalangeal_1",
            }
        )
        for digit, finger in ((2, "index"), (3, "middle"), (4, "ring"), (5, "pinky")):
            aliases.update(
                {
                    f"{side}{finger}0": f"{side}carpometacarpal_{digit}",
                    f"{side}{finger}1": f"{side}metacarpophalangeal_{digit}",
                    f"{side}{finger}2": f"{side}carpal_proximal_interphalangeal_{digit}",
                    f"{side}{finger}3": f"{side}carpal_distal_interphalangeal_{digit}",
                }
            )
    return aliases


#: Older joint names (HAnim 1.1 / 200x) → HAnim 2.0 joint names.
LEGACY_JOINT_ALIASES: dict[str, str] = _legacy_aliases()

_NOT_ALPHANUMERIC = re.compile(r"[^0-9a-z]+")


def _compact(name: str) -> str:
    """Case- and separator-free form: ``"HumanoidRoot"`` and ``"humanoid_root"`` agree."""
    folded = name.strip().lower()
    if folded.startswith("hanim_"):
        # X3D HAnim files prefix DEF names with "hanim_".
        folded = folded[len("hanim_"):]
    return _NOT_ALPHANUMERIC.sub("", folded)


def _compact_index() -> dict[str, str]:
    index: dict[str, str] = {}
    for name in ALL_JOINT_NAMES:
        index.setdefault(_compact(name), name)
    for alias, name in LEGACY_JOINT_ALIASES.items():
        index.setdefault(_compact(alias), name)
    return index


_COMPACT_JOINTS = _compact_index()


def canonical_joint_name(name: str) -> str | None:
    """The HAnim 2.0 joint name ``name`` stands for, or None if unknown.

    Accepts exact 2.0 names, HAnim 1.1/200x names (``HumanoidRoot``,
    ``l_ankle``, ``l_wrist``, ``l_midtarsal``, ``l_index1`` …) and either
    spelled with other case, spaces, hyphens or an X3D ``hanim_`` prefix
    (``"L Ankle"``, ``"hanim_l_hip"``). Names are not LOA-specific: use
    :func:`joint_at_loa` to move between the LOA-4 foot names.
    """
    if not isinstance(name, str):
        return None
    if name in _ALL_JOINTS:
        return name
    if name in LEGACY_JOINT_ALIASES:
        return LEGACY_JOINT_ALIASES[name]
    return _COMPACT_JOINTS.get(_compact(name))


def is_known_joint(name: str) -> bool:
    """Whether ``name`` is exactly an HAnim 2.0 joint name (any LOA)."""
    return name in _ALL_JOINTS


def is_known_segment(name: str) -> bool:
    """Whether ``name`` is an HAnim 2.0 segment name or a segment alias of the tables."""
    return name in _SEGMENTS


def _segment_prefixed(stem: str) -> bool:
    return any(stem.startswith(segment + "_") for segment in _SEGMENTS)


def is_known_site(name: str) -> bool:
    """Whether ``name`` is a standard or well-formed H-Anim site name.

    Known are the sites of the tables (``sellion``, ``l_radiale``, …), the
    same with the ``_pt`` suffix, ``<segment>_tip`` (end effector) and
    ``<segment>_view`` (viewpoint) for any known segment, and ``_pt`` names
    whose stem is a segment or starts with ``<segment>_``
    (``l_hand_ring_pt``).
    """
    if not isinstance(name, str):
        return False
    if name in _TABLE_SITES:
        return True
    for suffix in ("_tip", "_view"):
        if name.endswith(suffix):
            return name[: -len(suffix)] in _SEGMENTS
    if name.endswith("_pt"):
        stem = name[:-3]
        return stem in _TABLE_SITES or stem in _SEGMENTS or _segment_prefixed(stem)
    return False


def site_kind(name: str) -> str | None:
    """What a site is for, from its name; None if it is not a known site.

    ``"end_effector"`` for ``_tip``, ``"viewpoint"`` for ``_view``,
    ``"landmark"`` for the anthropometric landmarks of the tables (with or
    without ``_pt``), ``"other"`` for the remaining ``_pt`` sites.
    :data:`USD_SITE_KINDS` gives the matching ``hanim:siteKind`` token.
    """
    if not is_known_site(name):
        return None
    if name.endswith("_tip"):
        return "end_effector"
    if name.endswith("_view"):
        return "viewpoint"
    if name in _TABLE_SITES or (name.endswith("_pt") and name[:-3] in _TABLE_SITES):
        return "landmark"
    return "other"


def segment_for_joint(name: str, loa: int | None = None) -> str | None:
    """The segment a joint moves, or None for an unknown joint.

    ``name`` may be any name :func:`canonical_joint_name` accepts. With
    ``loa`` the segment is named as in that LOA's table (None if the joint is
    not at that level); without it, as at the lowest LOA that has the joint,
    so ``l_radiocarpal`` → ``l_hand`` and ``l_talocrural`` → ``l_hindfoot``.
    """
    canonical = canonical_joint_name(name)
    if canonical is None:
        return None
    entry = joint_info(canonical, loa)
    return entry.segment if entry is not None else None


def end_effector_site(joint_name: str, loa: int | None = None) -> str:
    """The ``_tip`` end-effector site of the segment ``joint_name`` moves.

    ``skullbase`` → ``skull_tip``, ``l_radiocarpal`` → ``l_hand_tip`` (at
    LOA-1; ``l_carpal_tip`` with ``loa=2``), ``l_carpal_distal_interphalangeal_2``
    → ``l_carpal_distal_phalanx_2_tip``. Segment naming follows
    :func:`segment_for_joint`. Raises BadDataError for an unknown joint.
    """
    segment = segment_for_joint(joint_name, loa)
    if segment is None:
        where = "" if loa is None else f" at LOA-{loa}"
        raise BadDataError(f"unknown H-Anim joint {joint_name!r}{where}")
    return f"{segment}_tip"
