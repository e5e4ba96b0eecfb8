"""Name hints for the structural recogniser: side and body-part tokens in joint names.

Names only break ties and check the structure (:mod:`vrz_cli.hanim.recognise`);
nothing is mapped from a name alone. A name is split into lower-case tokens
after dropping namespaces (``mixamorig:``, ``Armature|``) and common rig
prefixes (``Bip01 ``, ``CC_Base_``, ``DEF-``), at separators (space ``_ . - :
|``) and camel-case humps (``LeftUpLeg`` → ``left up leg``, ``lThigh`` → ``l
thigh``), so matching is case- and separator-insensitive.
"""

from __future__ import annotations

import re
from functools import lru_cache

_NAMESPACE = re.compile(r"^.*[:|]")
_PREFIXES = re.compile(r"^(?:bip\d*|cc_base|def|org|mch|b|jnt)[ _.\-]+", re.IGNORECASE)
_CAMEL = re.compile(r"[A-Z]+(?=[A-Z][a-z])|[A-Z]?[a-z]+|[A-Z]+|\d+")
_SEPARATORS = re.compile(r"[\s_.\-:|]+")

_LEFT = frozenset({"l", "left", "lft", "lt"})
_RIGHT = frozenset({"r", "right", "rgt", "rt"})

#: Body-part token → part kind. Kinds: pelvis spine neck head clavicle upperarm forearm hand
#: thigh shin foot toe finger thumb eye jaw helper.
_PARTS = {
    **dict.fromkeys(("hips", "hip", "pelvis", "root", "cog", "hipjoint"), "pelvis"),
    **dict.fromkeys(("spine", "chest", "abdomen", "torso", "back", "lowerback", "waist", "upperchest", "belly",
                     "abdomen2", "chest2", "lowerback", "body"), "spine"),
    **dict.fromkeys(("neck", "lowerneck", "upperneck"), "neck"),
    **dict.fromkeys(("head", "skull"), "head"),
    **dict.fromkeys(("collar", "clavicle", "clav", "scapula"), "clavicle"),
    **dict.fromkeys(("shldr", "upperarm", "uparm", "humerus", "bicep"), "upperarm"),
    **dict.fromkeys(("forearm", "lowerarm", "lowarm", "elbow", "ulna", "radius"), "forearm"),
    **dict.fromkeys(("hand", "wrist", "palm", "carpal"), "hand"),
    **dict.fromkeys(("thigh", "upleg", "upperleg", "femur"), "thigh"),
    **dict.fromkeys(("shin", "calf", "lowerleg", "lowleg", "knee", "tibia", "crus"), "shin"),
    **dict.fromkeys(("foot", "ankle", "heel"), "foot"),
    **dict.fromkeys(("toe", "toes", "toebase", "ball"), "toe"),
    **dict.fromkeys(("index", "middle", "mid", "ring", "pinky", "little", "finger", "fingers", "fingerbase"), "finger"),
    **dict.fromkeys(("thumb",), "thumb"),
    **dict.fromkeys(("eye", "eyeball"), "eye"),
    **dict.fromkeys(("jaw", "chin"), "jaw"),
    **dict.fromkeys(("twist", "roll", "helper", "ik", "pole", "poletarget", "target", "ctrl", "control", "nub", "end",
                     "tip", "top", "null", "dummy", "prop", "weapon", "tail", "ponytail", "hair", "skirt", "cape",
                     "breast", "bust", "reference", "armature", "ref", "share", "effector"), "helper"),
}
# Two-token parts: "up leg", "upper arm", … (the camel-case split separates them).
_PAIRS = {("up", "leg"): "thigh", ("upper", "leg"): "thigh", ("low", "leg"): "shin", ("lower", "leg"): "shin",
          ("up", "arm"): "upperarm", ("upper", "arm"): "upperarm", ("low", "arm"): "forearm",
          ("lower", "arm"): "forearm", ("fore", "arm"): "forearm", ("toe", "base"): "toe", ("lower", "back"): "spine",
          ("upper", "chest"): "spine", ("hip", "joint"): "pelvis", ("finger", "base"): "finger",
          ("head", "top"): "helper", ("pole", "target"): "helper"}


@lru_cache(maxsize=8192)
def tokens(name: str) -> tuple[str, ...]:
    """Lower-case tokens of a joint name, namespace and rig prefix dropped."""
    stripped = _NAMESPACE.sub("", name) or name
    stripped = _PREFIXES.sub("", stripped, count=1) or stripped
    parts: list[str] = []
    for chunk in _SEPARATORS.split(stripped):
        parts.extend(match.group(0).lower() for match in _CAMEL.finditer(chunk))
    return tuple(parts)


@lru_cache(maxsize=8192)
def side(name: str) -> str:
    """``"left"``, ``"right"`` or ``""``: the side a name states (``LeftArm``, ``arm.L``, ``lShldr``,
    ``Bip01 R Foot``)."""
    found = {("left" if token in _LEFT else "right") for token in tokens(name) if token in _LEFT or token in _RIGHT}
    return found.pop() if len(found) == 1 else ""


@lru_cache(maxsize=8192)
def part(name: str) -> str:
    """The body part a name states (see ``_PARTS``), ``"helper"`` for twist/IK/end markers, ``""`` when none."""
    words = [token for token in tokens(name) if token not in _LEFT and token not in _RIGHT and not token.isdigit()]
    found = []
    index = 0
    while index < len(words):
        pair = tuple(words[index:index + 2])
        if pair in _PAIRS:
            found.append(_PAIRS[pair])
            index += 2
            continue
        if words[index] in _PARTS:
            found.append(_PARTS[words[index]])
        elif words[index] in ("leg",):
            found.append("shin")
        elif words[index] in ("arm", "shoulder"):
            found.append("upperarm" if words[index] == "arm" else "clavicle")
        index += 1
    if "helper" in found:
        return "helper"
    return found[-1] if found else ""


def is_marker_name(name: str) -> bool:
    """The name says end marker, twist, IK or control (``HeadTop_End``, ``LeftToe_End``, ``thigh_twist_01``)."""
    return part(name) == "helper"
