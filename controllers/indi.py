"""Incremental nonlinear dynamic inversion (INDI) with control allocation.

The outer loop is the dynamic inversion's (``controllers.outer.commanded_rates``, eq. 27-28 of the
paper): alpha, beta, mu -> commanded body rates omega_c. The inner loop is incremental
(Sieberling, Chu & Mulder, JGCD 2010; Smeur, Chu & de Croon, JGCD 2016): with nu = k_omega
(omega_c - omega) the desired angular acceleration, the measured angular acceleration omega_dot_0
(JSBSim's, ``FlightState.pdot_rps2, qdot_rps2, rdot_rps2``) and the measured effector positions u_0
(``FlightState.effectors_rad``), both through one low-pass filter (``LowPass2``) so that they stay
in step (omega_dot_f, u_f), the moment increment is

    dM = I (nu - omega_dot_f)

and the allocator (``controllers.allocation.allocate``) finds u with B(u_f) (u - u_f) = dM within
the position box (and, for an allocator with a rate box, the rate box around the previous
command): it is linearised at u_f and asked for M(u_f) + dM, where M and B are the on-board model
at u_f. Everything in M other than its change with u cancels: only the control effectiveness B
comes from the model, which is why INDI tolerates errors in the model's static, damping and
moment terms (and the gyroscopic term omega x I omega, which the measured acceleration contains).

The commands come from the reference at each step (alpha, mu; beta 0 and the ``throttle``
parameter unless the reference gives them), as for ``controllers.ndi``, whose parameters, limit
sets and logged commands this controller shares (``controllers.inversion``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from aircraft.errors import InputError
from aircraft.model import Airframe
from controllers.inversion import InversionController, InversionParams, positive, reference_channels
from controllers.onboard import evaluate, positions
from controllers.registry import ControllerContext, ControllerType
from controllers.types import EffectorCommands, FlightState

# The default cutoff of the filter on omega_dot and u (Hz). The filter delays both signals by about
# sqrt(2) / (2 pi f_c) at low frequency (22 ms at 10 Hz), a delay inside the inner loop; the
# cutoff must stay well above the inner loop (k_omega up to 30 1/s, 4.8 Hz) and the actuators
# (first-order lags of 30-40 rad/s, 5-6 Hz), and below the controller's Nyquist frequency (60 Hz at
# 120 Hz). JSBSim's accelerations carry no sensor noise, but they jump with every rate-limited
# actuator move; 10 Hz smooths those and keeps the delay near one actuator time constant.
FILTER_HZ = 10.0


class LowPass2:
    """Second-order Butterworth low-pass filter (damping 1/sqrt(2), unit gain at DC) on a vector,
    discretised at ``dt_s`` by the bilinear transform with the cutoff pre-warped, so that the
    discrete filter's gain at ``cutoff_hz`` is exactly 1/sqrt(2).

    ``reset(x0)`` puts it at rest at ``x0`` (the output is ``x0`` until the input changes);
    ``__call__(x)`` filters one sample and returns the output (a list). Every channel of the vector
    goes through the same coefficients: the INDI controller passes the angular accelerations and
    the effector positions through one filter so that they are delayed alike.
    """

    def __init__(self, cutoff_hz: float, dt_s: float, size: int):
        nyquist_hz = 0.5 / dt_s
        if not 0.0 < cutoff_hz < nyquist_hz:
            raise ValueError(f"filter cutoff {cutoff_hz:g} Hz: must be above 0 and below the Nyquist "
                             f"frequency {nyquist_hz:g} Hz of a {dt_s:g} s period")
        self.cutoff_hz, self.dt_s, self.size = cutoff_hz, dt_s, size
        k = math.tan(math.pi * cutoff_hz * dt_s)
        norm = 1.0 / (1.0 + math.sqrt(2.0) * k + k * k)
        self.b = (k * k * norm, 2.0 * k * k * norm, k * k * norm)
        self.a = (2.0 * (k * k - 1.0) * norm, (1.0 - math.sqrt(2.0) * k + k * k) * norm)
        self._x1 = self._x2 = self._y1 = self._y2 = None

    @property
    def primed(self) -> bool:
        return self._x1 is not None

    def reset(self, x0: Sequence[float]) -> None:
        x0 = [float(x) for x in x0]
        if len(x0) != self.size:
            raise ValueError(f"filter of {self.size} channels reset with {len(x0)}")
        self._x1, self._x2, self._y1, self._y2 = x0, x0, x0, x0

    def __call__(self, x: Sequence[float]) -> list[float]:
        if self._x1 is None:
            self.reset(x)
        b0, b1, b2 = self.b
        a1, a2 = self.a
        y = [b0 * xn + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2
             for xn, x1, x2, y1, y2 in zip(x, self._x1, self._x2, self._y1, self._y2)]
        self._x2, self._x1 = self._x1, [float(v) for v in x]
        self._y2, self._y1 = self._y1, y
        return y


@dataclass(frozen=True)
class INDIParams(InversionParams):
    """The dynamic inversion's parameters (``controllers.ndi.NDIParams``: gains, clips, allocator,
    aileron modes, limit set, ``model_aero``, throttle; the same presets) and the cutoff of the
    filter on the measured angular accelerations and effector positions, ``filter_hz``.

    ``k_p, k_q, k_r`` are the inner loop's k_omega: nu = k_omega (omega_c - omega), as in the DI's
    eq. 20.
    """

    filter_hz: float = FILTER_HZ

    @classmethod
    def presets(cls) -> Mapping[str, INDIParams]:
        return PRESETS

    @classmethod
    def own_values(cls, mapping: Mapping[str, object], where: str) -> dict[str, object]:
        if "filter_hz" in mapping:
            return {"filter_hz": positive(mapping["filter_hz"], "filter_hz", where, math.inf, "Hz")}
        return {}

    @classmethod
    def own_describe(cls) -> list[str]:
        return [f"filter_hz          cutoff (Hz, > 0, below the controller's Nyquist frequency) of the low-pass "
                f"filter on the measured angular accelerations and effector positions; default {FILTER_HZ:g}"]


PRESETS = {
    "unconstrained": INDIParams(),
    "constrained": INDIParams(k_alpha=5.0, k_beta=5.0, k_mu=5.0, aileron="constrained"),
}

_EXTRA_KEYS = ("p_cmd_dps", "q_cmd_dps", "r_cmd_dps", "pdot_des_dps2", "qdot_des_dps2", "rdot_des_dps2",
               "pdot_f_dps2", "qdot_f_dps2", "rdot_f_dps2", "dl_req_nm", "dm_req_nm", "dn_req_nm",
               "dl_ach_nm", "dm_ach_nm", "dn_ach_nm")


class INDIController(InversionController):
    """Incremental nonlinear dynamic inversion (``controllers.types.Controller``).

    Holds what persists between steps: the filter (``filter``: one ``LowPass2`` over the three
    angular accelerations and the seven effector positions, in that order), the WLS active set
    and the previous command and its time (the WLS rate box is centred on the previous command,
    as the DI's). ``filtered`` is the filter's last output.
    Extras: commanded rates (``p_cmd_dps``...), desired angular accelerations nu
    (``pdot_des_dps2``...), the filtered measured ones (``pdot_f_dps2``...), the required moment
    increment dM (``dl_req_nm``...) and the one the allocation achieves in the model, B (u - u_f)
    (``dl_ach_nm``...), then the DI's: every command in degrees (``<channel>_cmd_deg``), the total
    equivalent aileron of the command (``aileron_equiv_cmd_deg``) and the saturation flags
    (``sat_*``, ``controllers.inversion.AllocationLimits.command_extras``).
    """

    def __init__(self, params: INDIParams, airframe: Airframe, dt_s: float,
                 aero_scale: Mapping[str, float] | None = None):
        """``dt_s`` is the controller period (the filter's sample time); ``aero_scale``
        ({coefficient: factor}) multiplies the on-board model's coefficients (its errors)."""
        super().__init__(params, airframe, dt_s, aero_scale)
        self.filter = LowPass2(params.filter_hz, dt_s, 3 + len(self.effectors.effectors))
        self.filtered: list[float] | None = None
        self._inertia = self.model.inertia_kgm2
        self._inner_gains = np.array(self._inner_gains)

    @staticmethod
    def measured(state: FlightState) -> tuple[float, ...]:
        """What the filter takes: the angular accelerations (rad/s^2) and the effector positions (rad)."""
        return (state.pdot_rps2, state.qdot_rps2, state.rdot_rps2, *state.effectors_rad)

    def reset(self, initial_state: FlightState) -> None:
        super().reset(initial_state)
        self.filter.reset(self.measured(initial_state))
        self.filtered = None

    def step(self, t_s: float, state: FlightState, reference: Mapping[str, float]) -> EffectorCommands:
        u_now = positions(state)
        point_now = evaluate(self.model, state, u_now)
        command, rates_cmd = self.outer.rates(self.model, state, point_now, u_now, reference)

        self.filtered = filtered = self.filter(self.measured(state))
        omega_dot_f, u_f = np.array(filtered[:3]), np.array(filtered[3:])
        omega = np.array((state.p_rps, state.q_rps, state.r_rps))
        nu = self._inner_gains * (np.array(rates_cmd) - omega)
        d_moment = self._inertia @ (nu - omega_dot_f)

        point_f = evaluate(self.model, state, u_f)
        u, moment, aileron = self.allocate(t_s, point_f, point_f.moment_nm + d_moment, u_f)

        commanded, command_extras = self.allocation_limits.command_extras(u, aileron)
        achieved = moment - point_f.moment_nm
        extras = dict(zip(_EXTRA_KEYS, (*map(math.degrees, rates_cmd), *np.degrees(nu).tolist(),
                                        *np.degrees(omega_dot_f).tolist(), *d_moment.tolist(), *achieved.tolist())))
        extras.update(command_extras)
        return EffectorCommands(commanded, reference.get("throttle", self.params.throttle), extras)


def _build(params: INDIParams, context: ControllerContext) -> INDIController:
    nyquist_hz = 0.5 / context.dt_s
    if not params.filter_hz < nyquist_hz:
        raise InputError(f"[controller] filter_hz: {params.filter_hz:g} Hz is not below the controller's Nyquist "
                         f"frequency, {nyquist_hz:g} Hz (a {context.dt_s:g} s period)")
    return INDIController(params, context.airframe(), context.dt_s, aero_scale=context.model_factors)


CONTROLLER_TYPE = ControllerType("indi", INDIParams, _build, needs_reference=True,
                                 limit_set=lambda params: params.resolved_limit_set, uncertain=True,
                                 summary="incremental nonlinear dynamic inversion (DI outer loop, incremental "
                                         "inner loop on filtered angular accelerations) with allocation",
                                 channels=reference_channels)
