"""Naming presets: common skeleton conventions mapped to HAnim 2.0 joints.

:data:`PRESETS` holds the built-in conventions (CMU BVH in its MotionBuilder
and 3dsMax flavours, Biovision, Mixamo, VRM 1.0 and VRM 0.x), keyed by name
in detection tie-break order; :func:`preset_names` lists them for choice
lists. :func:`map_joint_names` names a skeleton's joints with a preset, a
mapping file (:func:`~vrz_cli.hanim.mapping_file.load_mapping_file`) or a plain dictionary, and
:func:`detect_convention` picks the preset that fits a skeleton best. When none
fits, the importers name the joints by the skeleton's structure instead
(:func:`vrz_cli.hanim.recognise.with_structure`): presets first, then the recogniser.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.hanim.names import is_known_joint

logger = logging.getLogger(__name__)

#: Fraction of a skeleton's joints a preset must recognise to be detected.
DETECTION_THRESHOLD = 0.6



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


def preset_names() -> tuple[str, ...]:
    """The names of the built-in presets, in :data:`PRESETS` order (for choice lists)."""
    return tuple(PRESETS)


def preset(name: str) -> MappingPreset:
    """The built-in preset called ``name``; UsageError naming the presets if there is none."""
    if name not in PRESETS:
        raise UsageError(f"unknown joint-name convention {name!r}; presets are {sorted(PRESETS)}")
    return PRESETS[name]


def _as_preset(mapping: MappingPreset | str | Mapping[str, str]) -> MappingPreset:
    if isinstance(mapping, MappingPreset):
        return mapping
    if isinstance(mapping, str):
        return preset(mapping)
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
