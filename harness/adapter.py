"""The one place that knows JSBSim property names: load, initialise, trim, read state, write commands.

Units at this boundary: JSBSim's feet, slugs and pounds are converted here; everything that leaves
is SI and radians (``controllers.types``). Position is flat-Earth from the start point (lat 0,
lon 0): x north, y east, h above sea level.
"""

from __future__ import annotations

import collections
import contextlib
import functools
import itertools
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple
from collections.abc import Mapping

import jsbsim

from aircraft.effectors import EffectorTable
from aircraft.errors import did_you_mean
from aircraft.model import LIMIT_SETS
from aircraft.units import FT_M, LBF_N, PSF_PA, SLUG_KG, wrap_rad
from controllers.compiled import entry
from controllers.types import EffectorCommands, FlightState
from harness import kinematics as kin


class _Core(NamedTuple):
    """The JSBSim properties every aircraft has that the harness reads each step, by name: the
    field is the quantity in JSBSim's unit, its default the property. ``_CORE_PROPS`` lists them."""

    t_s: str = "simulation/sim-time-sec"
    vt_fps: str = "velocities/vt-fps"
    alpha_rad: str = "aero/alpha-rad"
    beta_rad: str = "aero/beta-rad"
    p_rps: str = "velocities/p-rad_sec"
    q_rps: str = "velocities/q-rad_sec"
    r_rps: str = "velocities/r-rad_sec"
    lat_rad: str = "position/lat-geod-rad"
    lon_rad: str = "position/long-gc-rad"
    h_m: str = "position/h-sl-meters"
    phi_rad: str = "attitude/phi-rad"
    theta_rad: str = "attitude/theta-rad"
    psi_rad: str = "attitude/psi-rad"
    qbar_psf: str = "aero/qbar-psf"
    mach: str = "velocities/mach"
    mass_slug: str = "inertia/mass-slugs"
    pdot_rps2: str = "accelerations/pdot-rad_sec2"
    qdot_rps2: str = "accelerations/qdot-rad_sec2"
    rdot_rps2: str = "accelerations/rdot-rad_sec2"
    fz_aero_lbf: str = "forces/fbz-aero-lbs"
    fz_prop_lbf: str = "forces/fbz-prop-lbs"
    h_agl_ft: str = "position/h-agl-ft"
    wow: str = "gear/wow"


_CORE_PROPS = tuple(_Core())
# NamedTuple(*values) without the NamedTuple's Python-level __new__ (half its cost): FlightState, Sample
_new_tuple = tuple.__new__
THRUST_PROP = "propulsion/engine[{}]/thrust-lbs"
# JSBSim's standard atmosphere, shifted: a temperature bias (Rankine, at every altitude) and the
# sea-level pressure (psf); what it gives at the aircraft: temperature (Rankine) and pressure (psf)
TEMPERATURE_BIAS_PROP = "atmosphere/delta-T"
SL_PRESSURE_PROP = "atmosphere/P-sl-psf"
_AIR_PROPS = ("atmosphere/T-R", "atmosphere/P-psf")
RANKINE_K = 5.0 / 9.0
THROTTLE_PROP = "fcs/throttle-cmd-norm[{}]"
LIMIT_SET_PROP = "fcs/limit-set"


class Sample(NamedTuple):
    """One read of the plant: the controller's state and the extra quantities the log keeps."""

    state: FlightState
    nz_g: float            # eq. 5
    h_agl_m: float
    thrust_lbf: float      # all engines
    on_ground: bool        # a landing-gear contact touches the ground
    logged: tuple[float, ...] = ()   # what the log keeps of this read, in JSBSimAdapter.logged_fields order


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
# JSBSim's pilot inputs, which its trim moves (every aircraft has them)
PILOT_INPUTS = ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm")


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
    """A property to set that the loaded aircraft does not have: ``args = (name, hint)``, the hint
    naming the nearest property it has (``aircraft.errors.did_you_mean``), or ''."""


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
            raise UnknownPropertyError(prop, did_you_mean(prop, catalog, cutoff=0.6))


class JSBSimAdapter:
    """A loaded JSBSim aircraft stepped at a fixed rate, seen through typed state and commands.

    ``effectors`` (the aircraft's ``EffectorTable``) says which positions to read and which
    command channels to write; the engines are those of the XML. ``limit_set`` (a name of
    ``aircraft.model.LIMIT_SETS``) is set on ``fcs/limit-set`` for an aircraft that has limit sets;
    None leaves the aircraft as it is.
    """

    def __init__(self, root: str | os.PathLike, name: str, rate_hz: float, effectors: EffectorTable,
                 limit_set: str | None = "paper", ground_h_m: float = 0.0,
                 properties: Mapping[str, float] | None = None):
        _silence_jsbsim()
        self.fdm = jsbsim.FGFDMExec(str(Path(root)), None)
        self.fdm.set_debug_level(0)
        if not self.fdm.load_model(name):
            raise RuntimeError(f"{root}: JSBSim could not load aircraft {name!r}")
        self.dt_s = 1.0 / rate_hz
        self.fdm.set_dt(self.dt_s)
        self.effectors = effectors
        self.n_engines = self.fdm.get_propulsion().get_num_engines()
        thrust = tuple(THRUST_PROP.format(i) for i in range(self.n_engines))
        throttle = tuple(THROTTLE_PROP.format(i) for i in range(self.n_engines))
        positions = tuple(e.position for e in effectors.effectors)
        commands = tuple(c.command for c in effectors.channels)
        signals = tuple(prop for _, prop in effectors.signals)
        read = (*_CORE_PROPS, *thrust, *positions, *signals)
        pm = self.fdm.get_property_manager()
        missing = [p for p in (*read, *commands, *throttle) if not pm.hasNode(p)]
        if limit_set is not None and not pm.hasNode(LIMIT_SET_PROP):
            missing.append(LIMIT_SET_PROP)
        if missing:
            raise RuntimeError(f"aircraft {name!r} lacks JSBSim properties: {', '.join(missing)} "
                               f"(effector table {effectors.source})")
        self._nodes = tuple(pm.get_node(p, False) for p in read)     # _CORE_PROPS, then the others
        self._channel_nodes = tuple(pm.get_node(p, False) for p in commands)
        self._throttle_nodes = tuple(pm.get_node(p, False) for p in throttle)
        self._positions_end = self.n_engines + len(positions)     # in the read of the other nodes
        self._zero_commands = (0.0,) * len(commands)
        # the trim's pilot inputs fold into the channels when these command absolute positions (rad)
        self._fold_trim = all(c.unit == "rad" for c in effectors.channels)
        self._pilot_zero = tuple((p, 0.0) for p in PILOT_INPUTS if p not in commands)
        self._limit_set = LIMIT_SETS.index(limit_set) if limit_set is not None else None
        self._set_limit_set()
        self._properties = dict(properties or {})
        if self._properties:
            check_properties(root, name, self._properties, self.fdm)
        self._lat0_rad = 0.0
        self._lon0_rad = 0.0
        self._ground_h_m = ground_h_m
        self._place(max(0.0, ground_h_m))
        # what Sample.logged holds, in order: the state's scalars, the effector positions, then n_z,
        # the total thrust and the aircraft's own signals
        self.logged_fields = (*STATE_SCALARS, *(f"{e.name}_rad" for e in effectors.effectors), "nz_g", "thrust_lbf",
                              *(column for column, _ in effectors.signals))

    def _set_limit_set(self) -> None:
        if self._limit_set is not None:
            self.fdm[LIMIT_SET_PROP] = self._limit_set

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

    def set_initial(self, ic: InitialCondition, commands: tuple[float, ...] = ()) -> None:
        """Set the state from body velocities and Euler angles (pilot and trim inputs zero), run_ic,
        and check that JSBSim holds the requested state. ``commands`` (channel values, as in
        ``EffectorCommands``; none: all zero) are where the actuators start: given, run_ic is
        repeated (each time the state set again, the FCS and the engines' lags stepping on) until
        the actuators hold still there, and the throttle's lags with them."""
        phi, theta, psi = kin.euler_from_wind(ic.mu_rad, ic.gamma_rad, ic.chi_rad, ic.alpha_rad, ic.beta_rad)
        u, v, w = kin.body_velocity(ic.v_mps, ic.alpha_rad, ic.beta_rad)
        self._place(ic.h_m)
        for prop, value in (("ic/phi-rad", phi), ("ic/theta-rad", theta), ("ic/psi-true-rad", psi),
                            ("ic/u-fps", u / FT_M), ("ic/v-fps", v / FT_M), ("ic/w-fps", w / FT_M),
                            ("ic/p-rad_sec", ic.p_rps), ("ic/q-rad_sec", ic.q_rps),
                            ("ic/r-rad_sec", ic.r_rps)):
            self.fdm[prop] = value
        self._start(ic.throttle, commands)
        if commands:
            self._settle()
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
        if not self._fold_trim:      # the channels are the pilot inputs: the trim's values stay there
            return
        s = self.read().state
        for prop, value in self._pilot_zero:
            self.fdm[prop] = value
        self.write(EffectorCommands(self.effectors.channels_from_positions(s.effectors_rad), self.throttle))

    def _start(self, throttle: float, commands: tuple[float, ...] = ()) -> None:
        """Reset every model (time 0, full tanks, filters and actuators at rest), then run_ic with
        the engines running at steady state and the actuators at ``commands``, so each start is
        independent of earlier flights."""
        self.fdm.reset_to_initial_conditions(_DONT_RUN_IC)
        self._set_limit_set()
        for prop, value in (*self._properties.items(), *self._pilot_zero):
            self.fdm[prop] = value
        self.fdm["propulsion/set-running"] = -1
        self.write(EffectorCommands(commands, throttle))
        if not self.fdm.run_ic():
            raise RuntimeError("JSBSim run_ic failed")
        self.fdm.get_propulsion().get_steady_state()

    def _settle(self, max_repeats: int = 1000) -> None:
        """run_ic again until no effector moves from one to the next (JSBSim's actuators take a
        frame of lag and rate limit at each run_ic)."""
        before = self.read().state.effectors_rad
        for _ in range(max_repeats):
            self.fdm.run_ic()
            now = self.read().state.effectors_rad
            if now == before:
                return
            before = now
        raise ICMismatchError(f"the actuators did not settle on their commands in {max_repeats} run_ic")

    @property
    def throttle(self) -> float:
        """Throttle command of the first engine (trim sets all alike)."""
        return self.fdm[THROTTLE_PROP.format(0)]

    def commands(self) -> EffectorCommands:
        """The commands the channels and the throttle hold now (after a trim: the trim's)."""
        return EffectorCommands(tuple(map(_get_double, self._channel_nodes)), self.throttle)

    def shift_atmosphere(self, temperature_bias_k: float, sea_level_pressure_pa: float) -> None:
        """From the next start on, JSBSim's standard atmosphere with its temperature raised by
        ``temperature_bias_k`` at every altitude and its sea-level pressure ``sea_level_pressure_pa``
        (hydrostatic above), so that a flight can meet a recorded air temperature and density."""
        self._properties[TEMPERATURE_BIAS_PROP] = temperature_bias_k / RANKINE_K
        self._properties[SL_PRESSURE_PROP] = sea_level_pressure_pa / PSF_PA

    def air(self) -> tuple[float, float]:
        """(temperature K, static pressure Pa) of the atmosphere at the aircraft."""
        t_r, p_psf = (self.fdm[p] for p in _AIR_PROPS)
        return t_r * RANKINE_K, p_psf * PSF_PA

    def write_throttles(self, throttles: tuple[float, ...]) -> None:
        """Each engine's throttle command (0..1, 1 = maximum afterburner), in engine order."""
        for node, value in zip(self._throttle_nodes, throttles, strict=True):
            _set_double(node, value)

    # --- stepping ---------------------------------------------------------------------------

    def read(self) -> Sample:
        """The current state as the controller and the log see it."""
        # the _Core fields in their order, then the thrust per engine, the positions and the signals
        (t_s, vt_fps, alpha, beta, p_rps, q_rps, r_rps, lat_rad, lon_rad, h_m, phi, theta, psi, qbar_psf, mach,
         mass_slug, pdot_rps2, qdot_rps2, rdot_rps2, fz_aero_lbf, fz_prop_lbf, h_agl_ft, wow,
         *other) = map(_get_double, self._nodes)
        n_engines, end = self.n_engines, self._positions_end
        thrust_lbf_each, positions = other[:n_engines], tuple(other[n_engines:end])
        mu, gamma, chi = _wind_angles(phi, theta, psi, alpha, beta)
        mass_kg = mass_slug * SLUG_KG
        nz = kin.load_factor_nz(fz_aero_lbf * LBF_N, fz_prop_lbf * LBF_N, mass_kg)
        thrust_lbf = sum(thrust_lbf_each)
        thrust_n = tuple([x * LBF_N for x in thrust_lbf_each])
        scalars = (t_s, vt_fps * FT_M, alpha, beta, mu, gamma, chi, p_rps, q_rps, r_rps,
                   (lat_rad - self._lat0_rad) * self._north_m_per_rad,   # x, y: flat Earth, see kin.local_radii_m
                   (lon_rad - self._lon0_rad) * self._east_m_per_rad,
                   h_m, phi, theta, psi, qbar_psf * PSF_PA, mach, mass_kg, pdot_rps2, qdot_rps2, rdot_rps2)
        state = _new_tuple(FlightState, scalars + (thrust_n, positions))    # FlightState(...), without its __new__
        logged = (*scalars, *positions, nz, thrust_lbf, *other[end:])
        return _new_tuple(Sample, (state, nz, h_agl_ft * FT_M, thrust_lbf, wow != 0.0, logged))

    def write(self, cmd: EffectorCommands) -> None:
        """Send the channels' commands (``cmd.commands``; none: all zero) and the throttle (every
        engine) to the flight control system."""
        _consume(map(_set_double, self._channel_nodes, cmd.commands or self._zero_commands))
        _consume(map(_set_double, self._throttle_nodes, itertools.repeat(cmd.throttle)))

    def step(self, n: int = 1) -> None:
        """Advance JSBSim n fixed steps."""
        run = self.fdm.run
        for _ in range(n):
            run()


# kinematics.wind_angles called past numba's dispatcher (its arguments are JSBSim's values: floats)
_wind_angles = entry(kin.wind_angles)
STATE_FIELDS = FlightState._fields
STATE_SCALARS = STATE_FIELDS[:-2]           # all but thrust_n and effectors_rad, the tuples

# Property node methods called unbound, ``map(_get_double, nodes)``: a third cheaper than calling
# each node's bound method.
_get_double = jsbsim.FGPropertyNode.get_double_value
_set_double = jsbsim.FGPropertyNode.set_double_value
# runs an iterator to its end, keeping nothing: ``_consume(map(_set_double, nodes, values))``
_consume = collections.deque(maxlen=0).extend

