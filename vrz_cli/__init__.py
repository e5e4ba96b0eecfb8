"""vrz: virtual humanoids as layered OpenUSD stages and glTF 2.0.

Importing the package registers vrz's codeless USD schemas (HAnimHumanoidAPI,
HAnimSite, ActionLine, VisemeSetAPI, Speech, MotionGraph) with pxr's plugin
registry, so ``import vrz_cli; from pxr import Usd`` is enough to use them.
"""

from __future__ import annotations

import logging

from vrz_cli.usd.schemas import register_schemas

__all__ = ["__version__", "register_schemas"]
__version__ = "0.1.0"

logging.getLogger(__name__).addHandler(logging.NullHandler())
register_schemas()
