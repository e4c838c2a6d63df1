"""The Herbst optimal-control problems as collocation problems (paper section 3.3 and min-time).

``paper``: three stages from v0 level at the origin; stage 1 ends at (v, gamma) = (30 m/s, 60 deg),
stage 2 at (v, chi) = (32 m/s, -150 deg), stage 3 at (v, chi) = (``final_speed_mps``, -180 deg),
every target a hard constraint (the terminal cost of eq. 6 is then zero), states continuous across
the stage joins. With the targets hard, the free stage durations are fixed by minimising the total
time plus the integral of the squared control rates, each normalised by its bound (weight
``rate_weight`` = 1 s per unit; at 0.001 the stages pitch to alpha = 90 deg and stage 3 ends in
an 80 deg dive, at 1 the rates stay moderate for the tracking controller). Added to the paper's targets:
stage 3 ends level (gamma = 0), so the tracking run ends in steady flight.
Default final speed 60 m/s: the manoeuvre should end accelerating out of the turn (section 3.1);
60 m/s is about twice the stage-2 speed, reached in a few seconds at full afterburner.

``min-time``: one phase, the shortest 180 deg heading reversal from the same initial state, ending
level (gamma = 0, mu = 0), altitude never below the start, end speed at least
``min_end_speed_mps``, alpha at most 70 deg; its rate penalty weight is 0.01, so the cost is
the final time to within a fraction of a percent.

Two switches choose how the point mass is forced, each with a per-problem default:
``vector_force`` (paper: true) makes the thrust vector angles controls that turn the thrust
(eq. 2); false holds them at 0 (thrust along body x), as the dynamic-inversion controller's
allocator uses the nozzles for moment only. ``stabilator_trim_forces`` (paper: false) adds the
lift and drag of the symmetric stabilator that trims the pitching moment to the point-mass forces
(``PointMassModel``); it needs the pitch-trim constraint, which keeps that stabilator within its
limits. The min-time problem defaults to the flyable formulation (vector_force false,
stabilator_trim_forces true): flown in JSBSim with ideal actuators it reverses the heading by
-181.0 deg where the paper's formulation gives -162.7 deg, at 1.24 s more manoeuvre time. The
paper problem keeps the paper's: with the stage-1 target (30 m/s at gamma 60 deg) the trimmed
formulation leaves the stabilator no authority.

``moment_feasibility`` (either problem; default on for min-time, off for paper, so that ``paper``
stays the paper's; a min-time reference without it rolls in at the 30 deg/s bound from t = 0, which
the aircraft at rest follows late: flown with the recommended controller from other starts, RMS mu
errors up to 3.9 deg without it, at most 2.8 deg with it): the flyable formulation (vector_force
false, stabilator_trim_forces true, trim constraint) with the pitch trim kept ``moment_margin`` of
the stabilator range from either limit, and the roll and yaw moments that the alpha, mu, gamma, chi
profile needs (body rates and their rates from the collocation's state interpolant) attainable by
the lateral effectors with needed / available at most 1 - ``lateral_margin`` (default:
``moment_margin``), the pitching moment that turns alpha (the pitch acceleration the profile
implies, less the pitch damping) within ``pitch_accel_fraction`` of what the stabilator and the
pitch vector attain from the trim, and the start at rest (alpha' = mu' = 0: the trimmed aircraft
has no body rates; without it the paper reference asks for alpha' = 22 deg/s at t = 0, which the
flown aircraft took 1 s to reach, 90 % of its RMS alpha error); see ``trajectory.feasibility``. The
paper's stage targets stay: the solution meets the stage-1 target (30 m/s at gamma 60 deg) pushing
alpha to its lower bound (``FEASIBLE_ALPHA_MIN_DEG``) after overshooting to gamma 75 deg, since at
30 m/s the stabilator trims alpha >= 0 only with less than 7 % of its range left. The load factor
stays ``FEASIBLE_NZ_MARGIN_G`` inside eq. 5 (-1.5 <= n_z <= 3.8), the tracking's share of the
bound, and |gamma| at most ``FEASIBLE_GAMMA_MAX_DEG`` (75 deg), away from the vertical where the
tracked mu and chi are undefined: from faster starts the stage-1 zoom would climb past 80 deg.

Both: vector angle limits (eq. 3) and rates (eq. 4) from the aircraft's limit set, -2 <= n_z <= 4.3
(eq. 5; -1.5..3.8 when moment-feasible), |gamma| <= 85 deg (75 when moment-feasible), |alpha'| and
|mu'| bounded (defaults 30 deg/s: the DI outer loop must follow them), the flight starts in level
equilibrium (gamma' = 0, mu = 0, vectors neutral), h >= h0 (h0 is the ground for the default h0 = 0,
sea level). The quasi-static pitch-trim condition (``PointMassModel. trim_margins``) is a hard path
constraint when ``trim_constraint`` is set (default: min-time only, so that the paper problem stays
the paper's formulation and can be checked against it). ``trajectory.path_constraints`` lists these
path constraints and checks them on the output table; while the table leaves one by more than its
tolerance, the solve is repeated on twice the intervals, at most ``mesh_refinements`` times. """

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING, Any

import casadi as ca
import numpy as np

from aircraft.errors import InputError
from aircraft.units import RAD_PER_DEG
from trajectory import collocation as col
from trajectory.herbst_model import CONTROLS, IX, STATES, PointMassModel

if TYPE_CHECKING:
    from aircraft.model import Airframe, Limits

PROBLEMS = ("paper", "min-time")
HESSIANS = ("exact", "limited-memory")
# The lowest alpha of the paper problem's moment-feasible formulation (the minimum-time turn stays
# above 7 deg and keeps the tables' -14 deg): 10 deg inside the aero tables' -14 deg, twice the
# largest alpha tracking error of the harv controller under the Monte Carlo's model errors (about
# 5 deg where the paper reference pushes to alpha -10 deg at 30 m/s: 8 of 100 seeds left the tables)
FEASIBLE_ALPHA_MIN_DEG = -4.0
NZ_BOUNDS_G = (-2.0, 4.3)          # eq. 5: the load-factor bounds (g), lower and upper
# The moment-feasible reference keeps its load factor this far inside eq. 5's bounds, for the
# tracking error: flown from 130 m/s with its pull-up on the 4.3 g bound, the harv controller's
# alpha overshoot (1.3 deg at 10 kPa) took n_z to 4.84 g
FEASIBLE_NZ_MARGIN_G = 0.5
GAMMA_MAX_DEG = 85.0               # |gamma| bound of the point mass (its chi is undefined at 90 deg)
# The moment-feasible reference's |gamma| bound: the wind-axis attitude the controller tracks is
# singular in the vertical (mu and chi undefined, the mu kinematics scaled by tan(gamma)). From
# 130 m/s the paper problem's stage 1 zooms to gamma 84 deg at 33 m/s; flown there with the harv
# controller, the mu error reached 11 deg at gamma 85.7 deg, then beta 4.8 deg, alpha -14 deg and
# departures on plants with aero errors. From 100 m/s the reference peaks at 75.2 deg and flies.
FEASIBLE_GAMMA_MAX_DEG = 75.0


@dataclass(frozen=True)
class HerbstConfig:
    """Settings of one Herbst problem (degrees and SI in the names' units)."""

    problem: str = "paper"
    h0_m: float = 0.0
    v0_mps: float = 100.0
    limit_set: str = "paper"
    nz_bounds_g: tuple[float, float] = NZ_BOUNDS_G            # eq. 5
    alpha_bounds_deg: tuple[float, float] = (-14.0, 90.0)     # range of the aero tables
    gamma_max_deg: float = GAMMA_MAX_DEG                      # |gamma| at most this
    alpha_rate_max_dps: float = 30.0
    mu_rate_max_dps: float = 30.0
    stage1_target: tuple[float, float] = (30.0, 60.0)         # (v_mps, gamma_deg)
    stage2_target: tuple[float, float] = (32.0, -150.0)       # (v_mps, chi_deg)
    final_speed_mps: float = 60.0                             # stage 3: (v, chi = -180 deg)
    min_end_speed_mps: float = 50.0                           # min-time only
    n_intervals: int = 20                                     # per stage
    trim_constraint: bool | None = None                       # None: problem's default
    vector_force: bool = True                                 # min-time default: False
    stabilator_trim_forces: bool = False                      # min-time default: True
    rate_weight: float = 1.0
    max_iterations: int = 3000                                # IPOPT iteration limit
    moment_feasibility: bool = False                          # trajectory.feasibility constraints
    moment_margin: float = 0.1                                # their margin (fraction)
    lateral_margin: float | None = None                       # roll/yaw's (None: moment_margin)
    # the share of the pitch authority the moment-feasible reference may use to turn alpha: the
    # recommended controller's command_margin, the share its fed-forward rates follow with
    pitch_accel_fraction: float = 0.25
    # IPOPT's Hessian of the Lagrangian: "exact" (casadi's) or "limited-memory" (L-BFGS); the
    # moment-feasible problem's exact Hessian costs 0.5 s an iteration, its L-BFGS 5 times less
    hessian: str = "exact"
    mesh_refinements: int = 2       # doublings of n_intervals while the table leaves a constraint

    @classmethod
    def for_problem(cls, problem: str, **overrides: Any) -> HerbstConfig:
        if problem not in PROBLEMS:
            raise InputError(f"problem {problem!r}: unknown, expected one of {', '.join(PROBLEMS)}")
        base = cls(problem=problem)
        if overrides.get("moment_feasibility", problem == "min-time"):
            base = replace(base, moment_feasibility=True, vector_force=False, stabilator_trim_forces=True,
                           trim_constraint=True, hessian="limited-memory",
                           alpha_bounds_deg=(FEASIBLE_ALPHA_MIN_DEG, base.alpha_bounds_deg[1]),
                           gamma_max_deg=FEASIBLE_GAMMA_MAX_DEG,
                           nz_bounds_g=(NZ_BOUNDS_G[0] + FEASIBLE_NZ_MARGIN_G, NZ_BOUNDS_G[1] - FEASIBLE_NZ_MARGIN_G))
        if problem == "min-time":
            base = replace(base, alpha_bounds_deg=(-14.0, 70.0), n_intervals=40, rate_weight=0.01,
                           vector_force=False, stabilator_trim_forces=True)
        return replace(base, **overrides)

    @property
    def use_trim_constraint(self) -> bool:
        return self.problem == "min-time" if self.trim_constraint is None else self.trim_constraint

    def validate(self, source: str = "herbst problem", names: Mapping[str, str] | None = None) -> None:
        """InputError (one line, naming the key) for unknown problems and infeasible bounds.
        ``names``: the user's spelling of a field (a command-line option), keyed by the field, or
        by 'field[0]' / 'field[1]' for one bound of a pair; a field not in it is named as it is (a
        sidecar's key)."""
        def name(key: str, bound: int | None = None) -> str:
            spelt = names or {}
            return spelt.get(f"{key}[{bound}]", spelt.get(key, key)) if bound is not None else spelt.get(key, key)

        def bad(key, why, bound=None):
            raise InputError(f"{source}: {name(key, bound)} {why}")

        if self.problem not in PROBLEMS:
            bad("problem", f"{self.problem!r} unknown, expected one of {', '.join(PROBLEMS)}")
        for field in fields(self):      # numbers where the defaults are (a sidecar may hold anything)
            value, optional = getattr(self, field.name), field.type == "float | None"
            numbers = field.default if isinstance(field.default, tuple) else (field.default,)
            if (optional and value is None) or not (optional or all(map(_is_number, numbers))):
                continue
            given = value if isinstance(value, tuple) else (value,)
            if len(given) != len(numbers) or not all(map(_is_number, given)):
                wanted = f"{len(numbers)} numbers" if len(numbers) > 1 else "a number"
                bad(field.name, f"= {value!r}: expected {wanted}")
        for key in ("nz_bounds_g", "alpha_bounds_deg"):
            lo, hi = getattr(self, key)
            if not lo < hi:
                bad(key, f"= ({lo}, {hi}): lower bound not below upper bound")
        lo, hi = self.nz_bounds_g
        if not lo < 1.0 < hi:
            bad("nz_bounds_g", f"= {lo if lo >= 1.0 else hi}: the bounds must contain 1 g (the level start)",
                0 if lo >= 1.0 else 1)
        for bound, alpha in enumerate(self.alpha_bounds_deg):
            if not -14.0 <= alpha <= 90.0:
                bad("alpha_bounds_deg", f"= {alpha}: outside the aero tables' -14..90", bound)
        if not 0.0 < self.gamma_max_deg <= GAMMA_MAX_DEG:
            bad("gamma_max_deg", f"= {self.gamma_max_deg}: expected 0 < gamma_max <= {GAMMA_MAX_DEG:g} deg")
        if self.problem == "paper" and not self.stage1_target[1] < self.gamma_max_deg:
            bad("gamma_max_deg", f"= {self.gamma_max_deg}: not above the stage-1 target's gamma "
                f"{self.stage1_target[1]:g} deg")
        for key in ("v0_mps", "alpha_rate_max_dps", "mu_rate_max_dps", "final_speed_mps"):
            if not getattr(self, key) > 0.0:
                bad(key, f"= {getattr(self, key)}: must be positive")
        if not 0.0 <= self.min_end_speed_mps < 200.0:
            bad("min_end_speed_mps", f"= {self.min_end_speed_mps}: expected 0..200")
        if not -500.0 <= self.h0_m <= 15000.0:
            bad("h0_m", f"= {self.h0_m}: expected -500..15000 (the atmosphere fit's range)")
        if self.hessian not in HESSIANS:
            bad("hessian", f"= {self.hessian!r}: expected one of {', '.join(HESSIANS)}")
        if not self.max_iterations >= 1:
            bad("max_iterations", f"= {self.max_iterations}: must be at least 1")
        if not 2 <= self.n_intervals <= 400:
            bad("n_intervals", f"= {self.n_intervals}: expected 2..400")
        if not 0 <= self.mesh_refinements <= 4:
            bad("mesh_refinements", f"= {self.mesh_refinements}: expected 0..4")
        for key in ("stage1_target", "stage2_target"):
            if not getattr(self, key)[0] > 0.0:
                bad(key, f"= {getattr(self, key)}: speed must be positive")
        for key in ("vector_force", "stabilator_trim_forces", "moment_feasibility"):
            if not isinstance(getattr(self, key), bool):
                bad(key, f"= {getattr(self, key)!r}: expected true or false")
        if not 0.0 < self.pitch_accel_fraction <= 1.0:
            bad("pitch_accel_fraction", f"= {self.pitch_accel_fraction}: expected a fraction in (0, 1]")
        trim = name("trim_constraint")
        if self.moment_feasibility:     # the flyable formulation (module docstring)
            # min-time's default: say how to turn it off (the user may not have asked for it)
            key = name("moment_feasibility")
            unset = f"--no-{key[2:]}" if key.startswith("--") else f"{key} = false"
            off = f"; it is the min-time problem's default, {unset} without it" if self.problem == "min-time" else ""
            if self.vector_force:
                bad("moment_feasibility", f"needs thrust along body x ({name('vector_force')} off): the "
                    f"nozzles are the controller's, for moment{off}")
            if not self.stabilator_trim_forces:
                bad("moment_feasibility",
                    f"needs the stabilator's trim forces ({name('stabilator_trim_forces')}){off}")
            if not 0.0 <= self.moment_margin < 0.5:
                bad("moment_margin", f"= {self.moment_margin}: expected 0 <= margin < 0.5")
            if not 0.0 <= lateral_margin(self) < 1.0:
                bad("lateral_margin", f"= {lateral_margin(self)}: expected 0 <= margin < 1")
            if not self.use_trim_constraint:
                bad("moment_feasibility", f"needs the pitch-trim constraint ({trim}){off}")
        if self.stabilator_trim_forces and not self.use_trim_constraint:
            bad("stabilator_trim_forces", f"needs the pitch-trim constraint ({trim}), "
                "which keeps the trimming stabilator within its limits")

    def model(self, af: Airframe) -> PointMassModel:
        """The point-mass model of this problem from an ``aircraft.model.Airframe``."""
        return PointMassModel.from_airframe(af, self.limit_set, self.stabilator_trim_forces)


def _is_number(x: object) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def state_bounds(cfg: HerbstConfig, limits: Limits) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of ``STATES`` (vector limits of eq. 3 from ``limits``)."""
    tvp, tvy = limits.tv_pitch, limits.tv_yaw
    big = 1e6
    lb = [10.0, -cfg.gamma_max_deg * RAD_PER_DEG, -2 * np.pi, -big, -big, cfg.h0_m,
          cfg.alpha_bounds_deg[0] * RAD_PER_DEG, -np.pi, tvp.min_rad, tvy.min_rad]
    ub = [250.0, cfg.gamma_max_deg * RAD_PER_DEG, np.pi, big, big, 20000.0,
          cfg.alpha_bounds_deg[1] * RAD_PER_DEG, np.pi, tvp.max_rad, tvy.max_rad]
    return np.array(lb), np.array(ub)


def rate_limits(cfg: HerbstConfig, limits: Limits) -> list[float]:
    """Largest |rate| of each of ``CONTROLS`` (rad/s): alpha, mu bounds and eq. 4."""
    return [cfg.alpha_rate_max_dps * RAD_PER_DEG, cfg.mu_rate_max_dps * RAD_PER_DEG,
            limits.tv_pitch.rate_rps, limits.tv_yaw.rate_rps]


def _bounds(cfg: HerbstConfig, model: PointMassModel, limits) -> dict:
    state_lb, state_ub = state_bounds(cfg, limits)
    # without vector_force the vector rates are 0: the angles stay at their neutral start
    on = [1.0, 1.0] + [1.0 if cfg.vector_force else 0.0] * 2
    rate_max = [r * k for r, k in zip(rate_limits(cfg, limits), on)]
    path_lb, path_ub = [cfg.nz_bounds_g[0]], [cfg.nz_bounds_g[1]]
    if cfg.use_trim_constraint:
        path_lb += [0.0, 0.0]
        path_ub += [np.inf, np.inf]
    return dict(state_lb=state_lb, state_ub=state_ub, control_lb=[-r for r in rate_max],
                control_ub=rate_max, path_lb=path_lb, path_ub=path_ub)


def pitch_margin(cfg: HerbstConfig) -> float:
    """The stabilator-range share the pitch-trim constraint keeps to either limit."""
    return cfg.moment_margin if cfg.moment_feasibility else 0.0


def lateral_margin(cfg: HerbstConfig) -> float:
    """1 - the largest needed/available roll-yaw ratio the constraint allows."""
    return cfg.moment_margin if cfg.lateral_margin is None else cfg.lateral_margin


def _path(cfg: HerbstConfig, model: PointMassModel):
    if cfg.use_trim_constraint:
        margin = pitch_margin(cfg)
        return lambda x, u: ca.vertcat(model.load_factor(x), model.trim_margins(x, margin))
    return lambda x, u: model.load_factor(x)


def _rate_path(cfg: HerbstConfig, model: PointMassModel, moments):
    """The roll/yaw and pitch-acceleration constraints (``feasibility.MomentModel``), or None."""
    if not cfg.moment_feasibility:
        return None, (), ()
    if moments is None:
        raise ValueError("moment_feasibility needs the moment model (feasibility.MomentModel)")

    def g(x, u, x_dot, x_ddot):
        return ca.vertcat(moments.constraints(model, x, x_dot, x_ddot, model.trim_stab_rad(x),
                                              lateral_margin(cfg)),
                          moments.pitch_constraints(model, x, x_dot, x_ddot, cfg.pitch_accel_fraction))

    return g, [-np.inf] * 12, [0.0] * 12


def initial_state(cfg: HerbstConfig, model: PointMassModel) -> np.ndarray:
    """Level flight at v0, at the origin, wings level, vectors neutral, alpha for gamma' = 0."""
    x = np.zeros(len(STATES))
    x[IX["v_mps"]], x[IX["h_m"]] = cfg.v0_mps, cfg.h0_m
    xs = ca.MX.sym("x", len(STATES))
    gamma_dot = ca.Function("gd", [xs], [model.path_rates(xs)[1]])
    lo, hi = 0.0, 30.0 * RAD_PER_DEG
    for _ in range(60):                       # bisection: gamma' rises with alpha below stall
        x[IX["alpha_rad"]] = 0.5 * (lo + hi)
        if float(gamma_dot(x)) > 0.0:
            hi = x[IX["alpha_rad"]]
        else:
            lo = x[IX["alpha_rad"]]
    return x


@dataclass(frozen=True)
class _GuessStage:
    """One stage of the guess: alpha command (a CasADi expression of the state), wind-axis bank
    command, the stage's end event (a numpy function of the state samples, first crossing of
    zero from above) and its longest duration."""

    alpha_cmd: Callable[[ca.MX], ca.MX]
    mu_deg: float
    done: Callable[[np.ndarray], np.ndarray]
    t_max_s: float


def simulated_turn(cfg: HerbstConfig, model: PointMassModel, x0: np.ndarray,
                   stages: list[_GuessStage], dt_s: float = 0.05) -> list[col.PhaseGuess]:
    """Initial guesses: the point-mass model flown (RK4, step ``dt_s``) with rate-limited first
    order tracking of each stage's (alpha, mu) commands, each stage ending at its event."""
    rates = ca.DM([cfg.alpha_rate_max_dps * RAD_PER_DEG, cfg.mu_rate_max_dps * RAD_PER_DEG])
    alpha_lo, alpha_hi = (a * RAD_PER_DEG for a in cfg.alpha_bounds_deg)
    guesses = []
    x = x0.copy()
    for st in stages:
        xs = ca.MX.sym("x", len(STATES))
        alpha_c = ca.fmin(ca.fmax(st.alpha_cmd(xs), alpha_lo), alpha_hi)
        err = ca.vertcat(alpha_c - xs[IX["alpha_rad"]], st.mu_deg * RAD_PER_DEG - xs[IX["mu_rad"]])
        u = ca.vertcat(ca.fmin(ca.fmax(3.0 * err, -rates), rates), 0.0, 0.0)
        f = ca.Function("f", [xs], [model.dynamics(xs, u), u])
        k1, u0 = f(xs)
        k2 = f(xs + dt_s / 2 * k1)[0]
        k3 = f(xs + dt_s / 2 * k2)[0]
        k4 = f(xs + dt_s * k3)[0]
        step = ca.Function("step", [xs], [xs + dt_s / 6 * (k1 + 2 * k2 + 2 * k3 + k4), u0])
        n = int(round(st.t_max_s / dt_s))
        xs_traj, us_traj = step.mapaccum("sim", n)(x)
        traj = np.column_stack([x, np.asarray(xs_traj)]).T          # (n+1, nx)
        controls = np.asarray(us_traj).T
        controls = np.vstack([controls, controls[-1:]])
        over = np.flatnonzero(st.done(traj) <= 0.0)
        last = int(over[0]) if over.size else n
        traj, controls = traj[: last + 1], controls[: last + 1]
        t = np.arange(last + 1) * dt_s
        guesses.append(col.PhaseGuess(duration_s=float(t[-1]), tau=t / t[-1], x=traj, u=controls))
        x = traj[-1].copy()
    return guesses


def guess_stages(cfg: HerbstConfig, x0: np.ndarray) -> list[_GuessStage]:
    """The simulated turn of each stage: paper stage 1 pulls towards gamma = 60 deg with a slight
    left bank until v falls to its target; stage 2 banks hard left at high alpha until
    chi = -150 deg; stage 3 unloads and rolls towards wings level until chi = -180 deg. Min-time:
    one hard left turn at alpha 45 deg."""
    def const(deg):
        return lambda y: deg * RAD_PER_DEG + 0 * y[0]

    if cfg.problem == "paper":
        (v1, g1), (_, c2) = cfg.stage1_target, cfg.stage2_target

        def pull(y):
            return x0[IX["alpha_rad"]] + 1.0 * (g1 * RAD_PER_DEG - y[IX["gamma_rad"]])

        return [_GuessStage(pull, -10.0, lambda y: y[:, IX["v_mps"]] - v1, 30.0),
                _GuessStage(const(25.0), -80.0,
                            lambda y: y[:, IX["chi_rad"]] - c2 * RAD_PER_DEG, 30.0),
                _GuessStage(const(8.0), -15.0, lambda y: y[:, IX["chi_rad"]] + np.pi, 30.0)]
    return [_GuessStage(const(45.0), -70.0, lambda y: y[:, IX["chi_rad"]] + np.pi, 60.0)]


STATE_SCALE = [100.0, 1.0, 1.0, 1000.0, 1000.0, 1000.0, 1.0, 1.0, 0.3, 0.3]


def build(cfg: HerbstConfig, model: PointMassModel, limits: Limits, moments=None) -> col.Problem:
    """The collocation problem of ``cfg`` (``limits``: the aircraft's ``Limits`` set; ``moments``:
    the ``feasibility.MomentModel`` that ``moment_feasibility`` needs)."""
    cfg.validate()
    if model.stabilator_trim_forces != cfg.stabilator_trim_forces:
        raise ValueError("model and config disagree on stabilator_trim_forces (use cfg.model)")
    b = _bounds(cfg, model, limits)
    x0 = initial_state(cfg, model)
    control_scale = rate_limits(cfg, limits)
    path = _path(cfg, model)
    rate_path, rate_lb, rate_ub = _rate_path(cfg, model, moments)

    def rate_cost(x, u):
        return cfg.rate_weight * ca.sumsqr(u / ca.DM(control_scale))

    (v1, g1), (v2, c2) = cfg.stage1_target, cfg.stage2_target
    guesses = simulated_turn(cfg, model, x0, guess_stages(cfg, x0))
    names = ("stage1", "stage2", "stage3") if cfg.problem == "paper" else ("reversal",)
    phases = [col.Phase(name=name, states=STATES, controls=CONTROLS, dynamics=model.dynamics,
                        n_intervals=cfg.n_intervals, state_scale=STATE_SCALE,
                        control_scale=control_scale, guess=guess, duration_bounds_s=(0.5, 120.0),
                        state_lb=b["state_lb"], state_ub=b["state_ub"],
                        control_lb=b["control_lb"], control_ub=b["control_ub"],
                        path=path, path_lb=b["path_lb"], path_ub=b["path_ub"],
                        rate_path=rate_path, rate_path_lb=rate_lb, rate_path_ub=rate_ub,
                        running_cost=rate_cost)
              for name, guess in zip(names, guesses)]

    def gamma_dot0(x):
        return model.path_rates(x)[1]

    fixed0 = [IX[k] for k in ("v_mps", "gamma_rad", "chi_rad", "x_m", "y_m", "h_m", "mu_rad",
                              "tv_pitch_rad", "tv_yaw_rad")]

    def boundary(ends):
        first = ends[0].x0
        cons = [(first[i] - x0[i], 0.0, 0.0) for i in fixed0]
        cons.append((gamma_dot0(first), 0.0, 0.0))
        if cfg.moment_feasibility:     # at rest: the trimmed start has no body rates to turn alpha or mu
            cons += [(ends[0].u0[0], 0.0, 0.0), (ends[0].u0[1], 0.0, 0.0)]
        if cfg.problem == "paper":
            e1, e2, e3 = (e.xf for e in ends)
            cons += [((e1[IX["v_mps"]] - v1) / 10.0, 0.0, 0.0),
                     (e1[IX["gamma_rad"]] - g1 * RAD_PER_DEG, 0.0, 0.0),
                     ((e2[IX["v_mps"]] - v2) / 10.0, 0.0, 0.0),
                     (e2[IX["chi_rad"]] - c2 * RAD_PER_DEG, 0.0, 0.0),
                     ((e3[IX["v_mps"]] - cfg.final_speed_mps) / 10.0, 0.0, 0.0),
                     (e3[IX["chi_rad"]] + np.pi, 0.0, 0.0),
                     (e3[IX["gamma_rad"]], 0.0, 0.0)]
        else:
            e = ends[0].xf
            cons += [(e[IX["chi_rad"]] + np.pi, 0.0, 0.0), (e[IX["gamma_rad"]], 0.0, 0.0),
                     (e[IX["mu_rad"]], 0.0, 0.0),
                     ((e[IX["v_mps"]] - cfg.min_end_speed_mps) / 10.0, 0.0, np.inf)]
        return cons

    def objective(ends):
        return sum(e.duration + e.running_cost for e in ends) / 10.0

    return col.Problem(phases=phases, objective=objective, boundary=boundary,
                       ipopt_options={"ipopt.max_iter": cfg.max_iterations,
                                      "ipopt.hessian_approximation": cfg.hessian})


# Section 3.3: the initial states of stages 2 and 3 (= end states of stages 1 and 2), in the
# paper's order (v m/s, chi rad, gamma rad, p, q, r rad/s, x, y, h m). For comparison only.
PAPER_STAGE_ENDS = [
    dict(zip(("v_mps", "chi_rad", "gamma_rad", "p_rps", "q_rps", "r_rps", "x_m", "y_m", "h_m"),
             values))
    for values in ((30.0, -1.025, 1.0471, 0.033, 0.7725, -0.6907, 553.4036, -80.0302, 1324.4),
                   (32.0, -2.6178, -0.0593, 0.3539, 0.6829, -2.6992, 511.5101, -144.514, 1384.18))
]


def terminal_cost(cfg: HerbstConfig, stage_ends: list[np.ndarray]) -> float:
    """Eq. 6 with K = diag(1 per (m/s)^2, 1 per deg^2) on each stage's two target states,
    summed over the stages (min-time: its end conditions)."""
    if cfg.problem == "paper":
        (v1, g1), (v2, c2) = cfg.stage1_target, cfg.stage2_target
        targets = [(IX["v_mps"], v1, IX["gamma_rad"], g1 * RAD_PER_DEG),
                   (IX["v_mps"], v2, IX["chi_rad"], c2 * RAD_PER_DEG),
                   (IX["v_mps"], cfg.final_speed_mps, IX["chi_rad"], -np.pi)]
    else:
        targets = [(IX["gamma_rad"], 0.0, IX["chi_rad"], -np.pi)]

    def weight(i):
        return 1.0 if i == IX["v_mps"] else 1.0 / RAD_PER_DEG**2

    return float(sum(weight(i) * (x[i] - a) ** 2 + weight(j) * (x[j] - b) ** 2
                     for x, (i, a, j, b) in zip(stage_ends, targets)))
