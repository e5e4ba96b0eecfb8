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

from types import ModuleType as _ModuleType

from vrz_cli.graph.blend import TransitionMotion, blend_transition, transition_motion
from vrz_cli.graph.build import build_motion_graph
from vrz_cli.graph.clip import (
    Clip,
    clip_from_bvh,
    compose_rigid,
    heading_and_tilt,
    invert_rigid,
    moved_clip,
    root_frames,
    sample_clip,
    smoothstep,
)
from vrz_cli.graph.blocks import transition_cost_matrix
from vrz_cli.graph.contacts import foot_contacts, leg_length
from vrz_cli.graph.cost import (
    DEFAULT_BLEND_WINDOW,
    DEFAULT_THRESHOLD,
    SAMPLE_WEIGHTS,
    AnalysisGrid,
    transition_costs,
)
from vrz_cli.graph.evaluate import NavigationErrorGrid, navigation_error_grid, navigation_errors
from vrz_cli.graph.features import (
    ROLE_WEIGHTS,
    PostureFeatures,
    default_joint_weights,
    joint_roles,
    posture_distance,
    posture_features,
)
from vrz_cli.graph.graph import Edge, MotionGraph, PruneReport
from vrz_cli.graph.search import (
    NavigationQuery,
    PoseQuery,
    StyleQuery,
    Synthesis,
    assemble_motion,
    synthesize,
)
from vrz_cli.graph.strategies import DIRECTION_CLASSES, STRATEGIES, strongly_connected_components

# The public names are the ones imported above: listing them again would be a
# second copy to keep in step with the imports.
__all__ = sorted(name for name, value in globals().items() if not name.startswith("_") and not isinstance(value, _ModuleType))
