"""The F-18 HARV as JSBSim XML, and where to find it.

The JSBSim *root* is the folder that holds ``aircraft/<name>/<name>.xml``. This package *is* that
``aircraft/`` folder, so the root is its parent: the repository root in a checkout, and
``site-packages`` in an installed copy (the XML ships as package data). One lookup, in this order:

1. an explicit ``root`` argument;
2. the environment variable ``HARV_JSBSIM_ROOT``;
3. the parent folder of this package.
"""

from __future__ import annotations

import os
from pathlib import Path

DEFAULT_AIRCRAFT = "f18harv"
ROOT_ENV = "HARV_JSBSIM_ROOT"


def jsbsim_root(root: str | os.PathLike | None = None) -> Path:
    """The JSBSim root folder (the one containing ``aircraft/``), resolved as the module says."""
    if root is None:
        root = os.environ.get(ROOT_ENV) or Path(__file__).resolve().parent.parent
    path = Path(root).resolve()
    if not (path / "aircraft").is_dir():
        raise FileNotFoundError(f"{path}: not a JSBSim root (no aircraft/ folder in it)")
    return path


def aircraft_dir(name: str = DEFAULT_AIRCRAFT, root: str | os.PathLike | None = None) -> Path:
    """The folder of aircraft ``name`` (``<root>/aircraft/<name>``); it must hold ``<name>.xml``."""
    path = jsbsim_root(root) / "aircraft" / name
    if not (path / f"{name}.xml").is_file():
        raise FileNotFoundError(f"{path / (name + '.xml')}: aircraft file not found")
    return path
