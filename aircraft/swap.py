"""Fly the same aircraft with another aerodynamics file, without touching the shipped XML."""

from __future__ import annotations

import os
import re
import shutil
from pathlib import Path

from aircraft import DEFAULT_AIRCRAFT, aircraft_dir
from aircraft.errors import InputError
from aircraft.model import read_aero

_AERO_ELEMENT = re.compile(r'<aerodynamics\s+file="[^"]*"\s*/>')


def aero_override_root(aero_file: str | os.PathLike, workdir: str | os.PathLike,
                       name: str = DEFAULT_AIRCRAFT, root: str | os.PathLike | None = None) -> Path:
    """A JSBSim root under ``workdir`` whose aircraft ``name`` is the shipped one with its
    ``<aerodynamics file=...>`` pointing at a copy of ``aero_file``. Returns that root."""
    aero_file = Path(aero_file)
    read_aero(aero_file)  # validate before anything is written
    source = aircraft_dir(name, root)
    target = Path(workdir) / "aircraft" / name
    if target.exists():
        raise InputError(f"{target}: already exists; give an empty work folder")
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("aero"))
    (target / "aero").mkdir()
    shutil.copyfile(aero_file, target / "aero" / aero_file.name)
    main = target / f"{name}.xml"
    text, count = _AERO_ELEMENT.subn(f'<aerodynamics file="aero/{aero_file.stem}"/>', main.read_text())
    if count != 1:
        raise InputError(f"{source / (name + '.xml')}: expected one <aerodynamics file=\"...\"/> element")
    main.write_text(text)
    return Path(workdir).resolve()
