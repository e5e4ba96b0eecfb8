"""The skeleton of a glTF character: node graph, node TRS, skins, the joint set and how scales are pushed down.

Spaces: node TRS are glTF node-local (metres, quaternions x, y, z, w); the
joint set is the union of all skins, the VRM humanoid-bone nodes and the
nodes that carry rigid meshes, with the nodes between joints, parents first
(see :mod:`vrz_cli.io.gltf.character`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton, decompose_matrices, depth_levels, trs_matrices
from vrz_cli.errors import BadDataError, ParseError
from vrz_cli.io.gltf.fields import float_accessor, json_array, json_index, json_numbers, json_object
from vrz_cli.io.gltf.read import GltfDocument, json_pointer

logger = logging.getLogger(__name__)

__all__ = ["ScalePlan", "animated_scales", "joint_names_of", "leaf_tips", "node_graph", "node_trs", "read_skins", "scale_plan",
           "select_joint_nodes"]


MAX_JOINTS = 1 << 20


# Relative spread under which a scale counts as uniform / constant.
_UNIFORM_TOLERANCE = 1e-5


def node_graph(doc: GltfDocument) -> tuple[list[dict], np.ndarray, list[int]]:
    """Nodes, the parent of each (-1 for roots) and all nodes in parents-first order."""
    source = doc.source
    nodes = json_array(doc.json, "nodes", source)
    parents = np.full(len(nodes), -1, dtype=np.int64)
    for index, node in enumerate(nodes):
        node = json_object(node, json_pointer(source, "nodes", index))
        children = node.get("children", [])
        if not isinstance(children, list):
            raise ParseError("node children must be an array", where=json_pointer(source, "nodes", index, "children"))
        for position, child in enumerate(children):
            child = json_index(child, len(nodes), "node", json_pointer(source, "nodes", index, "children", position))
            if parents[child] >= 0 or child == index:
                raise ParseError(f"node {child} has more than one parent (or is its own child)",
                                 where=json_pointer(source, "nodes", index, "children", position))
            parents[child] = index
    order: list[int] = []
    scene_roots: list[int] = []
    for scene in json_array(doc.json, "scenes", source):
        if isinstance(scene, dict) and isinstance(scene.get("nodes"), list):
            scene_roots += [node for node in scene["nodes"] if isinstance(node, int) and 0 <= node < len(nodes)]
    roots = list(dict.fromkeys([node for node in scene_roots if parents[node] < 0] + [i for i in range(len(nodes)) if parents[i] < 0]))
    seen = np.zeros(len(nodes), dtype=bool)
    stack = list(reversed(roots))
    while stack:
        index = stack.pop()
        if seen[index]:
            continue
        seen[index] = True
        order.append(index)
        stack.extend(reversed([child for child in nodes[index].get("children", [])]))
    if not np.all(seen):
        raise ParseError(f"node {int(np.flatnonzero(~seen)[0])} lies on a cycle of children", where=json_pointer(source, "nodes"))
    return nodes, parents, order


def node_trs(doc: GltfDocument, nodes: list[dict]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Local translation (N, 3), rotation (N, 4, x y z w) and scale (N, 3) of every node."""
    source = doc.source
    count = len(nodes)
    translations = np.zeros((count, 3))
    rotations = np.tile(quat.IDENTITY, (count, 1))
    scales = np.ones((count, 3))
    for index, node in enumerate(nodes):
        if "matrix" in node:
            matrix = json_numbers(node["matrix"], 16, (), json_pointer(source, "nodes", index, "matrix")).reshape(4, 4).T
            translation, rotation, scale = decompose_matrices(matrix)
            if not np.allclose(trs_matrices(translation, rotation, scale), matrix, atol=1e-6 * max(1.0, np.abs(matrix).max())):
                logger.warning("%s: node %d has a sheared matrix; approximated by translation, rotation and scale", source, index)
            translations[index], rotations[index], scales[index] = translation, rotation, scale
            continue
        translations[index] = json_numbers(node.get("translation"), 3, (0.0, 0.0, 0.0), json_pointer(source, "nodes", index, "translation"))
        rotation = json_numbers(node.get("rotation"), 4, (0.0, 0.0, 0.0, 1.0), json_pointer(source, "nodes", index, "rotation"))
        if np.linalg.norm(rotation) < 1e-6:
            raise ParseError(f"node rotation {rotation.tolist()!r} is not a unit quaternion", where=json_pointer(source, "nodes", index, "rotation"))
        rotations[index] = quat.normalize(rotation)
        scales[index] = json_numbers(node.get("scale"), 3, (1.0, 1.0, 1.0), json_pointer(source, "nodes", index, "scale"))
    return translations, rotations, scales


def read_skins(doc: GltfDocument, node_count: int) -> list[tuple[list[int], np.ndarray]]:
    """Joint nodes and (J, 4, 4) inverse bind matrices of every skin."""
    source = doc.source
    result = []
    for skin_index, skin in enumerate(json_array(doc.json, "skins", source)):
        where = json_pointer(source, "skins", skin_index)
        skin = json_object(skin, where)
        joints = skin.get("joints")
        if not isinstance(joints, list) or not joints:
            raise ParseError("skin has no joints array", where=f"{where}/joints")
        if len(joints) > MAX_JOINTS:
            raise BadDataError(f"skin has {len(joints)} joints, more than the {MAX_JOINTS} (2^20) accepted", where=f"{where}/joints")
        joint_nodes = [json_index(node, node_count, "node", f"{where}/joints/{position}") for position, node in enumerate(joints)]
        if len(set(joint_nodes)) != len(joint_nodes):
            raise ParseError("skin lists a joint twice", where=f"{where}/joints")
        if "inverseBindMatrices" in skin:
            matrices = float_accessor(doc, skin["inverseBindMatrices"], f"{where}/inverseBindMatrices")
            if matrices.shape[1:] != (4, 4):
                raise ParseError(f"inverseBindMatrices must be MAT4, got shape {matrices.shape[1:]!r}", where=f"{where}/inverseBindMatrices")
            if len(matrices) < len(joint_nodes):
                raise ParseError(f"{len(matrices)} inverse bind matrices for {len(joint_nodes)} joints", where=f"{where}/inverseBindMatrices")
            matrices = matrices[: len(joint_nodes)]
            if np.any(np.abs(np.linalg.det(matrices[:, :3, :3])) < 1e-30):
                raise BadDataError("an inverse bind matrix is singular", where=f"{where}/inverseBindMatrices")
        else:
            matrices = np.tile(np.eye(4), (len(joint_nodes), 1, 1))
        result.append((joint_nodes, matrices))
    return result


def select_joint_nodes(nodes: list[dict], parents: np.ndarray, order: list[int], skins, humanoid_nodes) -> list[int]:
    """The nodes that become joints, parents first (see the module docstring)."""
    members = set()
    for joint_nodes, _ in skins:
        members.update(joint_nodes)
    members.update(humanoid_nodes)

    def has_joint_ancestor_or_self(index: int) -> bool:
        while index >= 0:
            if index in members:
                return True
            index = int(parents[index])
        return False

    for index in order:
        node = nodes[index]
        if "mesh" in node and "skin" not in node and not has_joint_ancestor_or_self(index):
            members.add(index)
    if not members:
        return []
    changed = True
    while changed:
        changed = False
        for index in list(members):
            path = []
            ancestor = int(parents[index])
            while ancestor >= 0 and ancestor not in members:
                path.append(ancestor)
                ancestor = int(parents[ancestor])
            if ancestor >= 0 and path:
                members.update(path)
                changed = True
    return [index for index in order if index in members]


def animated_scales(doc: GltfDocument) -> dict[int, list[np.ndarray]]:
    """Scale keyframe values per node, from every animation (for the uniform-scale test)."""
    result: dict[int, list[np.ndarray]] = {}
    for animation in json_array(doc.json, "animations", doc.source):
        if not isinstance(animation, dict):
            continue
        samplers = animation.get("samplers") if isinstance(animation.get("samplers"), list) else []
        for channel in animation.get("channels", []) if isinstance(animation.get("channels"), list) else []:
            target = channel.get("target") if isinstance(channel, dict) else None
            if not isinstance(target, dict) or target.get("path") != "scale":
                continue
            sampler = channel.get("sampler")
            if isinstance(sampler, int) and not isinstance(sampler, bool) and 0 <= sampler < len(samplers) and isinstance(samplers[sampler], dict):
                output = samplers[sampler].get("output")
                try:
                    values = float_accessor(doc, output, json_pointer(doc.source, "animations"), 3)
                except (ParseError, BadDataError):
                    # Broken channels are reported with their pointer when the clips are read.
                    continue
                node = target.get("node")
                if isinstance(node, int) and not isinstance(node, bool):
                    result.setdefault(node, []).append(values)
    return result


def _uniform(values: np.ndarray) -> float | None:
    """The common value of a (…, 3) array of positive scales if all agree within the tolerance."""
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0 or np.any(values <= 0.0):
        return None
    mean = float(values.mean())
    if np.max(np.abs(values - mean)) > _UNIFORM_TOLERANCE * mean:
        return None
    return mean


@dataclass(frozen=True, eq=False)
class ScalePlan:
    """How node TRS becomes joint TRS: ancestors folded into roots, uniform scales pushed down.

    ``fold`` (J, 4, 4): for roots, the world matrix of the non-joint ancestors
    without their uniform scale; identity elsewhere. ``parent_scale`` (J,):
    the uniform scale carried from above (multiplies the joint's translation).
    ``pushed`` (J,): the joint's own uniform scale moved to its children.
    ``carried`` (J,) = parent_scale · pushed.
    """

    fold: np.ndarray
    parent_scale: np.ndarray
    pushed: np.ndarray
    carried: np.ndarray
    is_root: np.ndarray

    def apply(self, translations: np.ndarray, rotations: np.ndarray, scales: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint-local TRS (…, J, ·) from node-local TRS, vectorised over leading axes."""
        new_translations = translations * self.parent_scale[:, None]
        new_scales = scales / self.pushed[:, None]
        new_rotations = np.array(rotations, dtype=np.float64, copy=True)
        roots = np.flatnonzero(self.is_root & ~np.all(np.isclose(self.fold, np.eye(4)), axis=(1, 2)))
        if len(roots):
            local = trs_matrices(new_translations[..., roots, :], rotations[..., roots, :], new_scales[..., roots, :])
            folded = self.fold[roots] @ local
            root_translations, root_rotations, root_scales = decompose_matrices(folded)
            new_translations[..., roots, :] = root_translations
            new_rotations[..., roots, :] = root_rotations
            new_scales[..., roots, :] = root_scales
        return new_translations, quat.normalize(new_rotations), new_scales


def scale_plan(joint_nodes: list[int], joint_parents: np.ndarray, parents: np.ndarray, node_local: np.ndarray,
                node_scales: np.ndarray, animated_scales: dict[int, list[np.ndarray]], source: str) -> ScalePlan:
    count = len(joint_nodes)
    fold = np.tile(np.eye(4), (count, 1, 1))
    parent_scale = np.ones(count)
    pushed = np.ones(count)
    is_root = joint_parents < 0
    for joint, node in enumerate(joint_nodes):
        samples = [node_scales[node][None]] + animated_scales.get(node, [])
        own = _uniform(np.concatenate(samples))
        pushed[joint] = own if own is not None else 1.0
        if joint_parents[joint] >= 0:
            continue
        ancestors = np.eye(4)
        ancestor = int(parents[node])
        while ancestor >= 0:
            ancestors = node_local[ancestor] @ ancestors
            ancestor = int(parents[ancestor])
        basis = ancestors[:3, :3]
        column_scales = np.linalg.norm(basis, axis=0)
        uniform = _uniform(column_scales) if np.linalg.det(basis) > 0 else None
        if uniform is not None:
            parent_scale[joint] = uniform
            fold[joint] = ancestors @ np.diag([1.0 / uniform] * 3 + [1.0])
        else:
            logger.warning("%s: the nodes above joint node %d scale non-uniformly or mirror; folded approximately", source, node)
            fold[joint] = ancestors
    carried = np.ones(count)
    for level in depth_levels(joint_parents):
        level_parents = joint_parents[level]
        above = np.where(level_parents >= 0, carried[np.maximum(level_parents, 0)], parent_scale[level])
        parent_scale[level] = above
        carried[level] = above * pushed[level]
    return ScalePlan(fold=fold, parent_scale=parent_scale, pushed=pushed, carried=carried, is_root=is_root)


def leaf_tips(skeleton: Skeleton) -> tuple[tuple[int, np.ndarray], ...]:
    """End sites at leaf joints: the last bone continued once, in the leaf's own frame."""
    children = skeleton.children()
    world_rotations, world_positions = _rest_world(skeleton)
    tips = []
    for joint in range(skeleton.joint_count):
        if children[joint]:
            continue
        parent = skeleton.parents[joint]
        if parent < 0:
            tips.append((joint, np.zeros(3)))
            continue
        bone = world_positions[joint] - world_positions[parent]
        tips.append((joint, quat.rotate(quat.conjugate(world_rotations[joint]), bone)))
    return tuple(tips)


def _rest_world(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    from vrz_cli.core.skeleton import forward_kinematics

    rotations, positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    return rotations[0], positions[0]


def joint_names_of(nodes: list[dict], joint_nodes: list[int]) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Sanitised unique joint names and the source names (``node<N>`` for unnamed nodes)."""
    from vrz_cli.io.bvh import sanitize_joint_names

    source_names = []
    for node in joint_nodes:
        name = nodes[node].get("name")
        source_names.append(name if isinstance(name, str) and name else f"node{node}")
    return tuple(sanitize_joint_names(source_names)), tuple(source_names)
