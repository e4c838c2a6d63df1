"""The typed state a controller sees and the effector commands it returns.

These are the only types shared between the harness (which fills them from JSBSim) and the
controllers (which never import the harness). SI units and radians throughout, as the names say.
Angles follow the paper's definitions: v, chi, gamma, alpha, beta, mu of eq. set 1.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol


@dataclass(frozen=True)
class FlightState:
    """Aircraft state at one instant (flat Earth, x north, y east, h up)."""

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
    thrust_left_n: float
    thrust_right_n: float
    mass_kg: float
    # Effector positions as the actuators hold them now (rad); paper signs, see EffectorCommands.
    stab_left_rad: float = 0.0
    stab_right_rad: float = 0.0
    aileron_rad: float = 0.0
    rudder_rad: float = 0.0
    tv_pitch_left_rad: float = 0.0
    tv_pitch_right_rad: float = 0.0
    tv_yaw_rad: float = 0.0

    @property
    def thrust_n(self) -> float:
        """Total thrust of both engines (N)."""
        return self.thrust_left_n + self.thrust_right_n

    @property
    def tv_pitch_rad(self) -> float:
        """Symmetric nozzle pitch, the mean of the two (rad; EffectorCommands.tv_pitch_rad)."""
        return 0.5 * (self.tv_pitch_left_rad + self.tv_pitch_right_rad)

    @property
    def tv_roll_rad(self) -> float:
        """Differential nozzle pitch, half right minus left (rad; EffectorCommands.tv_roll_rad)."""
        return 0.5 * (self.tv_pitch_right_rad - self.tv_pitch_left_rad)


@dataclass(frozen=True)
class EffectorCommands:
    """Commanded effector positions (rad) and throttle.

    Signs: stabilator and aileron trailing edge down positive (eq. 16: de = (dsl+dsr)/2,
    da = (dsl-dsr)/2); rudder positive trailing edge left (nose-left yaw); tv_pitch positive puts
    thrust along +z body (down), a nose-up moment (paper's delta_pv, eq. 2); tv_yaw positive puts
    thrust along +y body (right), a nose-left moment; tv_roll is the differential nozzle pitch
    (left nozzle tv_pitch - tv_roll, right nozzle tv_pitch + tv_roll), positive rolls right.
    ``throttle`` is 0..1 for both engines, 1 = maximum afterburner. ``extras`` are logged as columns.
    """

    stab_left_rad: float = 0.0
    stab_right_rad: float = 0.0
    aileron_rad: float = 0.0
    rudder_rad: float = 0.0
    tv_pitch_rad: float = 0.0
    tv_yaw_rad: float = 0.0
    tv_roll_rad: float = 0.0
    throttle: float = 1.0
    extras: dict[str, float] = field(default_factory=dict)


class Controller(Protocol):
    """What the harness loop calls: ``reset`` once, then ``step`` every controller period."""

    def reset(self, initial_state: FlightState) -> None: ...

    def step(self, t_s: float, state: FlightState) -> EffectorCommands: ...
