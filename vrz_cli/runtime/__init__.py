"""The vrz runtime: the web page ``vrz serve`` serves (three.js, three-vrm, WebXR).

The page's sources are in ``src/`` (``index.html``, ``main.js``,
``runtime.css``, ``xr-emulate.js``); ``build.mjs`` bundles them with
esbuild, from the npm packages pinned in the repository's package.json,
into ``dist/`` (``scripts/setup.sh`` runs it). Nothing is loaded from a
network: the bundle holds three.js and three-vrm, and the server serves
``dist/`` as ``/runtime/<file>``. The wheel ships ``dist/``.

:func:`runtime_dir` is the folder of the built page for a server to serve.
"""

from __future__ import annotations

from pathlib import Path

from vrz_cli.errors import ExternalToolError

_HERE = Path(__file__).resolve().parent
#: What ``build.mjs`` writes; a build missing any of them is not served.
RUNTIME_FILES = ("index.html", "runtime.js", "runtime.css", "xr-emulate.js")
BUILD_HINT = ("run scripts/setup.sh in the vrz repository (or `node vrz_cli/runtime/build.mjs` after `npm ci`)"
              " to build the runtime page")


class RuntimeMissingError(ExternalToolError):
    """The built runtime page (``vrz_cli/runtime/dist``) is missing or incomplete (exit 1)."""


def runtime_dir(folder: Path | None = None) -> Path:
    """The folder of the built runtime page: ``index.html`` and the bundled JS and CSS.

    ``folder`` overrides the built-in ``dist/`` (tests). Raises
    :class:`RuntimeMissingError` naming the missing file and how to build
    it when the build has not been run.
    """
    folder = _HERE / "dist" if folder is None else Path(folder)
    for name in RUNTIME_FILES:
        if not (folder / name).is_file():
            raise RuntimeMissingError(f"the runtime page is not built: {name!r} is missing; {BUILD_HINT}",
                                      where=str(folder))
    return folder


__all__ = ["BUILD_HINT", "RUNTIME_FILES", "RuntimeMissingError", "runtime_dir"]
