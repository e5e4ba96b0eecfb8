"""Structure of a joint tree for the H-Anim recogniser: branches, symmetric limb pairs, limb chains.

Everything here is pose-free except bone lengths: the tree is treated as
undirected, so a skeleton rooted at a helper joint, at the chest or at a
foot has the same branches. A *branch* of joint ``v`` through neighbour ``u``
is the part of the tree reached from ``v`` over ``u``; its *reach* is the
longest path (metres) from ``v`` into it, end sites included. Limbs are
found as *twins*: two branches of one joint with matching reach and size
(the legs at the pelvis, the arms at the chest). Pure Python over lists, so
a 100-joint skeleton takes well under a millisecond.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Twin pairs shorter than this fraction of the longest pair are not limbs (fingers, eyes).
LIMB_FRACTION = 0.3
#: Twins: the shorter branch's reach and size at least these fractions of the longer's.
TWIN_REACH = 0.72
TWIN_SIZE = 0.6
#: Twins: this many bones along each main line must match in length (within 20 %).
TWIN_BONES = 4
#: At most this many twin pairs are kept (the longest).
MAX_TWINS = 10
#: A limb chain is searched over at most this many joints (bounded time on pathological inputs).
MAX_CHAIN = 24
#: Joints a limb chain may have before its first long bone (pelvis bones, clavicle, scapula, helpers).
MAX_BEFORE = 4


@dataclass(frozen=True)
class Tree:
    """An undirected view of a joint forest: neighbours, bone lengths (metres), end-site lengths."""

    parents: tuple[int, ...]
    neighbours: tuple[tuple[int, ...], ...]
    lengths: tuple[float, ...]          # bone length joint → parent (0 for roots)
    tip_lengths: tuple[float, ...]      # end-site length (0 when none)

    def edge(self, a: int, b: int) -> float:
        return self.lengths[a] if self.parents[a] == b else self.lengths[b]


def build_tree(parents, positions, tip_lengths=None) -> Tree:
    """The tree of ``parents`` (index lists, -1 for roots) with bone lengths from ``positions`` (J, 3)."""
    count = len(parents)
    neighbours: list[list[int]] = [[] for _ in range(count)]
    lengths = [0.0] * count
    for joint, parent in enumerate(parents):
        if parent >= 0:
            neighbours[joint].append(parent)
            neighbours[parent].append(joint)
            a, b = positions[joint], positions[parent]
            lengths[joint] = math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)
    tips = [0.0] * count if tip_lengths is None else [float(value) for value in tip_lengths]
    return Tree(tuple(int(p) for p in parents), tuple(tuple(n) for n in neighbours), tuple(lengths), tuple(tips))


def component_of(tree: Tree, start: int) -> list[int]:
    """The joints connected to ``start``."""
    seen = {start}
    stack = [start]
    while stack:
        joint = stack.pop()
        for other in tree.neighbours[joint]:
            if other not in seen:
                seen.add(other)
                stack.append(other)
    return sorted(seen)


class Branches:
    """Reach, size and the first step of the longest path for every directed edge ``v → u``.

    Computed by two passes over a rooting of each component (children first,
    then the parent side), so all of it is linear in the joint count.
    """

    def __init__(self, tree: Tree, joints: list[int]):
        self.tree = tree
        root = joints[0]
        order, parent_of = [root], {root: -1}
        for joint in order:
            for other in tree.neighbours[joint]:
                if other != parent_of[joint]:
                    parent_of[other] = joint
                    order.append(other)
        self.total = len(order)
        # down[u]: longest path from u into its own subtree; size_down[u]: subtree size.
        down = {joint: tree.tip_lengths[joint] for joint in order}
        size_down = dict.fromkeys(order, 1)
        for joint in reversed(order):
            parent = parent_of[joint]
            if parent >= 0:
                size_down[parent] += size_down[joint]
                value = tree.edge(joint, parent) + down[joint]
                if value > down[parent]:
                    down[parent] = value
        # up[u]: longest path from u into the part of the tree above it (through its parent).
        up = dict.fromkeys(order, 0.0)
        for joint in order:
            children = [c for c in tree.neighbours[joint] if c != parent_of[joint]]
            best = [(up[joint] if parent_of[joint] >= 0 else 0.0, -1), (tree.tip_lengths[joint], -1)]
            for child in children:
                best.append((tree.edge(child, joint) + down[child], child))
            best.sort(reverse=True)
            for child in children:
                other = best[0][0] if best[0][1] != child else best[1][0]
                up[child] = tree.edge(child, joint) + other
        self._parent_of, self._down, self._up, self._size_down = parent_of, down, up, size_down
        self._lines: dict = {}

    def reach(self, v: int, u: int) -> float:
        """Longest path from ``v`` through neighbour ``u`` (bone ``v–u`` included)."""
        if self._parent_of.get(u) == v:
            return self.tree.edge(u, v) + self._down[u]
        return self._up[v]

    def size(self, v: int, u: int) -> int:
        """Joints in the branch of ``v`` through ``u``."""
        if self._parent_of.get(u) == v:
            return self._size_down[u]
        return self.total - self._size_down[v]

    def main_line(self, v: int, u: int, markers=frozenset()) -> list[int]:
        """The joints along the longest path from ``v`` through ``u`` (``u`` first), at most :data:`MAX_CHAIN`.

        At each joint the path goes on to the neighbour with the longest
        reach; ``markers`` (end markers, twist bones) are not followed.
        """
        key = (v, u, markers)
        cached = self._lines.get(key)
        if cached is not None:
            return list(cached)
        line = [u]
        previous, joint = v, u
        while len(line) < MAX_CHAIN:
            options = [(self.reach(joint, other), other) for other in self.tree.neighbours[joint]
                       if other != previous and other not in markers]
            if not options:
                break
            reach, other = max(options)
            if reach <= 0.0:
                break
            previous, joint = joint, other
            line.append(joint)
        self._lines[key] = tuple(line)
        return line

    def joints_beyond(self, v: int, u: int) -> list[int]:
        """Every joint of the branch of ``v`` through ``u``."""
        seen, stack = {v, u}, [u]
        result = [u]
        while stack:
            joint = stack.pop()
            for other in self.tree.neighbours[joint]:
                if other not in seen:
                    seen.add(other)
                    result.append(other)
                    stack.append(other)
        return result


@dataclass(frozen=True)
class Twins:
    """Two matching branches of ``fork``: through ``first`` and ``second``, ``reach`` metres (the mean)."""

    fork: int
    first: int
    second: int
    reach: float


def find_twins(branches: Branches, joints: list[int]) -> list[Twins]:
    """Pairs of branches of one joint with matching reach and size, longest first.

    Only pairs at least :data:`LIMB_FRACTION` as long as the longest pair
    count: fingers and eyes are twins too, but not limbs. (The tree's
    diameter is no measure: a helper root may sit metres from the body.)
    """
    tree = branches.tree
    found = []
    for v in joints:
        if len(tree.neighbours[v]) < 3:
            # A limb fork has the two limbs and the rest of the body.
            continue
        options = [(branches.reach(v, u), branches.size(v, u), u) for u in tree.neighbours[v]]
        limbs = [item for item in options if item[0] > 0.0 and item[1] >= 2]
        if len(limbs) > 12:
            # A joint with dozens of limb-like branches (hair, cloth) is no limb fork; keep the longest.
            limbs = sorted(limbs, reverse=True)[:12]
        for i in range(len(limbs)):
            for j in range(i + 1, len(limbs)):
                (r1, s1, u1), (r2, s2, u2) = limbs[i], limbs[j]
                if min(r1, r2) / max(r1, r2) >= TWIN_REACH and min(s1, s2) / max(s1, s2) >= TWIN_SIZE:
                    # Two branches holding most of the tree are the two halves of the body, not limbs.
                    if s1 + s2 <= 0.8 * branches.total and _same_bones(branches, v, u1, u2, max(r1, r2)):
                        found.append(Twins(v, u1, u2, (r1 + r2) / 2))
    if not found:
        return []
    longest = max(twins.reach for twins in found)
    found = [twins for twins in found if twins.reach >= LIMB_FRACTION * longest]
    found.sort(key=lambda twins: -twins.reach)
    # Twins inside a longer pair's branches are its fingers or toes, not limbs of their own.
    inside: set[int] = set()
    kept = []
    for twins in found:
        if twins.fork in inside:
            continue
        kept.append(twins)
        if len(kept) >= MAX_TWINS:
            break
        for first in (twins.first, twins.second):
            inside.update(branches.joints_beyond(twins.fork, first))
    return kept


def _same_bones(branches: Branches, v: int, u1: int, u2: int, reach: float) -> bool:
    """Whether the first bones along the two branches' main lines match in length (mirror limbs do)."""
    tree = branches.tree
    first = cumulative(tree, v, branches.main_line(v, u1)[:TWIN_BONES])
    second = cumulative(tree, v, branches.main_line(v, u2)[:TWIN_BONES])
    for a, b in zip(first, second):
        if abs(a - b) > 0.2 * max(a, b) + 0.03 * reach:
            return False
    return True


def path_between(tree: Tree, start: int, goal: int) -> list[int] | None:
    """The joints from ``start`` to ``goal`` inclusive (None when not connected)."""
    previous = {start: -1}
    stack = [start]
    while stack:
        joint = stack.pop()
        if joint == goal:
            break
        for other in tree.neighbours[joint]:
            if other not in previous:
                previous[other] = joint
                stack.append(other)
    if goal not in previous:
        return None
    path = [goal]
    while path[-1] != start:
        path.append(previous[path[-1]])
    return path[::-1]


def cumulative(tree: Tree, fork: int, line: list[int]) -> list[float]:
    """Distance along ``line`` from ``fork`` to each joint (metres)."""
    total, result, previous = 0.0, [], fork
    for joint in line:
        total += tree.edge(joint, previous)
        result.append(total)
        previous = joint
    return result


@dataclass(frozen=True)
class LimbFit:
    """Three joints of a limb chain (indices into the chain): root, middle, end; ``cost`` ≥ 0, lower is better."""

    root: int
    middle: int
    end: int
    cost: float


def fan_index(branches: Branches, fork: int, line: list[int], markers=frozenset()) -> int | None:
    """The first joint of ``line`` where three or more branches of two or more joints go on (a hand's
    fingers, a foot's toes), as an index into ``line``; None when there is none."""
    previous = fork
    for index, joint in enumerate(line):
        onward = [u for u in branches.tree.neighbours[joint] if u != previous and u not in markers]
        if sum(1 for u in onward if branches.size(joint, u) >= 2) >= 3:
            return index
        previous = joint
    return None


def limb_costs(tree: Tree, fork: int, line: list[int], *, ratio: float, end_ratio: float,
               fan: int | None = None) -> dict[tuple[int, int, int], float]:
    """Cost of every (root, middle, end) reading of a limb's main line (indices into ``line``); see :func:`fit_limb`.

    With ``fan`` (:func:`fan_index`) the limb ends at the fan or the joint after it: the fingers do not
    start before the wrist.
    """
    along = cumulative(tree, fork, line)
    last = len(line) - 1
    end_length = along[last] + tree.tip_lengths[line[last]]
    costs = {}
    for root in range(0, min(last, MAX_BEFORE) + 1):
        for middle in range(root + 1, last + 1):
            upper = along[middle] - along[root]
            if upper <= 0.0:
                continue
            if fan is not None and middle > fan:
                break
            for end in range(middle + 1, last + 1 if fan is None else min(last, fan + 1) + 1):
                lower = along[end] - along[middle]
                if lower <= 0.0:
                    continue
                rest = end_length - along[end]
                # The bone from the fork to the limb's first joint is the attachment, not part of the limb.
                before = along[root] - along[0]
                cost = (math.log(upper / lower / ratio) / 0.2) ** 2
                cost += (before / upper / 0.8) ** 2
                if rest > 0.0:
                    cost += (math.log((rest + 0.05 * lower) / (end_ratio * lower)) / 1.0) ** 2
                else:
                    # The chain ends at this joint (no hand or foot bone in the tree): allowed, but a
                    # fit that keeps a joint for the end is better.
                    cost += 4.0
                # The lower long bone does not end in a short stub (a carpal after the wrist, a zero
                # offset) and the upper one does not start with a zero-length joint.
                if (along[root + 1] - along[root]) < 0.05 * upper:
                    cost += 2.0
                if (along[end] - along[end - 1]) < 0.3 * lower:
                    cost += 2.0
                costs[(root, middle, end)] = cost + 1e-6 * ((last - root) + middle + end)
    return costs


def _two_joints(tree: Tree, fork: int, line: list[int]) -> LimbFit | None:
    """Only two joints (hip and knee, no foot in the chain): the upper bone alone."""
    along = cumulative(tree, fork, line)
    for root in range(len(line) - 2, -1, -1):
        if along[root + 1] - along[root] > 0.0:
            return LimbFit(root, root + 1, -1, 4.0)
    return None


def fit_limb(tree: Tree, fork: int, line: list[int], *, ratio: float, end_ratio: float,
             fan: int | None = None) -> LimbFit | None:
    """The hip–knee–ankle (or shoulder–elbow–wrist) of a limb's main line.

    The two long bones of a limb come one after the other with lengths near
    ``ratio`` (upper / lower: thigh/shin, upper arm/forearm); what comes
    before them (pelvis bones, clavicles) is short next to the upper bone and
    what comes after (foot, hand) is about ``end_ratio`` of the lower bone.
    Twist joints inside a long bone only split it, so they never fit better.
    Ties go to the last root and the first middle and end (zero-length
    joints in a row, as in CMU files).
    """
    costs = limb_costs(tree, fork, line, ratio=ratio, end_ratio=end_ratio, fan=fan)
    if not costs:
        return _two_joints(tree, fork, line)
    (root, middle, end), cost = min(costs.items(), key=lambda item: item[1])
    return LimbFit(root, middle, end, cost)


def fit_pair(tree: Tree, fork: int, lines, *, ratio: float, end_ratio: float,
             fans=(None, None)) -> tuple[LimbFit | None, LimbFit | None]:
    """:func:`fit_limb` of two mirror limbs, read alike when their chains have the same joints.

    A rest pose need not be symmetric (one arm raised, a longer twist bone on
    one side); the reading both chains share with the least summed cost keeps
    left and right named the same way.
    """
    first, second = (limb_costs(tree, fork, line, ratio=ratio, end_ratio=end_ratio, fan=fan)
                     for line, fan in zip(lines, fans))
    shared = set(first) & set(second) if len(lines[0]) == len(lines[1]) else set()
    if not shared:
        return (fit_limb(tree, fork, lines[0], ratio=ratio, end_ratio=end_ratio, fan=fans[0]),
                fit_limb(tree, fork, lines[1], ratio=ratio, end_ratio=end_ratio, fan=fans[1]))
    key = min(shared, key=lambda item: first[item] + second[item])
    return LimbFit(*key, first[key]), LimbFit(*key, second[key])
