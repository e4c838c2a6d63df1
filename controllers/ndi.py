"""The paper's two-time-scale dynamic-inversion controller (section 4) with control allocation.

Outer loop (``controllers.outer``): alpha, beta, mu -> commanded body rates (eq. 27-28).
Inner loop (``controllers.inner``): body rates -> required moments (eq. 20-24).
Allocation (``controllers.allocation``): moments -> effector positions (eq. 25), by a registered
allocator (``controllers.allocation.ALLOCATORS``). The commands (alpha, mu, and beta and throttle
when the reference gives them) come from the reference at each step; without them beta_c = 0 (the
Herbst manoeuvre) and the throttle is ``throttle`` (1, maximum afterburner: the paper's
assumption 4).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass


from aircraft.model import Airframe
from controllers import inner
from controllers.inversion import (AILERON_LIMITS, AILERON_MODES, InversionController, InversionParams,
                                   reference_channels)
from controllers.onboard import evaluate, positions
from controllers.registry import ControllerContext, ControllerType
from controllers.types import EffectorCommands, FlightState

__all__ = ["AILERON_LIMITS", "AILERON_MODES", "NDIController", "NDIParams", "PRESETS", "CONTROLLER_TYPE"]


@dataclass(frozen=True)
class NDIParams(InversionParams):
    """Gains (1/s), desired-rate clips (deg/s), allocator and modes of the controller.

    ``aileron`` "unconstrained" or "constrained" (eq. 26) chooses the paper's gain set and, unless
    ``limit_set`` is given, the limit set: "paper-free-aileron" or "paper". When constrained,
    ``aileron_limit`` says what the limit set's aileron limits (eq. 26: +-24 deg) bind:
    "total-equivalent" (the paper's delta_a, section 4.1: the aileron and the differential
    stabilator together, by their rolling moment, see
    ``controllers.allocation.equivalent_aileron_limit``) or "surface" (the aileron surface alone,
    leaving the differential stabilator free); unconstrained, it has no effect. The field defaults
    are the "unconstrained" preset. ``model_aero`` (a path, relative to the scenario file's folder
    in a mapping) makes the on-board model read another aerodynamics file than the plant flies.
    """

    @classmethod
    def presets(cls) -> Mapping[str, NDIParams]:
        return PRESETS


PRESETS = {
    "unconstrained": NDIParams(),
    "constrained": NDIParams(k_alpha=5.0, k_beta=5.0, k_mu=5.0, aileron="constrained"),
}

_EXTRA_KEYS = ("p_cmd_dps", "q_cmd_dps", "r_cmd_dps", "l_req_nm", "m_req_nm", "n_req_nm",
               "l_ach_nm", "m_ach_nm", "n_ach_nm", "alpha_ref_deg", "beta_ref_deg", "mu_ref_deg")


class NDIController(InversionController):
    """Two-time-scale dynamic inversion (``controllers.types.Controller``).

    Holds only what must persist between steps: the WLS active set (warm start), the previous
    command and its time. The WLS rate box is centred on the previous command, not on the
    measured positions: the actuators lag their command (first order, 30-40 rad/s), and a box
    around the position would hold them to a fraction of their rate limit.
    Extras: commanded rates, required and achieved (model) moments, the reference, every
    command in degrees (``<effector>_cmd_deg``), the total equivalent aileron of the command
    (``aileron_equiv_cmd_deg``, the paper's delta_a; NaN where the aileron has no roll authority,
    ``controllers.allocation.aileron_rolls``) and saturation flags, 1.0 when an effector is
    commanded to a position limit (``sat_aileron``: the surface or, when it is limited, the total
    equivalent aileron; ``sat_tv_pitch``: either nozzle; ``sat_tv_roll``: either nozzle with roll
    vectoring on).
    """

    def __init__(self, params: NDIParams, airframe: Airframe, aero_scale: Mapping[str, float] | None = None):
        """``aero_scale`` ({coefficient: factor}) multiplies the on-board model's coefficients:
        its errors, in an uncertainty study; the plant is not changed."""
        super().__init__(params, airframe, aero_scale)

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        u_now = positions(state)
        point_now = evaluate(self.model, state, u_now)
        command, rates_cmd = self.outer.rates(self.model, state, point_now, u_now, reference)
        omega = (state.p_rps, state.q_rps, state.r_rps)
        moment_req = inner.required_moments(self.model.inertia_rows, omega, rates_cmd, self._inner_gains)

        result, aileron, u = self.allocate(t_s, state, moment_req, u_now, point_now)

        commanded, command_extras = self.allocation_limits.command_extras(u, aileron)
        extras = dict(zip(_EXTRA_KEYS, (*map(math.degrees, rates_cmd), *moment_req, *result.moment_nm,
                                        *map(math.degrees, command))))
        extras.update(command_extras)
        return EffectorCommands(commanded, reference.get("throttle", self.params.throttle), extras)


def _build(params: NDIParams, context: ControllerContext) -> NDIController:
    return NDIController(params, context.airframe(), aero_scale=context.model_factors)


CONTROLLER_TYPE = ControllerType("ndi", NDIParams, _build, needs_reference=True,
                                 limit_set=lambda params: params.resolved_limit_set, uncertain=True,
                                 summary="the paper's two-time-scale dynamic inversion with allocation",
                                 channels=reference_channels)
