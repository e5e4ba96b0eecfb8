"""Helpers for the H-Anim tests: table ancestry, BVH hierarchies, hierarchy consistency of a mapping."""

from __future__ import annotations

import re
from pathlib import Path

from vrz_cli import hanim

EXPECTED_COUNTS = {0: 1, 1: 18, 2: 71, 3: 94, 4: 146}
LOAS = list(EXPECTED_COUNTS)

# Real BVH files and the convention each one uses. sinusoidal.bvh and
# usdBVHAnim_test_bvh.bvh are synthetic rigs (base/child1…, Root/Foo).
BVH_CONVENTIONS = {
    "01_01.bvh": "cmu-mb",
    "35_17.bvh": "cmu-mb",
    "35_01_first210.bvh": "cmu-mb",
    **{f"cmu16/16_{take}.bvh": "cmu-mb" for take in ("23", "27", "34", "41", "43", "50", "57")},
    "131_01.bvh": "cmu-3dsmax",
    "131_02.bvh": "cmu-3dsmax",
    "131_03.bvh": "cmu-3dsmax",
    "bvhio_example.bvh": "biovision",
}
SYNTHETIC_BVH = ("sinusoidal.bvh", "usdBVHAnim_test_bvh.bvh")

_JOINT_LINE = re.compile(r"^\s*(ROOT|JOINT)\s+(\S+)", re.MULTILINE)


def bvh_hierarchy(path: Path) -> tuple[list[str], list[int]]:
    """Joint names (ROOT/JOINT lines) and parent indices from a BVH header."""
    text = path.read_text(encoding="latin-1").split("MOTION")[0]
    names: list[str] = []
    parents: list[int] = []
    stack: list[int | None] = []
    pending: int | None = None
    for token in re.findall(r"ROOT\s+\S+|JOINT\s+\S+|End Site|\{|\}", text):
        if token == "{":
            stack.append(pending)
            pending = None
        elif token == "}":
            stack.pop()
        elif token == "End Site":
            pending = None
        else:
            names.append(token.split()[1])
            enclosing = [index for index in stack if index is not None]
            parents.append(enclosing[-1] if enclosing else -1)
            pending = len(names) - 1
    regex_names = [match.group(2) for match in _JOINT_LINE.finditer(text)]
    assert regex_names == names
    return names, parents


def require(path: Path) -> Path:
    """``path``; a missing test data file fails the test (see ``support.tools``: data never skip)."""
    from support.tools import require_data

    return require_data(path)


def table_parents(loa: int) -> dict[str, str | None]:
    return {joint.name: joint.parent for joint in hanim.joints(loa)}


def hanim_ancestors(name: str, loa: int) -> list[str]:
    parents = table_parents(loa)
    result = []
    current = parents.get(name)
    while current is not None:
        result.append(current)
        current = parents[current]
    return result


def is_hanim_ancestor(ancestor: str, descendant: str) -> bool:
    """Whether ``ancestor`` is above ``descendant`` in some LOA table that has both."""
    for loa in LOAS:
        names = set(hanim.joint_names(loa))
        if ancestor in names and descendant in names:
            return ancestor in hanim_ancestors(descendant, loa)
    return False


def assert_hierarchy_consistent(names: list[str], parents: list[int], targets: tuple[str, ...]) -> None:
    """Each mapped joint's nearest mapped source ancestor maps to an H-Anim ancestor of it."""
    for index, target in enumerate(targets):
        if not target:
            continue
        ancestor = parents[index]
        while ancestor >= 0 and not targets[ancestor]:
            ancestor = parents[ancestor]
        if ancestor >= 0:
            assert is_hanim_ancestor(targets[ancestor], target), (names[index], target, targets[ancestor])
    # The converse: an H-Anim ancestor comes from a source ancestor. The one
    # documented exception is CMU's LHipJoint, a left-leg bone given the
    # pelvis joint sacroiliac, which is above both hips.
    source_ancestors = []
    for index in range(len(names)):
        chain, current = set(), parents[index]
        while current >= 0:
            chain.add(current)
            current = parents[current]
        source_ancestors.append(chain)
    for upper, upper_target in enumerate(targets):
        for lower, lower_target in enumerate(targets):
            if not upper_target or not lower_target or upper == lower:
                continue
            if is_hanim_ancestor(upper_target, lower_target) and upper not in source_ancestors[lower]:
                assert (names[upper], upper_target) == ("LHipJoint", "sacroiliac"), (names[upper], names[lower])


def mirror(name: str | None) -> str | None:
    if name is None:
        return None
    if name.startswith("l_"):
        return "r_" + name[2:]
    if name.startswith("r_"):
        return "l_" + name[2:]
    return name
