"""Unit conversions, the standard gravity and angle wrapping, each defined once (exact where the
definitions are).

Names say what they convert: ``x_m = x_ft * FT_M``.
"""

from __future__ import annotations

import math

import numpy as np

G0_MPS2 = 9.80665                      # standard gravity (m/s^2)
FT_M = 0.3048                          # international foot (m)
INCH_M = 0.0254
LBM_KG = 0.45359237                    # pound mass (kg)
LBF_N = LBM_KG * G0_MPS2               # pound force (N), 4.4482216152605
SLUG_KG = LBF_N / FT_M                 # slug (kg), 14.593902937206362
SLUGFT2_KGM2 = SLUG_KG * FT_M**2       # slug ft^2 (kg m^2)
PSF_PA = LBF_N / FT_M**2               # lbf/ft^2 (Pa), 47.880258980335840
RAD_PER_DEG = math.pi / 180.0          # x_rad = x_deg * RAD_PER_DEG
DEG_PER_RAD = 180.0 / math.pi          # x_deg = x_rad * DEG_PER_RAD


def wrap_rad(angle_rad: float | np.ndarray) -> float | np.ndarray:
    """Angle (rad; a float or a numpy array) wrapped to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def wrap_deg(angle_deg: float | np.ndarray) -> float | np.ndarray:
    """Angle (deg; a float or a numpy array) wrapped to [-180, 180)."""
    return (angle_deg + 180.0) % 360.0 - 180.0
