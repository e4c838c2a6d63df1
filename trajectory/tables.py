"""Smooth (cubic B-spline) interpolants of tabulated data for the optimiser, and their fit error.

The aircraft tables are interpolated linearly by JSBSim; IPOPT needs continuous derivatives, so the
optimiser uses cubic B-splines through the same breakpoints (CasADi ``interpolant('bspline')``,
exact at the breakpoints). CasADi's B-spline returns 0 outside its grid, so each grid is padded by
one linearly extrapolated breakpoint at both ends (the end slope is held for one more step).
``linear_fit_error_2d`` measures a 2-D spline against the bilinear interpolation of its table.
"""

from __future__ import annotations

from typing import TypeAlias

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import RegularGridInterpolator

# What the optimiser's model functions take and give: CasADi symbols while the problem is built,
# numbers (CasADi DM, numpy) when it is evaluated.
Expr: TypeAlias = ca.MX | ca.SX | ca.DM | np.ndarray | float


def _pad(x: np.ndarray, values: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Add one breakpoint beyond each end of ``x``, extrapolating ``values`` linearly along ``axis``."""
    v = np.moveaxis(values, axis, 0)
    lo_x, hi_x = 2 * x[0] - x[1], 2 * x[-1] - x[-2]
    lo_v, hi_v = 2 * v[0] - v[1], 2 * v[-1] - v[-2]
    x_new = np.concatenate([[lo_x], x, [hi_x]])
    v_new = np.concatenate([lo_v[None], v, hi_v[None]], axis=0)
    return x_new, np.moveaxis(v_new, 0, axis)


def spline_1d(name: str, x: ArrayLike, y: ArrayLike) -> ca.Function:
    """Cubic B-spline through (x, y); y may be (n,) or (n, k) for k outputs."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    xp, yp = _pad(x, y, 0)
    data = yp.ravel(order="C")          # CasADi: the output index runs fastest
    return ca.interpolant(name, "bspline", [xp], data)


def spline_2d(name: str, x1: ArrayLike, x2: ArrayLike, z: ArrayLike) -> ca.Function:
    """Cubic B-spline of z[i, j] = f(x1[i], x2[j]); called as f(vertcat(x1, x2))."""
    x1 = np.asarray(x1, dtype=float)
    x2 = np.asarray(x2, dtype=float)
    z = np.asarray(z, dtype=float)
    x1p, zp = _pad(x1, z, 0)
    x2p, zp = _pad(x2, zp, 1)
    return ca.interpolant(name, "bspline", [x1p, x2p], zp.ravel(order="F"))


def linear_fit_error_2d(spline: ca.Function, x1: ArrayLike, x2: ArrayLike, z: ArrayLike,
                        n_per_interval: int = 10) -> float:
    """Largest |spline - bilinear interpolation| over the table's range."""
    x1 = np.asarray(x1, dtype=float)
    x2 = np.asarray(x2, dtype=float)
    a = np.linspace(x1[0], x1[-1], (len(x1) - 1) * n_per_interval + 1)
    b = np.linspace(x2[0], x2[-1], (len(x2) - 1) * n_per_interval + 1)
    aa, bb = np.meshgrid(a, b, indexing="ij")
    pts = np.vstack([aa.ravel(), bb.ravel()])
    fit = np.asarray(spline(pts)).ravel()
    lin = RegularGridInterpolator((x1, x2), np.asarray(z, dtype=float))(pts.T)
    return float(np.max(np.abs(fit - lin)))
