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
from pxr import Sdf, Usd, UsdSkel, Vt

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skeleton import Skeleton, decompose_matrices, forward_kinematics, trs_matrices
from vrz_cli.usd.schemas import HANIM_SITE

SKELETON_PRIM = "Skeleton"
SITES_SCOPE = "Sites"
MOTION_SCOPE = "Motion"


def usd_matrices(matrices: np.ndarray):
    """A ``Vt.Matrix4dArray`` (row vectors) from (…, 4, 4) column-vector matrices: the transpose into USD."""
    return Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(np.swapaxes(matrices, -1, -2)))


def column_matrices(matrix_array) -> np.ndarray:
    """(N, 4, 4) float64 column-vector matrices from a USD matrix array (row vectors): the transpose out of USD."""
    return np.swapaxes(np.array(matrix_array, dtype=np.float64).reshape(-1, 4, 4), -1, -2)


def bind_transforms(skel_prim, joint_count: int) -> np.ndarray | None:
    """The Skeleton's ``bindTransforms`` as (J, 4, 4) skel-space column-vector matrices; None unless authored for every joint."""
    bind = UsdSkel.Skeleton(skel_prim).GetBindTransformsAttr().Get()
    if bind is None or len(bind) != joint_count:
        return None
    return column_matrices(bind)


def rest_scales(skel_prim, joint_count: int) -> np.ndarray:
    """(J, 3) joint-local rest scales from ``restTransforms`` (ones when not authored for every joint)."""
    rest = UsdSkel.Skeleton(skel_prim).GetRestTransformsAttr().Get()
    if rest is None or len(rest) != joint_count:
        return np.ones((joint_count, 3))
    _, _, scales = decompose_matrices(column_matrices(rest))
    return scales


def end_sites(stage, skel_prim, skeleton: Skeleton) -> list[tuple[int, np.ndarray]]:
    """``(joint index, offset)`` of the end-effector HAnimSites of ``skel_prim``; offsets (3,) in the joint's frame, stage units."""
    lookup = {name: index for index, name in enumerate(skeleton.joint_names)}
    sites = []
    for prim in stage.Traverse():
        if prim.GetTypeName() != HANIM_SITE or prim.GetAttribute("hanim:siteKind").Get() != "endEffector":
            continue
        targets = prim.GetRelationship("hanim:skeleton").GetTargets()
        if not targets or targets[0] != skel_prim.GetPath():
            continue
        joint = prim.GetAttribute("hanim:joint").Get()
        if joint in lookup:
            sites.append((lookup[joint], np.array(prim.GetAttribute("hanim:offset").Get(), dtype=np.float64)))
    return sites


def write_skeleton(stage, path, skeleton: Skeleton):
    """Define a UsdSkel Skeleton at ``path`` with joints, rest and bind transforms.

    Bind transforms are the rest pose in skel space (the pose the mannequin
    and any skin were modelled in).
    """
    skel = UsdSkel.Skeleton.Define(stage, path)
    skel.CreateJointsAttr(Vt.TokenArray(skeleton.joint_paths()))
    skel.CreateJointNamesAttr(Vt.TokenArray(list(skeleton.joint_names)))
    local = trs_matrices(skeleton.rest_translations, skeleton.rest_rotations)
    world_rotations, world_positions = forward_kinematics(
        skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None]
    )
    world = trs_matrices(world_positions[0], world_rotations[0])
    skel.CreateRestTransformsAttr(usd_matrices(local))
    skel.CreateBindTransformsAttr(usd_matrices(world))
    UsdSkel.BindingAPI.Apply(skel.GetPrim())
    return skel


def read_skeleton(skel_prim) -> Skeleton:
    """A :class:`Skeleton` from a UsdSkel Skeleton prim (rest pose from restTransforms)."""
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
        world = column_matrices(bind)
        local = world.copy()
        has_parent = parents >= 0
        local[has_parent] = np.linalg.inv(world[parents[has_parent]]) @ world[has_parent]
    else:
        local = column_matrices(rest)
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
    animation = UsdSkel.Animation.Define(stage, path)
    animation.CreateJointsAttr(Vt.TokenArray(joint_paths))
    translations_attr = animation.CreateTranslationsAttr()
    rotations_attr = animation.CreateRotationsAttr()
    scales_attr = animation.CreateScalesAttr()
    translations32, rotations32 = stored_samples(local_translations, local_rotations)
    set_frame_samples(translations_attr, translations32, Vt.Vec3fArray.FromNumpy)
    set_frame_samples(rotations_attr, rotations32, Vt.QuatfArray.FromNumpy)
    if local_scales is None or np.allclose(local_scales, 1.0):
        scales_attr.Set(Vt.Vec3hArray.FromNumpy(np.ones((len(joint_paths), 3), dtype=np.float16)))
    else:
        set_frame_samples(scales_attr, np.ascontiguousarray(local_scales, dtype=np.float16), Vt.Vec3hArray.FromNumpy)
    return animation


def stored_samples(local_translations: np.ndarray, local_rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(F, J, 3) translations and (F, J, 4, x y z w) rotations as :func:`write_animation` stores them.

    Both float32 (new arrays), the rotations made unit length first, and
    every zero +0: a −0 (from sign flips and products with zero components)
    is noise in a text layer, which prints it.
    """
    # x + 0 is x but turns −0 into +0; the float32 conversion happens in the same pass.
    zero = np.float32(0.0)
    return (np.add(local_translations, zero, dtype=np.float32),
            np.add(quat.normalize(local_rotations), zero, dtype=np.float32))


def set_frame_samples(attribute, values, convert=None) -> None:
    """Author ``values[f]`` (converted by ``convert``, e.g. ``Vt.Vec3fArray.FromNumpy``) at time code ``f``, for every frame.

    Writes straight into the stage's edit-target layer inside one change block:
    per sample, ``Sdf.Layer.SetTimeSample`` costs about a third of
    ``Usd.Attribute.Set`` (the value resolution and notices are skipped), which
    is most of a long clip's write. The attribute must already have a spec in
    that layer (it does once created through the stage with that edit target).
    """
    edit_target = attribute.GetStage().GetEditTarget()
    layer = edit_target.GetLayer()
    spec_path = edit_target.MapToSpecPath(attribute.GetPath())
    with Sdf.ChangeBlock():
        for frame, value in enumerate(values):
            layer.SetTimeSample(spec_path, float(frame), convert(value) if convert is not None else value)


def _layer_samples(attribute, samples: list[float], times: list[float], width: int, joint_count: int) -> np.ndarray | None:
    """The attribute's samples at ``times`` in one read of the layer spec that holds them, or None to resolve them one by one.

    USD resolves time samples from the strongest spec that has a value, mapped
    through its layer offset; when that spec's samples are exactly ``times``
    (no interpolation), its offset is the identity and every sample is a clean
    (joint_count, width) array, they are the values ``attribute.Get(time)``
    returns. Anything else (value clips, splines, blocks, other offsets, ragged
    or mistyped samples) is left to the per-sample path and its errors.
    """
    if list(samples) != times or attribute.GetResolveInfo().GetSource() != Usd.ResolveInfoSourceTimeSamples:
        return None
    for spec, offset in attribute.GetPropertyStackWithLayerOffsets():
        if spec.HasInfo("timeSamples") or spec.HasDefaultValue():
            break
    else:
        return None
    if not spec.HasInfo("timeSamples") or not offset.IsIdentity() or spec.typeName != attribute.GetTypeName():
        return None
    authored = spec.GetInfo("timeSamples")
    if list(authored) != times:
        return None
    try:
        values = np.array(list(authored.values()), dtype=np.float64)
    except (TypeError, ValueError):
        return None
    return values if values.shape == (len(times), joint_count, width) else None


def _sampled(attribute, times: list[float], width: int, joint_count: int, default: np.ndarray) -> np.ndarray:
    samples = attribute.GetTimeSamples()
    bulk = _layer_samples(attribute, samples, times, width, joint_count) if samples else None
    if bulk is not None:
        return bulk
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
    animation = UsdSkel.Animation(animation_prim)
    if not animation:
        raise BadDataError("not a SkelAnimation", where=str(animation_prim.GetPath()))
    joints = list(animation.GetJointsAttr().Get() or [])
    attributes = (animation.GetTranslationsAttr(), animation.GetRotationsAttr(), animation.GetScalesAttr())
    timed = attributes + ((animation.GetBlendShapeWeightsAttr(),) if include_blend_shapes else ())
    times = sorted({time for attribute in timed for time in attribute.GetTimeSamples()}) or [0.0]
    count = len(joints)
    return _animation(joints, times, _sampled(attributes[0], times, 3, count, np.zeros(3)),
                      _sampled(attributes[1], times, 4, count, quat.IDENTITY), _sampled(attributes[2], times, 3, count, np.ones(3)))


def _animation(joints: list, times: list[float], translations: np.ndarray, rotations: np.ndarray, scales: np.ndarray) -> dict:
    """:func:`read_animation`'s dict from float64 samples as resolved: rotations made unit length and continuous."""
    return {
        "joints": joints,
        "times": np.array(times, dtype=np.float64),
        "translations": translations,
        "rotations": quat.make_continuous(quat.normalize(rotations)),
        "scales": scales,
    }


def stored_animation(joint_paths: list[str], local_translations: np.ndarray, local_rotations: np.ndarray) -> dict:
    """What :func:`read_animation` returns for the SkelAnimation :func:`write_animation` authors from these arrays, without reading it.

    Samples are at time codes 0 … F-1 and round-trip exactly through USD
    (float32 in, float32 out), so the dict equals a read-back of the written
    prim. Scales are ones (``write_animation``'s default when not given).
    """
    translations32, rotations32 = stored_samples(local_translations, local_rotations)
    frame_count, joint_count = translations32.shape[:2]
    if frame_count == 0:
        # No samples: USD resolves the fallbacks at one time code, 0.
        return _animation(list(joint_paths), [0.0], np.zeros((1, joint_count, 3)),
                          np.broadcast_to(quat.IDENTITY, (1, joint_count, 4)).astype(np.float64), np.ones((1, joint_count, 3)))
    return _animation(list(joint_paths), [float(frame) for frame in range(frame_count)],
                      translations32.astype(np.float64), rotations32.astype(np.float64), np.ones((frame_count, joint_count, 3)))


def find_skeletons(stage) -> list:
    """Every UsdSkel Skeleton prim of ``stage``, in traversal order."""
    return [prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Skeleton)]


def find_animations(stage) -> list:
    """Every SkelAnimation prim of ``stage``, in traversal order."""
    return [prim for prim in stage.Traverse() if prim.IsA(UsdSkel.Animation)]


def find_skeleton_prim(asset, *, missing: str = "asset has no Skeleton"):
    """The first Skeleton prim of an :class:`~vrz_cli.usd.stage.Asset`; BadDataError ``missing`` when it has none."""
    skeletons = find_skeletons(asset.stage)
    if not skeletons:
        raise BadDataError(missing, where=asset.root_path)
    return skeletons[0]


def find_clip(asset, skel_prim, clip: str | None):
    """The SkelAnimation prim named ``clip``, else the one bound to ``skel_prim``, else the first."""
    animations = find_animations(asset.stage)
    if clip is not None:
        for prim in animations:
            if prim.GetName() == clip:
                return prim
        names = ", ".join(prim.GetName() for prim in animations) or "none"
        raise UsageError(f"no clip named {clip!r} (clips: {names})", where=asset.root_path, parameters=("clip",))
    source = UsdSkel.BindingAPI(skel_prim).GetAnimationSourceRel()
    targets = source.GetTargets() if source else []
    if targets and asset.stage.GetPrimAtPath(targets[0]):
        return asset.stage.GetPrimAtPath(targets[0])
    if not animations:
        raise BadDataError("asset has no clips", where=asset.root_path)
    return animations[0]


def bind_animation(stage, skel_path, clip_path) -> None:
    """Make the SkelAnimation at ``clip_path`` the animation source of the Skeleton at ``skel_path`` (an over)."""
    skel_prim = stage.OverridePrim(skel_path)
    UsdSkel.BindingAPI.Apply(skel_prim)
    UsdSkel.BindingAPI(skel_prim).CreateAnimationSourceRel().SetTargets([Sdf.Path(str(clip_path))])


def animation_in_skeleton_order(animation: dict, joint_paths: list[str], skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    """(F, J, 3) translations and (F, J, 4, x y z w) rotations of :func:`read_animation`'s dict, ordered like ``skeleton``.

    ``joint_paths`` are the skeleton's joint tokens. Skeleton joints the
    animation does not drive keep their rest transform.
    """
    frame_count = len(animation["times"])
    translations = np.broadcast_to(skeleton.rest_translations, (frame_count, skeleton.joint_count, 3)).copy()
    rotations = np.broadcast_to(skeleton.rest_rotations, (frame_count, skeleton.joint_count, 4)).copy()
    lookup = {path: index for index, path in enumerate(joint_paths)}
    source_columns, target_columns = [], []
    for column, token in enumerate(animation["joints"]):
        if token in lookup:
            source_columns.append(column)
            target_columns.append(lookup[token])
    translations[:, target_columns] = animation["translations"][:, source_columns]
    rotations[:, target_columns] = animation["rotations"][:, source_columns]
    return translations, quat.make_continuous(rotations)


def blend_shape_weights(animation_prim, time_codes) -> tuple[list[str], np.ndarray | None]:
    """A SkelAnimation's blend-shape tokens and (F, S) weights at ``time_codes`` (None when it has no weights)."""
    animation = UsdSkel.Animation(animation_prim)
    tokens = [str(token) for token in (animation.GetBlendShapesAttr().Get() or [])]
    attribute = animation.GetBlendShapeWeightsAttr()
    if not tokens or not attribute or not attribute.HasAuthoredValue():
        return tokens, None
    rows = []
    for time_code in time_codes:
        value = attribute.Get(float(time_code))
        if value is None or len(value) != len(tokens):
            raise BadDataError(f"blendShapeWeights has {0 if value is None else len(value)} entries at time {time_code}, "
                               f"expected {len(tokens)}", where=str(attribute.GetPath()))
        rows.append(np.array(value, dtype=np.float64))
    return tokens, np.array(rows)
