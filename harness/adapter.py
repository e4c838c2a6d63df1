"""The one place that knows JSBSim property names: load, initialise, trim, read state, write commands.

Units at this boundary: JSBSim's feet, slugs and pounds are converted here; everything that leaves
is SI and radians (``controllers.types``). Position is flat-Earth from the start point (lat 0,
lon 0): x north, y east, h above sea level.
"""

from __future__ import annotations

import contextlib
import difflib
import functools
import math
import os
import sys
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, NamedTuple

import jsbsim

from aircraft.model import LIMIT_SETS
from aircraft.units import FT_M, LBF_N, PSF_PA, SLUG_KG, wrap_rad
from controllers.types import EffectorCommands, FlightState
from harness import kinematics as kin


# FlightState fields read straight from JSBSim, in the order of _STATE_PROPS.
_STATE_PROPS = (
    "simulation/sim-time-sec",
    "velocities/vt-fps",
    "aero/alpha-rad",
    "aero/beta-rad",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
    "position/lat-geod-rad",
    "position/long-gc-rad",
    "position/h-sl-meters",
    "attitude/phi-rad",
    "attitude/theta-rad",
    "attitude/psi-rad",
    "aero/qbar-psf",
    "velocities/mach",
    "propulsion/engine[0]/thrust-lbs",
    "propulsion/engine[1]/thrust-lbs",
    "inertia/mass-slugs",
    "fcs/stab-left-pos-rad",
    "fcs/stab-right-pos-rad",
    "fcs/aileron-pos-rad",
    "fcs/rudder-pos-rad",
    "fcs/tv-pitch-left-pos-rad",
    "fcs/tv-pitch-right-pos-rad",
    "fcs/tv-yaw-pos-rad",
    "forces/fbz-aero-lbs",
    "forces/fbz-prop-lbs",
    "position/h-agl-ft",
    "fcs/elevator-pos-rad",
    "fcs/stab-diff-pos-rad",
    "fcs/tv-pitch-pos-rad",
    "fcs/tv-roll-pos-rad",
    "gear/wow",
)

_COMMAND_PROPS = (
    "fcs/stab-left-cmd-rad",
    "fcs/stab-right-cmd-rad",
    "fcs/aileron-cmd-rad",
    "fcs/rudder-cmd-rad",
    "fcs/tv-pitch-cmd-rad",
    "fcs/tv-yaw-cmd-rad",
    "fcs/tv-roll-cmd-rad",
    "fcs/throttle-cmd-norm[0]",
    "fcs/throttle-cmd-norm[1]",
)


class Sample(NamedTuple):
    """One read of the plant: the controller's state and the extra quantities the log keeps."""

    state: FlightState
    nz_g: float            # eq. 5
    h_agl_m: float
    elevator_rad: float    # (dsl + dsr)/2, eq. 16
    stab_diff_rad: float   # (dsl - dsr)/2, eq. 16
    tv_pitch_rad: float    # mean nozzle pitch
    tv_roll_rad: float     # differential nozzle pitch
    thrust_lbf: float      # both engines
    on_ground: bool        # a landing-gear contact touches the ground
    logged: tuple[float, ...] = ()   # what the log keeps of this read, in LOGGED_FIELDS order


@dataclass(frozen=True)
class InitialCondition:
    """A flight condition given by airspeed, wind-axis angles and body rates (SI, rad)."""

    v_mps: float
    h_m: float
    alpha_rad: float = 0.0
    beta_rad: float = 0.0
    mu_rad: float = 0.0
    gamma_rad: float = 0.0
    chi_rad: float = 0.0
    p_rps: float = 0.0
    q_rps: float = 0.0
    r_rps: float = 0.0
    throttle: float = 1.0


TRIM_ALPHA_GUESSES_DEG = (0.0, 6.0, 12.0, 20.0)
_PILOT_ZERO = tuple((p, 0.0) for p in ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm",
                                       "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"))


_DONT_RUN_IC = 2   # FGFDMExec::ResetToInitialConditions flag: reset the models, no run_ic yet


class ICMismatchError(RuntimeError):
    """JSBSim's state after run_ic differs from the requested initial condition."""


class TrimError(RuntimeError):
    """JSBSim's trim did not converge."""


def _silence_jsbsim() -> None:
    jsbsim.FGJSBBase().debug_lvl = 0


@contextlib.contextmanager
def _stdout_silenced():
    """Route file descriptor 1 to /dev/null (JSBSim's trim prints its progress there)."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


class UnknownPropertyError(KeyError):
    """A property to set that the loaded aircraft does not have: ``args = (name, nearest or None)``."""


@functools.lru_cache(maxsize=4)
def _loaded(root: str, name: str) -> jsbsim.FGFDMExec:
    """Aircraft ``name`` under ``root`` loaded once per process, to ask which properties it has."""
    _silence_jsbsim()
    fdm = jsbsim.FGFDMExec(str(Path(root)), None)
    fdm.set_debug_level(0)
    if not fdm.load_model(name):
        raise RuntimeError(f"{root}: JSBSim could not load aircraft {name!r}")
    return fdm


def check_properties(root: str | os.PathLike, name: str, properties: Mapping[str, float],
                     fdm: jsbsim.FGFDMExec | None = None) -> None:
    """Raise UnknownPropertyError for the first of ``properties`` the aircraft (``fdm``, or the
    aircraft loaded from ``root``) does not have; JSBSim decides, as it would when setting it."""
    fdm = fdm or _loaded(str(root), name)
    pm = fdm.get_property_manager()
    for prop in properties:
        if not pm.hasNode(prop):
            catalog = [line.rsplit(" (", 1)[0].strip() for line in fdm.query_property_catalog("").splitlines()]
            near = difflib.get_close_matches(prop, catalog, n=1, cutoff=0.6)
            raise UnknownPropertyError(prop, near[0] if near else None)


class JSBSimAdapter:
    """A loaded JSBSim aircraft stepped at a fixed rate, seen through typed state and commands."""

    def __init__(self, root: str | os.PathLike, name: str, rate_hz: float, limit_set: str = "paper",
                 ground_h_m: float = 0.0, properties: Mapping[str, float] | None = None):
        _silence_jsbsim()
        self.fdm = jsbsim.FGFDMExec(str(Path(root)), None)
        self.fdm.set_debug_level(0)
        if not self.fdm.load_model(name):
            raise RuntimeError(f"{root}: JSBSim could not load aircraft {name!r}")
        self.dt_s = 1.0 / rate_hz
        self.fdm.set_dt(self.dt_s)
        pm = self.fdm.get_property_manager()
        missing = [p for p in _STATE_PROPS + _COMMAND_PROPS + ("fcs/limit-set",) if not pm.hasNode(p)]
        if missing:
            raise RuntimeError(f"aircraft {name!r} lacks JSBSim properties: {', '.join(missing)}")
        self._state_nodes = tuple(pm.get_node(p, False) for p in _STATE_PROPS)
        self._command_nodes = tuple(pm.get_node(p, False) for p in _COMMAND_PROPS)
        self._limit_set = LIMIT_SETS.index(limit_set)            # fcs/limit-set's value
        self.fdm["fcs/limit-set"] = self._limit_set
        self._properties = dict(properties or {})
        if self._properties:
            check_properties(root, name, self._properties, self.fdm)
        self._lat0_rad = 0.0
        self._lon0_rad = 0.0
        self._ground_h_m = ground_h_m
        self._place(max(0.0, ground_h_m))

    # --- initial conditions ---------------------------------------------------------------

    def _place(self, h_m: float) -> None:
        """Start point (lat 0, lon 0, altitude h above sea level, the ground at ``ground_h_m``) and
        the flat-Earth scales of x and y there."""
        meridian_m, normal_m = kin.local_radii_m(self._lat0_rad)
        self._north_m_per_rad = meridian_m + h_m
        self._east_m_per_rad = (normal_m + h_m) * math.cos(self._lat0_rad)
        self.fdm["ic/lat-geod-rad"] = self._lat0_rad
        self.fdm["ic/long-gc-rad"] = self._lon0_rad
        self.fdm["ic/terrain-elevation-ft"] = self._ground_h_m / FT_M
        self.fdm["ic/h-sl-ft"] = h_m / FT_M

    def speed_of_sound_mps(self, h_m: float) -> float:
        """Speed of sound of JSBSim's atmosphere at altitude h (m)."""
        self._place(h_m)
        self.fdm["ic/mach"] = 1.0
        return self.fdm["ic/vt-fps"] * FT_M

    def set_initial(self, ic: InitialCondition) -> None:
        """Set the state from body velocities and Euler angles (pilot and trim inputs zero), run_ic,
        and check that JSBSim holds the requested state."""
        phi, theta, psi = kin.euler_from_wind(ic.mu_rad, ic.gamma_rad, ic.chi_rad, ic.alpha_rad, ic.beta_rad)
        u, v, w = kin.body_velocity(ic.v_mps, ic.alpha_rad, ic.beta_rad)
        self._place(ic.h_m)
        for prop, value in (("ic/phi-rad", phi), ("ic/theta-rad", theta), ("ic/psi-true-rad", psi),
                            ("ic/u-fps", u / FT_M), ("ic/v-fps", v / FT_M), ("ic/w-fps", w / FT_M),
                            ("ic/p-rad_sec", ic.p_rps), ("ic/q-rad_sec", ic.q_rps),
                            ("ic/r-rad_sec", ic.r_rps)):
            self.fdm[prop] = value
        self._start(ic.throttle)
        self._check({"v_mps": ic.v_mps, "alpha_rad": ic.alpha_rad, "beta_rad": ic.beta_rad, "mu_rad": ic.mu_rad,
                     "gamma_rad": ic.gamma_rad, "chi_rad": ic.chi_rad, "p_rps": ic.p_rps, "q_rps": ic.q_rps,
                     "r_rps": ic.r_rps, "h_m": ic.h_m})

    def _check(self, wanted: dict[str, float], tol: float = 1e-6) -> None:
        """Raise ICMismatchError unless the state's fields equal ``wanted`` (relative ``tol``)."""
        s = self.read().state
        wrong = [f"{k}={getattr(s, k):.9g} (wanted {x:.9g})" for k, x in wanted.items()
                 if abs(wrap_rad(getattr(s, k) - x) if k.endswith("_rad") else getattr(s, k) - x)
                 > tol * max(1.0, abs(x))]
        if wrong:
            raise ICMismatchError("JSBSim initial state differs from the request: " + ", ".join(wrong))

    def trim(self, v_mps: float, h_m: float, gamma_rad: float = 0.0, chi_rad: float = 0.0) -> None:
        """Wings-level trim with JSBSim's trim at airspeed v, altitude h and flight path gamma.

        JSBSim's trim converges or not depending on where it starts, so it is tried from a few
        angles of attack, full trim first and then longitudinal trim (the same answer wings level).
        """
        for mode in (1, 0):
            for alpha0_deg in TRIM_ALPHA_GUESSES_DEG:
                self._place(h_m)
                for prop, value in (("ic/vt-fps", v_mps / FT_M), ("ic/alpha-rad", math.radians(alpha0_deg)),
                                    ("ic/beta-rad", 0.0), ("ic/phi-rad", 0.0), ("ic/gamma-rad", gamma_rad),
                                    ("ic/psi-true-rad", chi_rad), ("ic/p-rad_sec", 0.0),
                                    ("ic/q-rad_sec", 0.0), ("ic/r-rad_sec", 0.0)):
                    self.fdm[prop] = value
                self._start(0.5)
                with _stdout_silenced():
                    try:
                        self.fdm.do_trim(mode)
                    except jsbsim.TrimFailureError:
                        continue
                # the trim moves alpha, controls and throttle, never the flight condition asked for
                self._check({"v_mps": v_mps, "h_m": h_m, "gamma_rad": gamma_rad, "chi_rad": chi_rad,
                             "beta_rad": 0.0, "mu_rad": 0.0}, tol=1e-4)
                self._fold_trim_into_commands()
                return
        raise TrimError(f"JSBSim could not trim at v={v_mps:.6g} m/s, h={h_m:.6g} m, "
                        f"gamma={math.degrees(gamma_rad):.6g} deg")

    def _fold_trim_into_commands(self) -> None:
        """JSBSim's trim sets the pilot inputs (``fcs/pitch-trim-cmd-norm``, ...); move what they
        hold into the effector commands and zero them, so that every command is an absolute
        position, as a controller means it, and no trim offset eats into an effector's range."""
        s = self.read().state
        for prop, value in _PILOT_ZERO:
            self.fdm[prop] = value
        self.write(EffectorCommands(s.stab_left_rad, s.stab_right_rad, s.aileron_rad, s.rudder_rad,
                                    s.tv_pitch_rad, s.tv_yaw_rad, s.tv_roll_rad, self.throttle))

    def _start(self, throttle: float) -> None:
        """Reset every model (time 0, full tanks, filters and actuators at rest), then run_ic with
        the engines running at steady state, so each start is independent of earlier flights."""
        self.fdm.reset_to_initial_conditions(_DONT_RUN_IC)
        self.fdm["fcs/limit-set"] = self._limit_set
        for prop, value in (*self._properties.items(), *_PILOT_ZERO):
            self.fdm[prop] = value
        self.fdm["propulsion/set-running"] = -1
        self.write(EffectorCommands(throttle=throttle))
        if not self.fdm.run_ic():
            raise RuntimeError("JSBSim run_ic failed")
        self.fdm.get_propulsion().get_steady_state()

    @property
    def throttle(self) -> float:
        """Throttle command of the left engine (trim sets both alike)."""
        return self.fdm["fcs/throttle-cmd-norm[0]"]

    # --- stepping ---------------------------------------------------------------------------

    def read(self) -> Sample:
        """The current state as the controller and the log see it."""
        (t, vt_fps, alpha, beta, p, q, r, lat, lon, h_m, phi, theta, psi, qbar_psf, mach,
         thr_l, thr_r, mass_slug, dsl, dsr, da, dr, tvl, tvr, tvy, fz_aero, fz_prop, h_agl_ft,
         de, dsd, tvp, tvroll, wow) = map(_get_double, self._state_nodes)
        mu, gamma, chi = kin.wind_angles(phi, theta, psi, alpha, beta)
        x_m = (lat - self._lat0_rad) * self._north_m_per_rad     # flat Earth, see kin.local_radii_m
        y_m = (lon - self._lon0_rad) * self._east_m_per_rad
        mass_kg = mass_slug * SLUG_KG
        nz = kin.load_factor_nz(fz_aero * LBF_N, fz_prop * LBF_N, mass_kg)
        thrust_lbf = thr_l + thr_r
        logged = (t, vt_fps * FT_M, alpha, beta, mu, gamma, chi, p, q, r, x_m, y_m, h_m,
                  phi, theta, psi, qbar_psf * PSF_PA, mach, thr_l * LBF_N, thr_r * LBF_N, mass_kg,
                  dsl, dsr, da, dr, tvl, tvr, tvy, nz, de, dsd, tvp, tvroll, thrust_lbf)
        return _new_sample((_new_state(logged), nz, h_agl_ft * FT_M, de, dsd, tvp, tvroll, thrust_lbf,
                            wow != 0.0, logged))

    def write(self, cmd: EffectorCommands) -> None:
        """Send effector commands (rad) and throttle (both engines) to the flight control system."""
        for node, value in zip(self._command_nodes, (cmd.stab_left_rad, cmd.stab_right_rad, cmd.aileron_rad,
                                                     cmd.rudder_rad, cmd.tv_pitch_rad, cmd.tv_yaw_rad,
                                                     cmd.tv_roll_rad, cmd.throttle, cmd.throttle)):
            _set_double(node, value)

    def step(self, n: int = 1) -> None:
        """Advance JSBSim n fixed steps."""
        run = self.fdm.run
        for _ in range(n):
            run()


STATE_FIELDS = tuple(f.name for f in dataclasses.fields(FlightState))
# Sample.logged: the state's fields, then the Sample's quantities the log keeps.
LOGGED_FIELDS = (*STATE_FIELDS, "nz_g", "elevator_rad", "stab_diff_rad", "tv_pitch_rad", "tv_roll_rad", "thrust_lbf")

# Property node methods called unbound, ``map(_get_double, nodes)``: a third cheaper than calling
# each node's bound method.
_get_double = jsbsim.FGPropertyNode.get_double_value
_set_double = jsbsim.FGPropertyNode.set_double_value


def _new_state(values: tuple[float, ...]) -> FlightState:
    """FlightState from its field values in declaration order (the first ``len(STATE_FIELDS)`` of
    ``values``). Filling ``__dict__`` directly gives the same object as ``FlightState(*values)`` in
    a third of the time (the frozen dataclass's ``__init__`` costs a third of a JSBSim step); tests
    check the equality."""
    state = object.__new__(FlightState)
    state.__dict__.update(zip(STATE_FIELDS, values))
    return state


def _new_sample(fields: tuple) -> Sample:
    """Sample(*fields) without the NamedTuple's Python-level ``__new__`` (half its cost)."""
    return tuple.__new__(Sample, fields)
