"""A skeleton's H-Anim naming: which H-Anim joint each source joint is, and the names of its end sites.

Pure Python: the names come from a mapping file, a named preset or
detection (:mod:`vrz_cli.hanim.presets`), and every importer resolves them
here before :mod:`vrz_cli.usd.humanoid` writes them as HAnimHumanoidAPI.
"""

from __future__ import annotations

from dataclasses import dataclass

from vrz_cli import hanim
from vrz_cli.core.names import first_claims, unique_names, valid_identifier

__all__ = ["Naming", "resolve_naming", "site_names_for_tips"]


@dataclass(frozen=True)
class Naming:
    """H-Anim names of a skeleton: convention, per-joint names ("" when unmapped)."""

    convention: str
    hanim_joints: tuple[str, ...]

    def segments(self) -> tuple[str, ...]:
        return tuple(hanim.segment_for_joint(name) or "" if name else "" for name in self.hanim_joints)

    def level_of_articulation(self) -> int:
        """The highest LOA whose joints are all present, or -1."""
        present = set(self.hanim_joints)
        level = -1
        for loa in range(5):
            if set(hanim.joint_names(loa)) <= present:
                level = loa
            else:
                break
        return level


def resolve_naming(source_names, *, convention: str | None = None, mapping_file=None) -> Naming:
    """H-Anim names for ``source_names`` from a mapping file, a named preset or detection."""
    if mapping_file is not None:
        mapping = hanim.load_mapping_file(mapping_file)
        name = "custom"
    elif convention and convention != "auto":
        mapping = hanim.preset(convention)
        name = convention
    else:
        detected, _score = hanim.detect_convention(list(source_names))
        if detected is None:
            return Naming("", first_claims(hanim.canonical_joint_name(n) or "" for n in source_names))
        mapping = hanim.PRESETS[detected]
        name = detected
    return Naming(name, tuple(hanim.map_joint_names(list(source_names), mapping)))


def site_names_for_tips(joint_names, hanim_joints, tip_parents) -> list[str]:
    """H-Anim ``_tip`` site names for end sites, unique and valid identifiers."""
    bases = []
    for parent in tip_parents:
        hanim_name = hanim_joints[parent]
        bases.append(valid_identifier(hanim.end_effector_site(hanim_name) if hanim_name else f"{joint_names[parent]}_tip"))
    return unique_names(bases)
