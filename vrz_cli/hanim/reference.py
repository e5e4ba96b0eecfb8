"""H-Anim reference skeletons: the standard's humanoid at its default pose, pure numpy.

:func:`reference_skeleton` builds the skeleton of one level of articulation
(0–4): a 1.75 m adult in metres, +Y up, facing +Z, left side at +X, feet on
Y = 0, every joint frame aligned with the world axes. Writing it as an asset
is the ``hanim skeleton`` step (:mod:`vrz_cli.hanim_skeleton`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton
from vrz_cli.hanim.names import joints, site_kind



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


@dataclass(frozen=True, eq=False)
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
