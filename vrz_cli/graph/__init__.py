"""Motion graphs: clips, posture features, transition costs, construction, blending, search and evaluation.

Pure numpy, usable without USD. One module per job:

* :mod:`~vrz_cli.graph.clip`: the :class:`Clip` type, sampling, root frames, rigid 2D transforms about Y;
* :mod:`~vrz_cli.graph.features`: joint weights by role, posture features and the posture distance;
* :mod:`~vrz_cli.graph.contacts`: leg length and foot contacts of clips;
* :mod:`~vrz_cli.graph.cost`: the analysis grid, its features and the transition cost Θ of given pairs;
* :mod:`~vrz_cli.graph.blocks`: Θ blockwise in float32 (the searches' engine) and its settled local minima;
* :mod:`~vrz_cli.graph.strategies`: the construction strategies S0/SR/SC/SD and strongly connected components;
* :mod:`~vrz_cli.graph.graph`: the :class:`MotionGraph` data type;
* :mod:`~vrz_cli.graph.build`: :func:`build_motion_graph`;
* :mod:`~vrz_cli.graph.blend`: transitions as motion (alignment and foot pin);
* :mod:`~vrz_cli.graph.search`: navigation, pose and style queries by A*, motion assembly;
* :mod:`~vrz_cli.graph.evaluate`: navigation errors over a grid of goals.

Conventions: Y up, metres, seconds, radians, quaternions x, y, z, w (w last).
The names below are the public API; ``from vrz_cli import graph`` gives them all.
"""

from vrz_cli import lazy_exports as _lazy_exports

# The public names and the module of each, loaded on first use (as trimesh loads its heavy parts): a step that
# needs the clips and the builder does not pay for search, evaluation and blending modules it never calls.
_EXPORTS = {
    "blend": ("TransitionMotion", "blend_transition", "transition_motion"),
    "blocks": ("transition_cost_matrix",),
    "build": ("build_motion_graph",),
    "clip": ("Clip", "clip_from_bvh", "compose_rigid", "heading_and_tilt", "invert_rigid", "moved_clip", "root_frames",
             "sample_clip", "smoothstep"),
    "contacts": ("foot_contacts", "leg_length"),
    "cost": ("DEFAULT_BLEND_WINDOW", "DEFAULT_THRESHOLD", "SAMPLE_WEIGHTS", "AnalysisGrid", "transition_costs"),
    "evaluate": ("NavigationErrorGrid", "navigation_error_grid", "navigation_errors"),
    "features": ("ROLE_WEIGHTS", "PostureFeatures", "default_joint_weights", "joint_roles", "posture_distance",
                 "posture_features"),
    "graph": ("Edge", "MotionGraph", "PruneReport"),
    "search": ("NavigationQuery", "PoseQuery", "StyleQuery", "Synthesis", "assemble_motion", "synthesize"),
    "strategies": ("DIRECTION_CLASSES", "STRATEGIES", "strongly_connected_components"),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}
__all__ = sorted(_MODULE_OF)


__getattr__, __dir__ = _lazy_exports(__name__, _MODULE_OF, globals())
