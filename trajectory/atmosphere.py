"""US Standard Atmosphere 1976 (0-86 km), and a smooth fit of it for the optimiser.

The exact model (``density_kgm3``, ``speed_of_sound_mps``, ...) takes geometric altitude in metres
(numpy arrays or floats). Below 32 km it is the ICAO standard atmosphere (ISA). The optimiser cannot
differentiate through the layer kinks (11 km, 20 km, ...), so ``SmoothAtmosphere`` fits cubic
B-splines through ln(density) and the speed of sound sampled every ``step_m``; ``fit_error`` reports
how far the fit strays from the exact model.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from aircraft.units import G0_MPS2
from trajectory.tables import Expr

R_AIR_JPKGK = 287.05287          # specific gas constant of dry air (1976: R*/M0)
GAMMA_AIR = 1.4
EARTH_RADIUS_M = 6356766.0       # effective radius used for geopotential altitude (1976)

# Layer base geopotential altitudes (m) and temperature lapse rates (K/m).
_BASE_H_M = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0])
_LAPSE_KPM = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002])


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    """Temperature (K) and pressure (Pa) at each layer base, integrated from sea level."""
    t_k = [288.15]
    p_pa = [101325.0]
    for i, lapse in enumerate(_LAPSE_KPM[:-1]):
        dh = _BASE_H_M[i + 1] - _BASE_H_M[i]
        t_top = t_k[-1] + lapse * dh
        if lapse == 0.0:
            p_top = p_pa[-1] * np.exp(-G0_MPS2 * dh / (R_AIR_JPKGK * t_k[-1]))
        else:
            p_top = p_pa[-1] * (t_top / t_k[-1]) ** (-G0_MPS2 / (R_AIR_JPKGK * lapse))
        t_k.append(t_top)
        p_pa.append(p_top)
    return np.array(t_k), np.array(p_pa)


_BASE_T_K, _BASE_P_PA = _layer_bases()


def geopotential_altitude_m(h_m: ArrayLike) -> np.ndarray:
    """Geopotential altitude (m) of geometric altitude ``h_m`` (m)."""
    h = np.asarray(h_m, dtype=float)
    return EARTH_RADIUS_M * h / (EARTH_RADIUS_M + h)


def temperature_pressure(h_m: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Static temperature (K) and pressure (Pa) at geometric altitude ``h_m`` (m), -5 to 86 km."""
    hg = np.clip(geopotential_altitude_m(h_m), -5000.0, _BASE_H_M[-1])
    layer = np.clip(np.searchsorted(_BASE_H_M, hg, side="right") - 1, 0, len(_LAPSE_KPM) - 1)
    lapse = _LAPSE_KPM[layer]
    t_base, p_base = _BASE_T_K[layer], _BASE_P_PA[layer]
    dh = hg - _BASE_H_M[layer]
    t_k = t_base + lapse * dh
    safe_lapse = np.where(lapse == 0.0, 1.0, lapse)
    p_grad = p_base * (t_k / t_base) ** (-G0_MPS2 / (R_AIR_JPKGK * safe_lapse))
    p_iso = p_base * np.exp(-G0_MPS2 * dh / (R_AIR_JPKGK * t_base))
    return t_k, np.where(lapse == 0.0, p_iso, p_grad)


def density_kgm3(h_m: ArrayLike) -> np.ndarray:
    """Air density (kg/m^3) at geometric altitude ``h_m`` (m)."""
    t_k, p_pa = temperature_pressure(h_m)
    return p_pa / (R_AIR_JPKGK * t_k)


def speed_of_sound_mps(h_m: ArrayLike) -> np.ndarray:
    """Speed of sound (m/s) at geometric altitude ``h_m`` (m)."""
    t_k, _ = temperature_pressure(h_m)
    return np.sqrt(GAMMA_AIR * R_AIR_JPKGK * t_k)


@dataclass(frozen=True)
class SmoothAtmosphere:
    """Cubic B-spline fits of the 1976 atmosphere, callable on CasADi symbols or numbers.

    ``density(h_m)`` (kg/m^3) and ``speed_of_sound(h_m)`` (m/s) for geometric altitude in metres,
    valid on [h_min_m, h_max_m]; the fit is of ln(density), so density stays positive.
    """

    h_min_m: float = -2000.0
    h_max_m: float = 30000.0
    step_m: float = 250.0

    def __post_init__(self):
        grid = np.arange(self.h_min_m, self.h_max_m + 0.5 * self.step_m, self.step_m)
        object.__setattr__(self, "_grid", grid)
        object.__setattr__(self, "_ln_rho", ca.interpolant(
            "ln_rho", "bspline", [grid], np.log(density_kgm3(grid))))
        object.__setattr__(self, "_a", ca.interpolant(
            "a", "bspline", [grid], speed_of_sound_mps(grid)))

    def density(self, h_m: Expr) -> Expr:
        return ca.exp(self._ln_rho(h_m))

    def speed_of_sound(self, h_m: Expr) -> Expr:
        return self._a(h_m)

    def fit_error(self, n: int = 20001) -> dict[str, float]:
        """Largest relative error of the fitted density and speed of sound on the valid range."""
        h = np.linspace(self.h_min_m, self.h_max_m, n)
        rho_fit = np.exp(np.asarray(self._ln_rho(h)).ravel())
        a_fit = np.asarray(self._a(h)).ravel()
        return {
            "density_rel": float(np.max(np.abs(rho_fit / density_kgm3(h) - 1.0))),
            "speed_of_sound_rel": float(np.max(np.abs(a_fit / speed_of_sound_mps(h) - 1.0))),
        }
