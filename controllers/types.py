"""The typed state a controller sees and the effector commands it returns.

These are the only types shared between the harness (which fills them from JSBSim) and the
controllers (which never import the harness), with the protocols of a controller and a
reference. SI units and radians throughout, as the names say. Angles follow the paper's
definitions: v, chi, gamma, alpha, beta, mu of eq. set 1.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator, Mapping
from types import MappingProxyType
from typing import NamedTuple, Protocol

import numpy as np


class FlightState(NamedTuple):
    """Aircraft state at one instant (flat Earth, x north, y east, h up), as the controller sees it.

    A NamedTuple, immutable: ``state._replace(alpha_rad=...)`` gives a changed copy. The harness
    builds one every step, and a tuple is built in a third of the time a frozen dataclass takes.
    """

    t_s: float
    v_mps: float          # true airspeed
    alpha_rad: float
    beta_rad: float
    mu_rad: float         # wind-axis (velocity-vector) bank angle
    gamma_rad: float      # flight-path angle
    chi_rad: float        # heading of the velocity vector
    p_rps: float          # body roll rate
    q_rps: float
    r_rps: float
    x_m: float
    y_m: float
    h_m: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    qbar_pa: float
    mach: float
    mass_kg: float
    pdot_rps2: float = 0.0          # body angular accelerations (JSBSim's accelerations/pdot-rad_sec2, ...)
    qdot_rps2: float = 0.0
    rdot_rps2: float = 0.0
    thrust_n: tuple[float, ...] = ()        # per engine, in the aircraft's engine order
    effectors_rad: tuple[float, ...] = ()   # where the actuators are, in its effector table's order

    @property
    def thrust_total_n(self) -> float:
        """Total thrust of all engines (N)."""
        return sum(self.thrust_n)


class EffectorCommands(NamedTuple):
    """Commanded values of the aircraft's command channels and the throttle (a NamedTuple: a
    controller builds one every step, in half the time of a frozen dataclass).

    ``commands`` are in the order of the aircraft's ``EffectorTable.channels`` (rad for a ``-rad``
    channel, -1..1 for a ``-norm`` one); empty means every channel at zero. The HARV's channels
    (``aircraft/f18harv/effectors.toml``), paper signs: stabilator and aileron trailing edge down
    positive (eq. 16: de = (dsl+dsr)/2, da = (dsl-dsr)/2); rudder positive trailing edge left
    (nose-left yaw); tv_pitch positive puts thrust along +z body (down), a nose-up moment (the
    paper's delta_pv, eq. 2); tv_yaw positive puts thrust along +y body (right), a nose-left moment;
    tv_roll is the differential nozzle pitch (left nozzle tv_pitch - tv_roll, right nozzle
    tv_pitch + tv_roll), positive rolls right. ``throttle`` is 0..1 for every engine, 1 = maximum
    afterburner. ``extras`` are logged as columns (a dict or a ``Row``).
    """

    commands: tuple[float, ...] = ()
    throttle: float = 1.0
    extras: Mapping[str, float] = MappingProxyType({})


class Row(Mapping[str, float]):
    """One row of values (a sequence: an array, a tuple, a list) under a fixed tuple of names, read
    as a mapping {name: value}. What the simulation hands a controller as the reference at a tick
    (the reference's channels and their values, no dict built), and what a compiled controller step
    returns as its extras instead of a dict (building a dict of 30 floats costs more than the
    step's arithmetic). ``names`` is the same tuple object every step, so that a reader can map
    names to positions once (the simulation copies a controller's ``values`` into its log row as
    they are; ``controllers.inversion.StepInput`` takes the reference's)."""

    __slots__ = ("names", "values")

    def __init__(self, names: tuple[str, ...], values):
        self.names, self.values = names, values

    @classmethod
    def of(cls, mapping: Mapping[str, float]) -> Row:
        """The row of ``mapping``'s items, in its order."""
        return cls(tuple(mapping), tuple(mapping.values()))

    def __getitem__(self, key: str) -> float:
        return float(self.values[_positions(self.names)[key]])

    def __iter__(self) -> Iterator[str]:
        return iter(self.names)

    def __len__(self) -> int:
        return len(self.names)


def as_row(reference: Mapping[str, float]) -> Row:
    """``reference`` as a ``Row``: itself if it is one (what the simulation hands a controller),
    else the row of its items (a caller of the Python API, a plugin wrapping a built-in
    controller, may hand a dict)."""
    return reference if type(reference) is Row else Row.of(reference)


@functools.lru_cache(maxsize=64)
def _positions(names: tuple[str, ...]) -> dict[str, int]:
    return {name: i for i, name in enumerate(names)}


class Reference(Protocol):
    """A reference trajectory: ``at(t_s)`` gives the values of ``channels`` at that time.

    Channel names carry their units as state names do: any of ``alpha_rad``, ``beta_rad``,
    ``mu_rad``, ``gamma_rad``, ``chi_rad``, ``v_mps``, ``throttle``, ``tv_pitch_rad``,
    ``tv_yaw_rad``; the log records each as ``<quantity>_ref_<unit>`` (``alpha_ref_deg``).
    """

    channels: tuple[str, ...]
    duration_s: float

    def at(self, t_s: float) -> tuple[float, ...]: ...

    def at_times(self, times_s: np.ndarray) -> np.ndarray:
        """``at`` at each of ``times_s``: one row each."""


class Controller(Protocol):
    """What the simulation calls: ``reset`` once, then ``step`` every controller period with the
    state and the reference's values at that time (a ``Row``: read it as ``{channel: value}``;
    empty without a reference)."""

    def reset(self, initial_state: FlightState) -> None: ...

    def step(self, t_s: float, state: FlightState, reference: Row) -> EffectorCommands: ...
