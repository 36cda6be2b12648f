"""Where the study's preset configuration (``paper.yaml``) is found: one function.

The preset ships as package data of ``tribosim`` (``tribosim/data/paper.yaml``; the
repository's ``config/paper.yaml``, the file a user edits, is a link to it), so it is
found the same way from a source tree, an editable or wheel install and a colcon
install. ``tribosim`` (its default ``--config``) and a node started without
parameters (:func:`tribo_common.ros.params.sections_or_preset`) both ask here. The
lookup does not import ``tribosim`` (which depends on the node packages); it only
locates the package.
"""
from __future__ import annotations

import importlib.util
import os
from pathlib import Path

#: Environment variable naming the configuration a node falls back to without parameters.
PRESET_ENV = "TRIBOSIM_CONFIG"


def packaged_preset() -> Path | None:
    """``tribosim/data/paper.yaml`` of the installed ``tribosim`` package, or None."""
    spec = importlib.util.find_spec("tribosim")
    if spec is None or not spec.submodule_search_locations:
        return None
    for folder in spec.submodule_search_locations:
        path = Path(folder) / "data" / "paper.yaml"
        if path.is_file():
            return path
    return None


def preset_file() -> Path | None:
    """The configuration a node started without parameters uses: ``$TRIBOSIM_CONFIG``
    when set, else :func:`packaged_preset`."""
    env = os.environ.get(PRESET_ENV)
    return Path(env) if env else packaged_preset()
