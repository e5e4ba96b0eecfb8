"""UsdSkel I/O: skeletons, animations and skin bindings to and from numpy.

This is the USD edge of the pure core. Conventions at this boundary:

* UsdSkel matrices use **row vectors** (``skel = local × parentSkel``); the core
  uses column vectors, so matrices are transposed here and nowhere else.
* ``Vt.QuatfArray.FromNumpy`` reads memory as x, y, z, w — the core's layout —
  so rotations pass through unchanged (``Gf.Quatf`` prints them w first).
* ``restTransforms`` are joint-local, ``bindTransforms`` skel space.
* Animation samples are authored at time codes ``0 … F-1`` (one per frame).
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError
from vrz_cli.core.skeleton import Skeleton, forward_kinematics, trs_matrices

SKELETON_PRIM = "Skeleton"
SITES_SCOPE = "Sites"
MOTION_SCOPE = "Motion"


def _matrix_array(column_matrices: np.ndarray):
    from pxr import Vt

    return Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(np.swapaxes(column_matrices, -1, -2)))


def _column_matrices(matrix_array) -> np.ndarray:
    return np.swapaxes(np.array(matrix_array, dtype=np.float64).reshape(-1, 4, 4), -1, -2)


def decompose_matrices(column_matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split (…, 4, 4) column-vector TRS matrices into translations, rotations (x y z w) and scales."""
    translations = column_matrices[..., :3, 3]
    basis = column_matrices[..., :3, :3]
    scales = np.linalg.norm(basis, axis=-2)
    determinant = np.linalg.det(basis)
    # A mirrored basis is folded into a negative X scale so the rotation stays proper.
    scales[..., 0] = np.where(determinant < 0, -scales[..., 0], scales[..., 0])
    rotation_matrices = basis / np.where(scales == 0, 1.0, scales)[..., None, :]
    return translations, quat.from_matrix(rotation_matrices), scales


def write_skeleton(stage, path, skeleton: Skeleton):
    """Define a UsdSkel Skeleton at ``path`` with joints, rest and bind transforms.

    Bind transforms are the rest pose in skel space (the pose the mannequin
    and any skin were modelled in).
    """
    from pxr import UsdSkel, Vt

    skel = UsdSkel.Skeleton.Define(stage, path)
    skel.CreateJointsAttr(Vt.TokenArray(skeleton.joint_paths()))
    skel.CreateJointNamesAttr(Vt.TokenArray(list(skeleton.joint_names)))
    local = trs_matrices(skeleton.rest_translations, skeleton.rest_rotations)
    world_rotations, world_positions = forward_kinematics(
        skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None]
    )
    world = trs_matrices(world_positions[0], world_rotations[0])
    skel.CreateRestTransformsAttr(_matrix_array(local))
    skel.CreateBindTransformsAttr(_matrix_array(world))
    UsdSkel.BindingAPI.Apply(skel.GetPrim())
    return skel


def read_skeleton(skel_prim) -> Skeleton:
    """A :class:`Skeleton` from a UsdSkel Skeleton prim (rest pose from restTransforms)."""
    from pxr import UsdSkel

    skel = UsdSkel.Skeleton(skel_prim)
    if not skel:
        raise BadDataError("not a UsdSkel Skeleton", where=str(skel_prim.GetPath()))
    joint_tokens = list(skel.GetJointsAttr().Get() or [])
    topology = UsdSkel.Topology(joint_tokens)
    valid, reason = topology.Validate()
    if not valid:
        raise BadDataError(f"invalid skeleton topology: {reason}", where=str(skel_prim.GetPath()))
    parents = np.array(topology.GetParentIndices(), dtype=np.int64)
    rest = skel.GetRestTransformsAttr().Get()
    if rest is None or len(rest) != len(joint_tokens):
        bind = skel.GetBindTransformsAttr().Get()
        if bind is None or len(bind) != len(joint_tokens):
            raise BadDataError("skeleton has neither restTransforms nor bindTransforms per joint", where=str(skel_prim.GetPath()))
        world = _column_matrices(bind)
        local = world.copy()
        has_parent = parents >= 0
        local[has_parent] = np.linalg.inv(world[parents[has_parent]]) @ world[has_parent]
    else:
        local = _column_matrices(rest)
    translations, rotations, _ = decompose_matrices(local)
    names = tuple(token.rsplit("/", 1)[-1] for token in joint_tokens)
    source_names = names
    prim = skel.GetPrim()
    source_attribute = prim.GetAttribute("hanim:sourceJointNames")
    if source_attribute and source_attribute.HasAuthoredValue():
        authored = list(source_attribute.Get())
        if len(authored) == len(names):
            source_names = tuple(authored)
    return Skeleton(names, parents, translations, rotations, source_names=source_names)


def write_animation(
    stage,
    path,
    joint_paths: list[str],
    local_translations: np.ndarray,
    local_rotations: np.ndarray,
    local_scales: np.ndarray | None = None,
):
    """Define a SkelAnimation with one sample per frame at time codes 0 … F-1.

    ``local_translations`` (F, J, 3) and ``local_rotations`` (F, J, 4, x y z w)
    are joint-local, in stage units. Scales default to 1 and are authored as a
    default value, not per frame, when constant.
    """
    from pxr import Sdf, UsdSkel, Vt

    animation = UsdSkel.Animation.Define(stage, path)
    animation.CreateJointsAttr(Vt.TokenArray(joint_paths))
    translations_attr = animation.CreateTranslationsAttr()
    rotations_attr = animation.CreateRotationsAttr()
    scales_attr = animation.CreateScalesAttr()
    translations32 = np.ascontiguousarray(local_translations, dtype=np.float32)
    rotations32 = np.ascontiguousarray(quat.normalize(local_rotations), dtype=np.float32)
    # One change block: USD sends its notices once, not once per sample.
    with Sdf.ChangeBlock():
        for frame in range(translations32.shape[0]):
            translations_attr.Set(Vt.Vec3fArray.FromNumpy(translations32[frame]), float(frame))
            rotations_attr.Set(Vt.QuatfArray.FromNumpy(rotations32[frame]), float(frame))
        if local_scales is None or np.allclose(local_scales, 1.0):
            scales_attr.Set(Vt.Vec3hArray.FromNumpy(np.ones((len(joint_paths), 3), dtype=np.float16)))
        else:
            scales16 = np.ascontiguousarray(local_scales, dtype=np.float16)
            for frame in range(scales16.shape[0]):
                scales_attr.Set(Vt.Vec3hArray.FromNumpy(scales16[frame]), float(frame))
    return animation


def _sampled(attribute, times: list[float], width: int, joint_count: int, default: np.ndarray) -> np.ndarray:
    samples = attribute.GetTimeSamples()
    if not samples:
        value = attribute.Get()
        if value is None or len(value) != joint_count:
            return np.broadcast_to(default, (len(times), joint_count, width)).copy()
        return np.broadcast_to(np.array(value, dtype=np.float64).reshape(joint_count, width), (len(times), joint_count, width)).copy()
    result = np.empty((len(times), joint_count, width))
    for index, time in enumerate(times):
        value = attribute.Get(time)
        if value is None or len(value) != joint_count:
            raise BadDataError(
                f"{attribute.GetName()} has {0 if value is None else len(value)} entries at time {time}, expected {joint_count}",
                where=str(attribute.GetPath()),
            )
        result[index] = np.array(value, dtype=np.float64).reshape(joint_count, width)
    return result


def read_animation(animation_prim, *, include_blend_shapes: bool = False) -> dict:
    """Joint tokens, time codes and (F, J, ·) arrays of a SkelAnimation.

    Returns ``{"joints", "times", "translations", "rotations" (x y z w), "scales"}``.
    Time codes are the union of the translation/rotation/scale samples, and of
    the ``blendShapeWeights`` samples with ``include_blend_shapes`` (joint
    values between or beyond their own samples are USD's interpolated or held
    values).
    """
    from pxr import UsdSkel

    animation = UsdSkel.Animation(animation_prim)
    if not animation:
        raise BadDataError("not a SkelAnimation", where=str(animation_prim.GetPath()))
    joints = list(animation.GetJointsAttr().Get() or [])
    attributes = (animation.GetTranslationsAttr(), animation.GetRotationsAttr(), animation.GetScalesAttr())
    timed = attributes + ((animation.GetBlendShapeWeightsAttr(),) if include_blend_shapes else ())
    times = sorted({time for attribute in timed for time in attribute.GetTimeSamples()}) or [0.0]
    count = len(joints)
    return {
        "joints": joints,
        "times": np.array(times, dtype=np.float64),
        "translations": _sampled(attributes[0], times, 3, count, np.zeros(3)),
        "rotations": quat.make_continuous(quat.normalize(_sampled(attributes[1], times, 4, count, quat.IDENTITY))),
        "scales": _sampled(attributes[2], times, 3, count, np.ones(3)),
    }


def find_skeletons(stage) -> list:
    from pxr import UsdSkel

    return [prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Skeleton)]


def find_animations(stage) -> list:
    from pxr import UsdSkel

    return [prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation)]
