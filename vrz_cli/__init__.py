"""vrz: virtual humanoids as layered OpenUSD stages and glTF 2.0.

Importing the package registers vrz's codeless USD schemas (HAnimHumanoidAPI,
HAnimSite, ActionLine, VisemeSetAPI, Speech, MotionGraph) with pxr's plugin
registry, so ``import vrz_cli; from pxr import Usd`` is enough to use them.
:func:`lazy_exports` gives the subpackages that re-export their modules'
names (``graph``, ``hanim``) lazy public names.
"""

from __future__ import annotations

import importlib
import logging
from collections.abc import Mapping

from vrz_cli.usd.schemas import register_schemas

__all__ = ["__version__", "lazy_exports", "register_schemas"]
__version__ = "0.1.0"



def lazy_exports(package: str, module_of: Mapping[str, str], namespace: dict):
    """``(__getattr__, __dir__)`` for ``package`` whose public names load their module on first use (PEP 562).

    ``module_of`` maps each public name to its submodule (relative to
    ``package``); ``namespace`` is the package's ``globals()``, where a name
    is kept once loaded. Importing one submodule then does not pay for the others.
    """

    def __getattr__(name: str):
        module = module_of.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{module}"), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *module_of})

    return __getattr__, __dir__


logging.getLogger(__name__).addHandler(logging.NullHandler())
register_schemas()
