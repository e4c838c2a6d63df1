"""The controller types a scenario can name, in one place: ``[controller] type = "<name>"``.

A type (``ControllerType``) is its parameter dataclass (``from_mapping(keys, source)``: the scenario's ``[controller]``
keys other than ``type``, validated, raising ``aircraft.errors.InputError``; ``describe()``: one
help line per key with its range and default) and a factory ``build(params, context)`` that returns
a ``controllers.types.Controller``. The harness reads this registry for the scenario schema, for
``harv run --help`` and to build the controller; nothing else knows the type names.

Types from outside the package register through the entry-point group ``harv.controllers``: an
entry point names a callable that is called with no arguments and registers its types (with
``register``). They are loaded the first time the registry is read.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
import importlib
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any

from aircraft.effectors import EffectorTable
from aircraft.errors import InputError, did_you_mean
from controllers.types import Controller, EffectorCommands

ENTRY_POINT_GROUP = "harv.controllers"
BUILTIN = ("controllers.openloop", "controllers.ndi", "controllers.indi")   # with a CONTROLLER_TYPE, in help order


@dataclass(frozen=True)
class ControllerContext:
    """What a controller may be built from.

    ``airframe()`` reads the aircraft's on-board model (``aircraft.model.Airframe``, with the
    scenario's limit properties applied) when a controller asks for it; ``initial`` holds the
    commands and throttle at the start (after a trim, the trim's); ``model_factors`` are the
    on-board model's drawn errors ({coefficient: factor}, ``harness.uncertainty``); ``dt_s`` is
    the controller period.
    """

    aircraft: str
    effectors: EffectorTable
    airframe: Callable[[], Any]
    initial: EffectorCommands
    dt_s: float
    model_factors: Mapping[str, float] = field(default_factory=dict)


@dataclass(frozen=True)
class ControllerType:
    """One registered type. ``needs_reference``: a scenario must give a ``[reference]``;
    ``limit_set(params)``: the limit set the plant must fly with for these parameters (None: the
    scenario's); ``uncertain``: it has an on-board model and measurements that ``[uncertainty]``
    can perturb; ``channels(params)``: the reference channels it reads (the scenario's
    ``[reference] channels`` gain them)."""

    name: str
    params: type
    build: Callable[[Any, ControllerContext], Controller]
    needs_reference: bool = False
    limit_set: Callable[[Any], str | None] | None = None
    uncertain: bool = False
    summary: str = ""
    channels: Callable[[Any], tuple[str, ...]] | None = None


_TYPES: dict[str, ControllerType] = {}
_plugins_loaded = False


def register(controller_type: ControllerType) -> ControllerType:
    """Add a type (its name must be new)."""
    if controller_type.name in _TYPES:
        raise ValueError(f"controller type {controller_type.name!r} is registered already")
    _TYPES[controller_type.name] = controller_type
    return controller_type


def _load_plugins() -> None:
    global _plugins_loaded
    if _plugins_loaded:
        return
    _plugins_loaded = True
    for entry in metadata.entry_points(group=ENTRY_POINT_GROUP):
        entry.load()()


def types() -> dict[str, ControllerType]:
    """Every registered type by name (the package's and the plugins')."""
    _load_builtin()
    _load_plugins()
    return dict(_TYPES)


def get(name: str, where: str) -> ControllerType:
    """The type called ``name``; InputError starting with ``where`` (the file and the key) if
    there is none."""
    known = types()
    if name not in known:
        raise InputError(f"{where}: expected one of {', '.join(map(repr, known))}, got "
                         f"{name!r}{did_you_mean(name, known)}")
    return known[name]


def _load_builtin() -> None:
    """The package's own types: each module of ``BUILTIN`` declares its ``CONTROLLER_TYPE``."""
    for module in BUILTIN:
        controller_type = importlib.import_module(module).CONTROLLER_TYPE
        _TYPES.setdefault(controller_type.name, controller_type)
