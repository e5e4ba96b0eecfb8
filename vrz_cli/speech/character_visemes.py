"""A character's own viseme morphs: which of its blend shapes show each of our 15 visemes, and how much.

``speech-sync`` onto a character that has mouth shapes of its own drives
those, not a generated head. This module is the one place that decides how:
the import (:mod:`vrz_cli.io.gltf.vrm`, which stores the result as the mesh's
``VisemeSetAPI``) and ``speech-sync`` on a mesh without one
(:func:`vrz_cli.usd.speech.face_targets`) both call
:func:`character_viseme_mapping`.

**Conventions.** A mesh's morph names are matched against each convention by
:func:`vrz_cli.speech.visemes.viseme_mapping_for`; the one covering most
visemes wins. Each has one table, per 15-set viseme, of ``(target, weight)``
(documented in ``docs/visemes.md``, data in :mod:`vrz_cli.speech.visemes`):

=============  ==========================================================  ==================================
convention     its names                                                   table
=============  ==========================================================  ==================================
``viseme15``   our own names, bare or prefixed (``viseme_aa``, ``V_AA``)   each viseme its own target, 1.0
``rocketbox``  Microsoft Rocketbox / VALID heads: ``AE_AA AO_a Ax_E TD_I   ``ROCKETBOX_RECIPES`` (``PP`` →
               UH_OO UW_U FV S SH_CH MPB_Up MPB_Down KG`` (namespaced      ``MPB_Up`` + ``MPB_Down``, ``aa`` →
               ``h_expressions.AE_AA_h``; teeth ``t_AE_AA_h``)             ``AE_AA`` …)
``arkit``      ARKit-style ``jawOpen mouthFunnel mouthSmile_L`` …          ``ARKIT_RECIPES``
``vrm``        VRM 1.0 expressions ``aa ih ou ee oh``; VRM 0.x             ``VRM_RECIPES`` (vowels 1.0,
               blendShapeGroup presets ``a i u e o``; VRoid ``Fcl_MTH_A``  consonants as partial vowels)
=============  ==========================================================  ==================================

**VRM expressions** are not morphs but named groups of morph binds
(``{expression: [(morph, bind weight 0–1)]}``, VRM 0.x percentages already
divided by 100). A viseme's weight on an expression is spread over its binds:
``weight × bind weight`` on each bound morph, the largest where a morph is
reached twice. An expression without binds (VRM's ``debug_robot`` declares
all presets and binds none) shows nothing, so its visemes stay missing.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping, Sequence

from vrz_cli.speech.visemes import VISEMES_15, viseme_mapping_for


@dataclass(frozen=True)
class CharacterVisemes:
    """How a character mesh shows each viseme with its own blend shapes.

    ``convention`` is ``viseme15``, ``rocketbox``, ``arkit``, ``vrm`` or
    ``none``; ``mapping[viseme]`` lists ``(blend shape, weight in [0, 1])``
    for every 15-set viseme (empty for ``sil`` and for visemes it cannot
    show); ``missing`` are the visemes other than ``sil`` without a target.
    """

    convention: str
    mapping: Mapping[str, tuple[tuple[str, float], ...]]
    missing: tuple[str, ...]

    @property
    def has_visemes(self) -> bool:
        return any(self.mapping[viseme] for viseme in VISEMES_15 if viseme != "sil")


def character_viseme_mapping(
    blend_shapes: Sequence[str],
    *,
    source_names: Sequence[str] | None = None,
    expressions: Mapping[str, Sequence[tuple[str, float]]] | None = None,
) -> CharacterVisemes:
    """The viseme mapping of one character mesh onto its own blend shapes.

    ``blend_shapes`` are the mesh's blend-shape names as stored (USD tokens);
    ``source_names`` the same shapes' names in the source file, in the same
    order (None: the tokens); ``expressions`` VRM expressions as
    ``{name: [(blend-shape token, bind weight 0–1)]}``. Expression names are
    matched first, then the morph names they do not shadow. Targets in the
    result are always tokens of ``blend_shapes``; entries are sorted by token
    and a weight of 0 is dropped.
    """
    tokens = [str(token) for token in blend_shapes]
    names = [str(name) for name in (source_names if source_names is not None else tokens)]
    token_of = dict(zip(names, tokens))
    known = set(tokens)
    groups = {str(name): [(str(token), float(weight)) for token, weight in binds]
              for name, binds in (expressions or {}).items()}
    candidates = list(groups) + [name for name in names if name not in groups]
    convention, found, _ = viseme_mapping_for(candidates)
    mapping: dict[str, tuple[tuple[str, float], ...]] = {}
    for viseme in VISEMES_15:
        combined: dict[str, float] = {}
        for name, weight in found.get(viseme, ()):
            if name in groups:
                reached = [(token, float(weight) * bind) for token, bind in groups[name] if token in known]
            else:
                reached = [(token_of[name], float(weight))] if name in token_of else []
            for token, value in reached:
                combined[token] = max(combined.get(token, 0.0), value)
        mapping[viseme] = tuple(sorted((token, value) for token, value in combined.items() if value > 0.0))
    missing = tuple(viseme for viseme in VISEMES_15 if viseme != "sil" and not mapping[viseme])
    if all(not mapping[viseme] for viseme in VISEMES_15):
        convention = "none"
    return CharacterVisemes(convention, MappingProxyType(mapping), missing)
