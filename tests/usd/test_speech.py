"""The speech layer's USD edge: viseme sets, blend-shape weight channels, the Speech prims."""

from __future__ import annotations

import numpy as np
import pytest
from pxr import Sdf, Usd, UsdGeom, UsdSkel

import vrz_cli  # noqa: F401  (registers the schemas)
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.errors import BadDataError
from vrz_cli.speech.visemes import VISEMES_15
from vrz_cli.usd import speech as usd_speech
from vrz_cli.usd.integument import bound_mesh_prims
from vrz_cli.usd.skel import write_skeleton


@pytest.fixture
def stage():
    """An in-memory SkelRoot with a two-joint Skeleton and one bound Mesh with blend shapes jawOpen and mouthClose."""
    stage = Usd.Stage.CreateInMemory()
    root = UsdSkel.Root.Define(stage, "/Hero")
    stage.SetDefaultPrim(root.GetPrim())
    skeleton = Skeleton(("hips", "head"), np.array([-1, 0]), np.array([[0.0, 1.0, 0.0], [0.0, 0.6, 0.0]]),
                        np.tile([0.0, 0.0, 0.0, 1.0], (2, 1)))
    write_skeleton(stage, "/Hero/Skeleton", skeleton)
    mesh = UsdGeom.Mesh.Define(stage, "/Hero/Face")
    binding = UsdSkel.BindingAPI.Apply(mesh.GetPrim())
    binding.CreateSkeletonRel().SetTargets([Sdf.Path("/Hero/Skeleton")])
    binding.CreateBlendShapesAttr(["jawOpen", "mouthClose"])
    return stage


def test_bound_meshes_and_their_targets(stage):
    skel_prim = stage.GetPrimAtPath("/Hero/Skeleton")
    meshes = bound_mesh_prims(stage, skel_prim)
    assert [str(prim.GetPath()) for prim in meshes] == ["/Hero/Face"]
    face = usd_speech.face_targets(meshes[0])
    assert face.blend_shapes == ("jawOpen", "mouthClose") and not face.authored and not face.generated
    assert set(face.mapping) == set(VISEMES_15)
    assert not usd_speech.has_generated_face(stage)


def test_bound_meshes_follow_inherited_bindings_only_to_their_skeleton(stage):
    """A mesh without its own ``skel:skeleton`` is bound through an ancestor's; a mesh of another skeleton is not ours."""
    group = UsdGeom.Xform.Define(stage, "/Hero/Group")
    UsdSkel.BindingAPI.Apply(group.GetPrim()).CreateSkeletonRel().SetTargets([Sdf.Path("/Hero/Skeleton")])
    UsdSkel.BindingAPI.Apply(UsdGeom.Mesh.Define(stage, "/Hero/Group/Body").GetPrim())
    write_skeleton(stage, "/Hero/Other", Skeleton(("root",), np.array([-1]), np.zeros((1, 3)), np.array([[0.0, 0.0, 0.0, 1.0]])))
    other = UsdSkel.BindingAPI.Apply(UsdGeom.Mesh.Define(stage, "/Hero/Prop").GetPrim())
    other.CreateSkeletonRel().SetTargets([Sdf.Path("/Hero/Other")])
    UsdGeom.Mesh.Define(stage, "/Hero/Unbound")
    meshes = bound_mesh_prims(stage, stage.GetPrimAtPath("/Hero/Skeleton"))
    assert [str(prim.GetPath()) for prim in meshes] == ["/Hero/Face", "/Hero/Group/Body"]
    assert [str(prim.GetPath()) for prim in bound_mesh_prims(stage, stage.GetPrimAtPath("/Hero/Other"))] == ["/Hero/Prop"]


def test_a_viseme_set_reads_back_as_written(stage):
    prim = stage.GetPrimAtPath("/Hero/Face")
    mapping = {viseme: () for viseme in VISEMES_15}
    mapping.update({"PP": (("mouthClose", 1.0),), "aa": (("jawOpen", 0.8),)})
    usd_speech.apply_viseme_set(prim, mapping, "arkit")
    vocabulary, read = usd_speech.read_viseme_set(prim, ("jawOpen", "mouthClose"))
    assert vocabulary == "oculus15"
    assert set(read) == set(VISEMES_15)
    assert read["PP"] == (("mouthClose", 1.0),) and read["aa"] == (("jawOpen", pytest.approx(0.8)),)
    face = usd_speech.face_targets(prim)
    assert face.authored and face.convention == "arkit" and "FF" in face.missing and "PP" not in face.missing
    with pytest.raises(BadDataError, match="'mouthClose'"):
        usd_speech.read_viseme_set(prim, ("jawOpen",))


def test_weights_go_on_a_speech_animation_bound_from_the_edit_target(stage):
    skel_prim = stage.GetPrimAtPath("/Hero/Skeleton")
    assert usd_speech.existing_channels(stage, skel_prim, np.arange(3.0)) == ([], None)
    weights = np.array([[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]])
    path, defined = usd_speech.write_blend_shape_weights(stage, skel_prim, ("jawOpen", "mouthClose"), weights,
                                                         np.array([2.0, 3.0, 4.0]))
    assert (path, defined) == ("/Hero/SpeechAnimation", True)
    names, read = usd_speech.existing_channels(stage, skel_prim, np.array([2.0, 3.0, 4.0]))
    assert names == ["jawOpen", "mouthClose"]
    np.testing.assert_allclose(read, weights)
    # A second run writes over the animation now bound.
    assert usd_speech.write_blend_shape_weights(stage, skel_prim, ("jawOpen",), weights[:, :1], np.arange(3.0)) == (
        "/Hero/SpeechAnimation", False)


def test_clear_layer_keeps_the_metadata():
    layer = Sdf.Layer.CreateAnonymous(".usda")
    layer.timeCodesPerSecond = 30.0
    stage = Usd.Stage.Open(layer)
    stage.DefinePrim("/A")
    stage.DefinePrim("/B/C")
    usd_speech.clear_layer(layer)
    assert not layer.rootPrims and layer.timeCodesPerSecond == 30.0
