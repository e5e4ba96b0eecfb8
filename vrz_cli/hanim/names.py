"""H-Anim (ISO/IEC 19774-1:2019, HAnim 2.0) joint tables and joint-name mapping.

Three things live here:

* **The standard's tables** for the levels of articulation LOA 0–4: joints
  parents first, each with its parent, the segment it moves and the segment's
  sites (:func:`joints`, :func:`joint_names`). The data is generated from the
  standard's hierarchy tables by ``tools/gen_hanim_tables.py`` into
  :mod:`vrz_cli.hanim.tables`. Counts: LOA-0 1, LOA-1 18, LOA-2 71, LOA-3 94,
  LOA-4 146 joints.
* **Names**: exact HAnim 2.0 names, older HAnim 1.1/200x names
  (:func:`canonical_joint_name`), sites and their kinds (:func:`site_kind`).
* **Mapping presets** from common skeleton conventions (CMU BVH, Biovision,
  Mixamo, VRM) to H-Anim joints, convention detection, user mapping files in
  TOML, and a reference H-Anim skeleton (:func:`reference_skeleton`).

H-Anim conventions used throughout: metres, +Y up, the humanoid faces +Z and
its left side is at +X. Joint names are per LOA: the standard renames a few
segments between levels (``l_hindfoot``/``l_talus``, ``l_hand``/``l_carpal``,
``l_middistal``/``l_tarsal_proximal_phalanx``) and at LOA-4 replaces the
single toe chain ``l_tarsometatarsal`` → ``l_metatarsophalangeal`` →
``l_tarsal_interphalangeal`` by five toes whose first ray carries the same
names with ``_1`` appended.
"""

from __future__ import annotations

import logging
import math
import os
import re
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from collections.abc import Iterable, Mapping
from typing import NamedTuple

import numpy as np

from vrz_cli.hanim import tables as hanim_data
from vrz_cli.errors import BadDataError, UsageError

logger = logging.getLogger(__name__)

HANIM_VERSION = "2.0"
LEVELS_OF_ARTICULATION = (0, 1, 2, 3, 4)

#: Fraction of a skeleton's joints a preset must recognise to be detected.
DETECTION_THRESHOLD = 0.6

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
        for row in hanim_data.TABLES[loa]:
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
            for name, parent, segment, aliases, sites, _table_loa, renamed_from in hanim_data.TABLES[loa]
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


# ---------------------------------------------------------------------------
# Mapping presets
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class MappingPreset:
    """A naming convention's joints mapped to HAnim 2.0 joints.

    ``joints`` maps source joint names to exact HAnim 2.0 joint names and is
    one-to-one. ``aliases`` are other spellings of a source joint in the same
    convention (alias → key of ``joints``). ``unmapped`` are source joints the
    convention has that have no H-Anim counterpart: they are recognised (they
    count for :func:`detect_convention`) but map to ``""``.
    """

    name: str
    description: str
    joints: dict[str, str]
    aliases: dict[str, str] = field(default_factory=dict)
    unmapped: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        object.__setattr__(self, "joints", dict(self.joints))
        object.__setattr__(self, "aliases", dict(self.aliases))
        object.__setattr__(self, "unmapped", frozenset(self.unmapped))
        claimed: dict[str, str] = {}
        for source, target in self.joints.items():
            if not is_known_joint(target):
                raise BadDataError(f"mapping {self.name!r}: {source!r} maps to unknown H-Anim joint {target!r}")
            if target in claimed:
                raise BadDataError(
                    f"mapping {self.name!r}: H-Anim joint {target!r} is mapped from both "
                    f"{claimed[target]!r} and {source!r}"
                )
            claimed[target] = source
        for alias, source in self.aliases.items():
            if source not in self.joints:
                raise BadDataError(f"mapping {self.name!r}: alias {alias!r} refers to unknown source joint {source!r}")

    def entries(self) -> dict[str, str]:
        """Every recognised source spelling → H-Anim name (``""`` for unmapped ones)."""
        result = dict(self.joints)
        result.update({alias: self.joints[source] for alias, source in self.aliases.items()})
        result.update({source: "" for source in sorted(self.unmapped)})
        return result

    @cached_property
    def _matcher(self) -> _Matcher:
        return _Matcher(self.entries())


_NON_IDENTIFIER = re.compile(r"[^0-9A-Za-z_]")
_NAMESPACE = re.compile(r"^.*[:|]")
_AMBIGUOUS = object()


class _Match(NamedTuple):
    target: str
    tier: int


class _Matcher:
    """Looks source names up in a preset, from strict to lenient.

    Tier 0 is the exact name; tier 1 the name sanitised to a USD identifier
    (``mixamorig:Hips`` → ``mixamorig_Hips``); tier 2 the same, case-folded;
    tier 3 without a namespace (``mixamorig1:Hips``, ``mixamorig_Hips`` and
    ``Hips`` all become ``hips``). A lenient key two entries share is dropped
    from its tier, so fuzzy matching never guesses between them.
    """

    def __init__(self, entries: dict[str, str]):
        namespaces = sorted(
            {
                _NON_IDENTIFIER.sub("_", key.rsplit(":", 1)[0]).lower().rstrip("0123456789")
                for key in entries
                if ":" in key
            }
        )
        self._prefix = (
            re.compile("^(?:" + "|".join(re.escape(ns) for ns in namespaces) + r")\d*_") if namespaces else None
        )
        self._tiers: list[dict[str, object]] = [dict(entries), {}, {}, {}]
        for key, target in entries.items():
            for tier in (1, 2, 3):
                normalised = self._normalise(key, tier)
                known = self._tiers[tier].get(normalised)
                if known is None:
                    self._tiers[tier][normalised] = target
                elif known != target:
                    self._tiers[tier][normalised] = _AMBIGUOUS

    def _normalise(self, name: str, tier: int) -> str:
        if tier == 0:
            return name
        if tier == 3:
            name = _NAMESPACE.sub("", name)
        name = _NON_IDENTIFIER.sub("_", name)
        if tier >= 2:
            name = name.lower()
        if tier == 3 and self._prefix is not None:
            name = self._prefix.sub("", name)
        return name

    def lookup(self, name: str) -> _Match | None:
        for tier, table in enumerate(self._tiers):
            target = table.get(self._normalise(name, tier))
            if target is _AMBIGUOUS:
                continue
            if target is not None:
                return _Match(str(target), tier)
        return None


def _side_pairs(template: dict[str, str], left: str, right: str) -> dict[str, str]:
    """Expand ``{"{L}Arm": "{s}shoulder"}`` into the left and right entries."""
    result = {}
    for source, target in template.items():
        result[source.format(L=left)] = target.format(s="l_")
        result[source.format(L=right)] = target.format(s="r_")
    return result


_FINGER_TARGETS = {
    "thumb": ("{s}carpometacarpal_1", "{s}metacarpophalangeal_1", "{s}carpal_interphalangeal_1"),
    **{
        finger: (
            f"{{s}}metacarpophalangeal_{digit}",
            f"{{s}}carpal_proximal_interphalangeal_{digit}",
            f"{{s}}carpal_distal_interphalangeal_{digit}",
        )
        for finger, digit in (("index", 2), ("middle", 3), ("ring", 4), ("little", 5))
    },
}

_SPINE_NOTE = (
    "Targets come from LOA-2 wherever it has a fitting joint, so the mapped skeleton fills an "
    "LOA-2 humanoid; several source spine joints get one vertebra each."
)


def _cmu_mb() -> MappingPreset:
    joints = {
        "Hips": "humanoid_root",
        "LHipJoint": "sacroiliac",
        "LowerBack": "vl5",
        "Spine": "vl1",
        "Spine1": "vt6",
        "Neck": "vc4",
        "Neck1": "vc2",
        "Head": "skullbase",
    }
    joints.update(
        _side_pairs(
            {
                "{L}UpLeg": "{s}hip",
                "{L}Leg": "{s}knee",
                "{L}Foot": "{s}talocrural",
                "{L}ToeBase": "{s}metatarsophalangeal",
                "{L}Shoulder": "{s}sternoclavicular",
                "{L}Arm": "{s}shoulder",
                "{L}ForeArm": "{s}elbow",
                "{L}Hand": "{s}radiocarpal",
                "{L}FingerBase": "{s}carpometacarpal_2",
                "{L}HandIndex1": "{s}metacarpophalangeal_2",
            },
            "Left",
            "Right",
        )
    )
    joints.update({"LThumb": "l_carpometacarpal_1", "RThumb": "r_carpometacarpal_1"})
    return MappingPreset(
        name="cmu-mb",
        description=(
            "CMU mocap, MotionBuilder-friendly 31-joint BVH (Hips, LHipJoint, LeftUpLeg, …, LowerBack, Spine, "
            "Spine1, Neck, Neck1, Head, LeftShoulder, LeftArm, …, LThumb). Spine: LowerBack→vl5, Spine→vl1, "
            "Spine1→vt6, Neck→vc4, Neck1→vc2, Head→skullbase. LeftShoulder is the clavicle "
            "(l_sternoclavicular). LeftFingerBase and LeftHandIndex1 (LFingers in 01_01) form the index ray "
            "(l_carpometacarpal_2, l_metacarpophalangeal_2); LThumb, at the wrist, is l_carpometacarpal_1. "
            "LHipJoint and RHipJoint are fixed pelvis bones from the root to each hip (zero rotation in the "
            "CMU files); H-Anim has one pelvis joint, so LHipJoint takes sacroiliac and RHipJoint stays "
            "unmapped. " + _SPINE_NOTE
        ),
        joints=joints,
        aliases={"LFingers": "LeftHandIndex1", "RFingers": "RightHandIndex1"},
        unmapped=frozenset({"RHipJoint"}),
    )


def _cmu_3dsmax() -> MappingPreset:
    joints = {
        "Hips": "humanoid_root",
        "LHipJoint": "sacroiliac",
        "lowerback": "vl5",
        "Chest": "vl1",
        "Chest2": "vt6",
        "lowerneck": "vc4",
        "Neck": "vc2",
        "Head": "skullbase",
        "lhand": "l_carpometacarpal_2",
        "rhand": "r_carpometacarpal_2",
        "LFingers": "l_metacarpophalangeal_2",
        "RFingers": "r_metacarpophalangeal_2",
        "LThumb": "l_carpometacarpal_1",
        "RThumb": "r_carpometacarpal_1",
    }
    joints.update(
        _side_pairs(
            {
                "{L}Hip": "{s}hip",
                "{L}Knee": "{s}knee",
                "{L}Ankle": "{s}talocrural",
                "{L}Toe": "{s}metatarsophalangeal",
                "{L}Collar": "{s}sternoclavicular",
                "{L}Shoulder": "{s}shoulder",
                "{L}Elbow": "{s}elbow",
                "{L}Wrist": "{s}radiocarpal",
            },
            "Left",
            "Right",
        )
    )
    return MappingPreset(
        name="cmu-3dsmax",
        description=(
            "CMU mocap, 3dsMax-friendly 31-joint BVH (LeftHip/LeftKnee/LeftAnkle/LeftToe, lowerback, Chest, "
            "Chest2, lowerneck, Neck, Head, LeftCollar, LeftShoulder, LeftElbow, LeftWrist, lhand, LFingers, "
            "LThumb). Here LeftShoulder is the shoulder joint and LeftCollar the clavicle. Spine: "
            "lowerback→vl5, Chest→vl1, Chest2→vt6, lowerneck→vc4, Neck→vc2, Head→skullbase. lhand and "
            "LFingers form the index ray (l_carpometacarpal_2, l_metacarpophalangeal_2); LThumb is "
            "l_carpometacarpal_1. LHipJoint takes sacroiliac and RHipJoint stays unmapped, as in cmu-mb. "
            + _SPINE_NOTE
        ),
        joints=joints,
        unmapped=frozenset({"RHipJoint"}),
    )


def _biovision() -> MappingPreset:
    joints = {"Hips": "humanoid_root", "Chest": "vl5", "Neck": "vc4", "Head": "skullbase"}
    joints.update(
        _side_pairs(
            {
                "{L}UpLeg": "{s}hip",
                "{L}LowLeg": "{s}knee",
                "{L}Foot": "{s}talocrural",
                "{L}Collar": "{s}sternoclavicular",
                "{L}UpArm": "{s}shoulder",
                "{L}LowArm": "{s}elbow",
                "{L}Hand": "{s}radiocarpal",
            },
            "Left",
            "Right",
        )
    )
    aliases = {
        f"{side}{alias}": f"{side}{source}"
        for side in ("Left", "Right")
        for alias, source in (("Hip", "UpLeg"), ("Knee", "LowLeg"), ("Ankle", "Foot"))
    }
    return MappingPreset(
        name="biovision",
        description=(
            "Classic Biovision BVH: Hips, Chest, Neck, Head, LeftCollar, LeftUpArm, LeftLowArm, LeftHand, "
            "LeftUpLeg, LeftLowLeg, LeftFoot (LeftHip, LeftKnee, LeftAnkle accepted for the legs). Chest is "
            "the only spine joint and bends the whole trunk from the pelvis, so it is vl5; Neck moves the "
            "head but not the clavicles, so it is vc4."
        ),
        joints=joints,
        aliases=aliases,
    )


def _mixamo() -> MappingPreset:
    prefix = "mixamorig:"
    body = {
        "Hips": "humanoid_root",
        "Spine": "vl5",
        "Spine1": "vl1",
        "Spine2": "vt6",
        "Neck": "vc4",
        "Head": "skullbase",
    }
    body.update(
        _side_pairs(
            {
                "{L}UpLeg": "{s}hip",
                "{L}Leg": "{s}knee",
                "{L}Foot": "{s}talocrural",
                "{L}ToeBase": "{s}metatarsophalangeal",
                "{L}Shoulder": "{s}sternoclavicular",
                "{L}Arm": "{s}shoulder",
                "{L}ForeArm": "{s}elbow",
                "{L}Hand": "{s}radiocarpal",
                "{L}Eye": "{s}eyeball_joint",
            },
            "Left",
            "Right",
        )
    )
    fingers = (("Thumb", "thumb"), ("Index", "index"), ("Middle", "middle"), ("Ring", "ring"), ("Pinky", "little"))
    for side, hanim_side in (("Left", "l_"), ("Right", "r_")):
        for finger, template in fingers:
            for number, target in enumerate(_FINGER_TARGETS[template], start=1):
                body[f"{side}Hand{finger}{number}"] = target.format(s=hanim_side)
    unmapped = {"HeadTop_End", "LeftToe_End", "RightToe_End"}
    unmapped.update(
        f"{side}Hand{finger}4" for side in ("Left", "Right") for finger in ("Thumb", "Index", "Middle", "Ring", "Pinky")
    )
    return MappingPreset(
        name="mixamo",
        description=(
            "Mixamo rigs (mixamorig:Hips …; matching also accepts the names without the namespace and the "
            "sanitised mixamorig_Hips form). Spine: Spine→vl5, Spine1→vl1, Spine2→vt6, Neck→vc4, "
            "Head→skullbase; LeftShoulder is the clavicle. Fingers 1–3 are the knuckle and the two "
            "interphalangeal joints (thumb: carpometacarpal, metacarpophalangeal, interphalangeal); the *4 "
            "and *_End leaf joints are tip markers with no H-Anim joint. " + _SPINE_NOTE
        ),
        joints={prefix + source: target for source, target in body.items()},
        unmapped=frozenset(prefix + source for source in unmapped),
    )


def _vrm(version: int) -> MappingPreset:
    joints = {
        "hips": "humanoid_root",
        "spine": "vl5",
        "chest": "vl1",
        "upperChest": "vt6",
        "neck": "vc4",
        "head": "skullbase",
        "jaw": "temporomandibular",
    }
    joints.update(
        _side_pairs(
            {
                "{L}UpperLeg": "{s}hip",
                "{L}LowerLeg": "{s}knee",
                "{L}Foot": "{s}talocrural",
                "{L}Toes": "{s}metatarsophalangeal",
                "{L}Shoulder": "{s}sternoclavicular",
                "{L}UpperArm": "{s}shoulder",
                "{L}LowerArm": "{s}elbow",
                "{L}Hand": "{s}radiocarpal",
                "{L}Eye": "{s}eyeball_joint",
            },
            "left",
            "right",
        )
    )
    thumb = ("Metacarpal", "Proximal", "Distal") if version == 1 else ("Proximal", "Intermediate", "Distal")
    for side, hanim_side in (("left", "l_"), ("right", "r_")):
        for finger, template, parts in (
            ("Thumb", "thumb", thumb),
            ("Index", "index", ("Proximal", "Intermediate", "Distal")),
            ("Middle", "middle", ("Proximal", "Intermediate", "Distal")),
            ("Ring", "ring", ("Proximal", "Intermediate", "Distal")),
            ("Little", "little", ("Proximal", "Intermediate", "Distal")),
        ):
            for part, target in zip(parts, _FINGER_TARGETS[template]):
                joints[f"{side}{finger}{part}"] = target.format(s=hanim_side)
    if version == 1:
        name, thumb_text = "vrm", "VRM 1.0 (VRMC_vrm) thumb bones Metacarpal/Proximal/Distal"
    else:
        name, thumb_text = "vrm0", "VRM 0.x thumb bones Proximal/Intermediate/Distal"
    return MappingPreset(
        name=name,
        description=(
            f"VRM humanoid bone names, {thumb_text}, all 55 bones. Spine: spine→vl5, chest→vl1, "
            "upperChest→vt6, neck→vc4, head→skullbase; leftShoulder is the clavicle, leftEye "
            "l_eyeball_joint, jaw temporomandibular. The bone that starts a finger segment names the joint at "
            "its root (leftIndexProximal → l_metacarpophalangeal_2). " + _SPINE_NOTE
        ),
        joints=joints,
    )


#: Built-in mapping presets, in detection tie-break order.
PRESETS: dict[str, MappingPreset] = {
    preset.name: preset for preset in (_cmu_mb(), _cmu_3dsmax(), _biovision(), _mixamo(), _vrm(1), _vrm(0))
}


def _as_preset(mapping: MappingPreset | str | Mapping[str, str]) -> MappingPreset:
    if isinstance(mapping, MappingPreset):
        return mapping
    if isinstance(mapping, str):
        if mapping not in PRESETS:
            raise UsageError(f"unknown joint-name convention {mapping!r}; presets are {sorted(PRESETS)}")
        return PRESETS[mapping]
    return MappingPreset(name="custom", description="joint mapping given as a dictionary", joints=dict(mapping))


def map_joint_names(joint_names: Iterable[str], mapping: MappingPreset | str | Mapping[str, str]) -> tuple[str, ...]:
    """The H-Anim joint name of each source joint, ``""`` where there is none.

    The result is as long as ``joint_names`` and in the same order: joints
    are never dropped. ``mapping`` is a :class:`MappingPreset`, a preset name
    or a plain ``{source: hanim}`` dictionary. Lookup tolerates sanitised
    names (``mixamorig_Hips`` for ``mixamorig:Hips``), a missing namespace and
    other case. No H-Anim name is given twice: if several source joints
    resolve to one, the most exact match keeps it (the earliest joint among
    equals) and the others get ``""``.
    """
    preset = _as_preset(mapping)
    names = list(joint_names)
    matches = [preset._matcher.lookup(name) for name in names]
    winners: dict[str, tuple[int, int]] = {}
    for index, match in enumerate(matches):
        if match is None or not match.target:
            continue
        rank = (match.tier, index)
        if match.target not in winners or rank < winners[match.target]:
            winners[match.target] = rank
    result = []
    for index, match in enumerate(matches):
        if match is None or not match.target:
            result.append("")
        elif winners[match.target][1] == index:
            result.append(match.target)
        else:
            logger.warning(
                "joint %r also maps to H-Anim %r, already taken by %r; left unmapped",
                names[index],
                match.target,
                names[winners[match.target][1]],
            )
            result.append("")
    return tuple(result)


def detect_convention(joint_names: Iterable[str]) -> tuple[str | None, float]:
    """The preset that fits ``joint_names`` best and the fraction of joints it recognises.

    Recognised are joints the preset maps plus the ones it lists as having no
    H-Anim counterpart. Ties go to the preset with more exact (case- and
    namespace-exact) matches, then to the order of :data:`PRESETS`. Returns
    ``(None, fraction)`` when the best fraction is below
    :data:`DETECTION_THRESHOLD`.
    """
    names = list(joint_names)
    if not names:
        return None, 0.0
    best_name, best_key = None, (-1.0, -1)
    for preset in PRESETS.values():
        matches = [preset._matcher.lookup(name) for name in names]
        recognised = sum(match is not None for match in matches)
        exact = sum(match is not None and match.tier == 0 for match in matches)
        key = (recognised / len(names), exact)
        if key > best_key:
            best_name, best_key = preset.name, key
    fraction = best_key[0]
    if fraction < DETECTION_THRESHOLD:
        return None, fraction
    return best_name, fraction


# ---------------------------------------------------------------------------
# Mapping files
# ---------------------------------------------------------------------------

_TABLE_HEADER = re.compile(r"^\s*\[\s*([^\[\]]+?)\s*\]\s*(?:#.*)?$")
_TOML_ERROR_LINE = re.compile(r"at line (\d+)")
_MAPPING_FILE_KEYS = ("base", "name", "description", "joints")


def _entry_lines(text: str) -> dict[tuple[str, ...], int]:
    """Line numbers (1-based) of the top-level keys and the ``[joints]`` entries.

    tomllib reports no positions for valid documents, so each line is parsed
    on its own; that copes with quoted keys, escapes and comments. Keys are
    ``("base",)`` or ``("joints", source)``.
    """
    import tomllib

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
        except tomllib.TOMLDecodeError:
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
    entries with the same target.
    """
    import tomllib

    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as error:
        raise UsageError(f"cannot read joint mapping file: {error.strerror or error}", where=path) from error
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw[: error.start].count(b"\n") + 1
        raise BadDataError("joint mapping file is not UTF-8 text", where=path, line=line) from error
    try:
        document = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        found = getattr(error, "lineno", None)
        if found is None:
            position = _TOML_ERROR_LINE.search(str(error))
            found = int(position.group(1)) if position else None
        raise BadDataError(f"invalid TOML in joint mapping file: {error}", where=path, line=found) from error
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


# ---------------------------------------------------------------------------
# Reference skeleton
# ---------------------------------------------------------------------------


class ReferenceSite(NamedTuple):
    """A site of the reference skeleton: ``offset`` (3,) metres from joint ``joint`` (an index).

    Unpacks as ``name, joint, offset``; ``kind`` is :func:`site_kind` of the name.
    """

    name: str
    joint: int
    offset: np.ndarray

    @property
    def kind(self) -> str:
        return site_kind(self.name) or "landmark"


@dataclass(frozen=True)
class ReferenceSkeleton:
    """An H-Anim humanoid at its default pose, for one level of articulation.

    ``rest_positions`` (J, 3) are world (skel-space) joint centres in metres,
    +Y up, facing +Z, left side at +X, feet on Y = 0. ``parents`` (J,) are
    indices, -1 for ``humanoid_root``; joints are parents first in table order.
    Every joint frame is aligned with the world axes (identity rest
    rotations), so a site's ``offset`` is the same in joint-local and world
    axes.
    """

    loa: int
    joint_names: tuple[str, ...]
    parents: np.ndarray
    rest_positions: np.ndarray
    sites: tuple[ReferenceSite, ...]

    def local_translations(self) -> np.ndarray:
        """(J, 3) joint-local translations (position minus parent position), metres."""
        parent_positions = np.where(
            (self.parents >= 0)[:, None], self.rest_positions[np.maximum(self.parents, 0)], 0.0
        )
        return self.rest_positions - parent_positions

    def site_world_positions(self) -> np.ndarray:
        """(S, 3) world positions of :attr:`sites`, metres."""
        if not self.sites:
            return np.zeros((0, 3))
        joints_index = np.array([site.joint for site in self.sites], dtype=np.int64)
        offsets = np.array([site.offset for site in self.sites], dtype=np.float64)
        return self.rest_positions[joints_index] + offsets

    def height(self) -> float:
        """Standing height in metres: the highest joint or site (``skull_tip``) above the floor Y = 0."""
        points = np.concatenate((self.rest_positions, self.site_world_positions()), axis=0)
        return float(points[:, 1].max())

    def to_skeleton(self):
        """A :class:`vrz_cli.core.skeleton.Skeleton` with these joints and identity rest rotations."""
        from vrz_cli.core import quat
        from vrz_cli.core.skeleton import Skeleton

        return Skeleton(
            joint_names=self.joint_names,
            parents=self.parents,
            rest_translations=self.local_translations(),
            rest_rotations=quat.identity((len(self.joint_names),)),
        )


def _point(*values: float) -> tuple[float, float, float]:
    return tuple(round(float(value), 4) for value in values)


def _add(base: tuple[float, float, float], offset: Iterable[float]) -> tuple[float, float, float]:
    return _point(*(a + b for a, b in zip(base, offset)))


def _left_and_centre_layout() -> tuple[dict[str, tuple], dict[str, tuple], dict[str, tuple]]:
    """World positions (metres) of the centre and left joints, sites and leaf tips.

    A 1.75 m adult in the H-Anim default pose: standing upright, feet parallel
    and 0.18 m apart, arms hanging straight at the sides with the palms
    facing the thighs, thumbs forward, fingers extended and slightly curled.
    Proportions follow common anthropometric ratios (hip centre 0.52 H,
    knee 0.29 H, shoulder 0.81 H, wrist 0.49 H, foot 0.15 H, hand 0.11 H).
    Returns joint positions, site positions and tip positions keyed by the
    leaf joint that carries the tip.
    """
    joints_at: dict[str, tuple] = {}
    sites_at: dict[str, tuple] = {}
    tips_at: dict[str, tuple] = {}

    # Pelvis and spine. Vertebral joints sit behind the hip line with a
    # lumbar lordosis and thoracic kyphosis, so the spine is not a straight
    # vertical stack.
    joints_at["humanoid_root"] = _point(0.0, 0.950, 0.0)
    joints_at["sacroiliac"] = _point(0.0, 0.985, -0.055)
    lumbar = ("vl5", "vl4", "vl3", "vl2", "vl1")
    for index, name in enumerate(lumbar):
        joints_at[name] = _point(0.0, 1.020 + 0.035 * index, (-0.055, -0.045, -0.040, -0.042, -0.048)[index])
    thoracic = tuple(f"vt{number}" for number in range(12, 0, -1))
    for index, name in enumerate(thoracic):
        height = 1.190 + (1.455 - 1.190) * index / 11
        joints_at[name] = _point(0.0, height, -0.055 - 0.030 * math.sin(math.pi * index / 11))
    cervical = tuple(f"vc{number}" for number in range(7, 0, -1))
    for index, name in enumerate(cervical):
        joints_at[name] = _point(0.0, 1.478 + (1.585 - 1.478) * index / 6, -0.060 + 0.030 * index / 6)
    joints_at["skullbase"] = _point(0.0, 1.605, -0.025)
    joints_at["l_eyeball_joint"] = _point(0.032, 1.655, 0.070)
    # The eyelid turns about the eye's centre, so it shares the eyeball's
    # position (siblings, not a parent and child).
    joints_at["l_eyelid_joint"] = joints_at["l_eyeball_joint"]
    joints_at["l_eyebrow_joint"] = _point(0.034, 1.685, 0.088)
    joints_at["temporomandibular"] = _point(0.0, 1.610, 0.030)

    sites_at.update(
        {
            "skull_tip": _point(0.0, 1.750, -0.010),
            "sellion": _point(0.0, 1.665, 0.095),
            "l_infraorbitale": _point(0.032, 1.637, 0.088),
            "supramenton": _point(0.0, 1.540, 0.090),
            "l_tragion": _point(0.073, 1.640, 0.005),
            "l_gonion": _point(0.055, 1.565, 0.040),
            "nuchale": _point(0.0, 1.615, -0.095),
            "waist_preferred_post": _point(0.0, 1.070, -0.115),
            "navel": _point(0.0, 1.060, 0.110),
            "l_iliocristale": _point(0.145, 1.060, -0.010),
            "l_trochanterion": _point(0.165, 0.905, 0.0),
            "l_asis": _point(0.115, 0.990, 0.075),
            "l_psis": _point(0.045, 1.010, -0.090),
            "crotch": _point(0.0, 0.830, 0.010),
        }
    )

    # Leg.
    joints_at["l_hip"] = _point(0.090, 0.905, 0.0)
    joints_at["l_knee"] = _point(0.092, 0.500, 0.012)
    ankle = _point(0.090, 0.080, -0.020)
    joints_at["l_talocrural"] = ankle
    sites_at.update(
        {
            "l_knee_crease": _point(0.092, 0.490, -0.045),
            "l_femoral_lateral_epicn": _point(0.135, 0.505, 0.005),
            "l_femoral_medial_epicn": _point(0.050, 0.505, 0.005),
            "l_lateral_malleolus": _point(0.122, 0.072, -0.028),
            "l_medial_malleolus": _point(0.062, 0.085, -0.018),
            "l_sphyrion": _point(0.064, 0.062, -0.016),
            "l_calcaneous_post": _point(0.092, 0.035, -0.075),
        }
    )

    # Foot: hindfoot, midfoot, then five rays; the big toe (ray 1) is medial,
    # at smaller X. The LOA 1-3 single toe chain lies on ray 1, the chain
    # LOA-4 renames with "_1".
    joints_at["l_talocalcaneonavicular"] = _point(0.078, 0.068, 0.012)
    joints_at["l_calcaneuscuboid"] = _point(0.098, 0.048, -0.040)
    joints_at["l_transversetarsal"] = _point(0.110, 0.040, 0.018)
    for ray, position in zip((1, 2, 3), ((0.066, 0.058, 0.036), (0.079, 0.060, 0.034), (0.092, 0.056, 0.032))):
        joints_at[f"l_cuneonavicular_{ray}"] = _point(*position)
    tarsometatarsal = {
        1: (0.062, 0.046, 0.062),
        2: (0.078, 0.048, 0.056),
        3: (0.093, 0.045, 0.054),
        4: (0.108, 0.036, 0.050),
        5: (0.121, 0.030, 0.042),
    }
    metatarsophalangeal = {
        1: (0.058, 0.025, 0.130),
        2: (0.078, 0.022, 0.134),
        3: (0.094, 0.020, 0.127),
        4: (0.108, 0.019, 0.117),
        5: (0.121, 0.018, 0.104),
    }
    for ray in range(1, 6):
        joints_at[f"l_tarsometatarsal_{ray}"] = _point(*tarsometatarsal[ray])
        joints_at[f"l_metatarsophalangeal_{ray}"] = _point(*metatarsophalangeal[ray])
    hallux_interphalangeal = _add(metatarsophalangeal[1], (0.0, -0.005, 0.030))
    hallux_tip = _add(hallux_interphalangeal, (0.0, -0.004, 0.030))
    joints_at["l_tarsal_interphalangeal_1"] = hallux_interphalangeal
    tips_at["l_tarsal_interphalangeal_1"] = hallux_tip
    # Proximal, middle and distal phalanx lengths of toes 2-5.
    toe_lengths = {
        2: (0.020, 0.011, 0.010),
        3: (0.018, 0.010, 0.009),
        4: (0.016, 0.009, 0.008),
        5: (0.013, 0.008, 0.007),
    }
    for ray, (proximal, middle, distal) in toe_lengths.items():
        proximal_joint = _add(metatarsophalangeal[ray], (0.0, -0.003, proximal))
        distal_joint = _add(proximal_joint, (0.0, -0.003, middle))
        joints_at[f"l_tarsal_proximal_interphalangeal_{ray}"] = proximal_joint
        joints_at[f"l_tarsal_distal_interphalangeal_{ray}"] = distal_joint
        tips_at[f"l_tarsal_distal_interphalangeal_{ray}"] = _add(distal_joint, (0.0, -0.002, distal))
    joints_at["l_tarsometatarsal"] = joints_at["l_tarsometatarsal_1"]
    joints_at["l_metatarsophalangeal"] = joints_at["l_metatarsophalangeal_1"]
    joints_at["l_tarsal_interphalangeal"] = hallux_interphalangeal
    tips_at["l_tarsal_interphalangeal"] = hallux_tip
    tips_at["l_metatarsophalangeal"] = hallux_tip

    # Shoulder girdle and arm, hanging down.
    joints_at["l_sternoclavicular"] = _point(0.022, 1.432, 0.045)
    joints_at["l_acromioclavicular"] = _point(0.165, 1.455, -0.010)
    joints_at["l_shoulder"] = _point(0.185, 1.425, -0.015)
    elbow = _point(0.195, 1.110, -0.025)
    wrist = _point(0.200, 0.855, -0.005)
    joints_at["l_elbow"] = elbow
    joints_at["l_radiocarpal"] = wrist
    sites_at.update(
        {
            "l_humeral_lateral_epicn": _add(elbow, (0.030, 0.010, 0.0)),
            "l_humeral_medial_epicn": _add(elbow, (-0.035, 0.010, 0.0)),
            "l_olecranon": _add(elbow, (0.0, 0.015, -0.035)),
            "l_radiale": _add(elbow, (0.028, -0.012, 0.010)),
            "l_radial_styloid": _add(wrist, (0.002, 0.008, 0.030)),
            "l_ulnar_styloid": _add(wrist, (0.008, 0.012, -0.024)),
            "l_metacarpal_pha2": _add(wrist, (0.012, -0.098, 0.032)),
            "l_metacarpal_pha5": _add(wrist, (0.010, -0.090, -0.037)),
        }
    )

    # Hand: the palm faces -X (the thigh), fingers point down (-Y), the thumb
    # forward (+Z); the index ray is in front, the little finger behind.
    midcarpal = {
        "l_midcarpal_1": (-0.006, -0.022, 0.024),
        "l_midcarpal_2": (0.0, -0.024, 0.012),
        "l_midcarpal_3": (0.0, -0.026, 0.0),
        "l_midcarpal_4_5": (0.0, -0.024, -0.014),
    }
    for name, offset in midcarpal.items():
        joints_at[name] = _add(wrist, offset)
    carpometacarpal = {
        1: (-0.010, -0.038, 0.032),
        2: (0.0, -0.045, 0.016),
        3: (0.0, -0.047, 0.003),
        4: (0.0, -0.045, -0.010),
        5: (0.0, -0.042, -0.021),
    }
    metacarpophalangeal = {
        1: (-0.022, -0.070, 0.052),
        2: (0.0, -0.100, 0.024),
        3: (0.0, -0.104, 0.005),
        4: (0.0, -0.100, -0.013),
        5: (0.0, -0.092, -0.029),
    }
    for digit in range(1, 6):
        joints_at[f"l_carpometacarpal_{digit}"] = _add(wrist, carpometacarpal[digit])
        joints_at[f"l_metacarpophalangeal_{digit}"] = _add(wrist, metacarpophalangeal[digit])
    thumb_interphalangeal = _add(joints_at["l_metacarpophalangeal_1"], (-0.006, -0.024, 0.020))
    joints_at["l_carpal_interphalangeal_1"] = thumb_interphalangeal
    tips_at["l_carpal_interphalangeal_1"] = _add(thumb_interphalangeal, (-0.004, -0.020, 0.017))
    # Proximal, middle and distal phalanx lengths of fingers 2-5.
    phalanx_lengths = {
        2: (0.043, 0.025, 0.020),
        3: (0.047, 0.029, 0.021),
        4: (0.044, 0.027, 0.021),
        5: (0.034, 0.019, 0.018),
    }
    for digit, (proximal, middle, distal) in phalanx_lengths.items():
        # A relaxed hand: each phalanx tilts a little towards the palm.
        proximal_joint = _add(joints_at[f"l_metacarpophalangeal_{digit}"], (-0.08 * proximal, -proximal, 0.0))
        distal_joint = _add(proximal_joint, (-0.15 * middle, -middle, 0.0))
        joints_at[f"l_carpal_proximal_interphalangeal_{digit}"] = proximal_joint
        joints_at[f"l_carpal_distal_interphalangeal_{digit}"] = distal_joint
        tips_at[f"l_carpal_distal_interphalangeal_{digit}"] = _add(distal_joint, (-0.2 * distal, -distal, 0.0))
    tips_at["l_radiocarpal"] = tips_at["l_carpal_distal_interphalangeal_3"]
    return joints_at, sites_at, tips_at


def _mirrored(positions: dict[str, tuple]) -> dict[str, tuple]:
    """Add the right side (``r_``) as the mirror image of the left across X = 0."""
    result = dict(positions)
    for name, (x, y, z) in positions.items():
        if name.startswith("l_"):
            result["r_" + name[2:]] = _point(-x, y, z)
    return result


def _layout() -> tuple[dict[str, tuple], dict[str, tuple], dict[str, tuple]]:
    joints_at, sites_at, tips_at = _left_and_centre_layout()
    return _mirrored(joints_at), _mirrored(sites_at), _mirrored(tips_at)


_JOINT_POSITIONS, _SITE_POSITIONS, _TIP_POSITIONS = _layout()


def reference_skeleton(loa: int) -> ReferenceSkeleton:
    """The H-Anim skeleton of one LOA (0–4) at the default pose, in metres.

    Pose: a 1.75 m adult standing upright facing +Z, +Y up, left side at +X,
    feet flat on Y = 0 and parallel, arms hanging straight at the sides with
    the palms facing the thighs and the thumbs forward (the H-Anim default
    pose). A joint has the same position at every LOA; the LOA-1..3 toe chain
    lies on the big toe's ray, where LOA-4 puts its ``_1`` joints.

    ``sites`` are the standard sites each LOA table lists, plus one ``_tip``
    end effector (named by :func:`end_effector_site`) for every leaf joint of
    the limbs: finger tips, toe tips, and at LOA-1 the hand and foot. Head
    leaves (eyes, brows, jaw) get none. No parent and child share a position;
    the eyelid and eyeball joints, siblings, share the eye's centre.
    """
    table = joints(loa)
    names = tuple(joint.name for joint in table)
    index_of = {name: index for index, name in enumerate(names)}
    parents = np.array([index_of[joint.parent] if joint.parent else -1 for joint in table], dtype=np.int64)
    positions = np.array([_JOINT_POSITIONS[name] for name in names], dtype=np.float64)
    children = {joint.parent for joint in table if joint.parent}
    head_parts = {joint.name for joint in table if joint.parent == "skullbase"}
    sites: list[ReferenceSite] = []
    for index, joint in enumerate(table):
        for site in joint.sites:
            offset = np.asarray(_SITE_POSITIONS[site], dtype=np.float64) - positions[index]
            sites.append(ReferenceSite(site, index, offset))
        is_limb_leaf = joint.name not in children and joint.name not in head_parts and joint.parent is not None
        tip = f"{joint.segment}_tip"
        if is_limb_leaf and tip not in joint.sites and joint.name in _TIP_POSITIONS:
            offset = np.asarray(_TIP_POSITIONS[joint.name], dtype=np.float64) - positions[index]
            sites.append(ReferenceSite(tip, index, offset))
    return ReferenceSkeleton(
        loa=int(loa), joint_names=names, parents=parents, rest_positions=positions, sites=tuple(sites)
    )
