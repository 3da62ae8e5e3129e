"""The edge-cracked strip of the stress intensity factor handbook (Tada, Paris & Irwin).

Beyond the thesis.  A strip of width W with an edge crack of depth a, in pure bending (moment M
per unit thickness) or in tension (force P per unit thickness, no bending constraint), has

    K_I = sigma sqrt(pi a) F(a/W),   sigma = 6 M / W^2 (bending) or P / W (tension),

with, for beta = a/W and t = pi beta / 2 (Tada, Paris & Irwin, *The Stress Analysis of Cracks
Handbook*, 3rd ed., ASME 2000, p. 2.10-2.13; accurate to 0.5 % for any a/W as printed there),

    bending:  F = sqrt(tan t / t) [0.923 + 0.199 (1 - sin t)^4] / cos t
    tension:  F = sqrt(tan t / t) [0.752 + 2.02 beta + 0.37 (1 - sin t)^3] / cos t.

For pure bending the handbook's closed form can be set beside the boundary-collocation results
that Brown & Srawley (1966, ASTM STP 410, p. 13) fitted for a/W <= 0.6 (to 0.2 %),
F = (1.99 - 2.47 beta + 12.97 beta^2 - 23.17 beta^3 + 24.80 beta^4) / sqrt(pi): the two differ by
up to 2.3 % (at a/W = 0.3), which bounds how closely any model can be said to match "the
handbook" in bending.

In in-plane shear (a shear force Q per unit thickness across the cracked section, no moment
there) the handbook gives K_II = (Q / W) sqrt(pi a) F_II(a/W) with

    F_II = (1.122 - 0.561 beta + 0.085 beta^2 + 0.180 beta^3) / sqrt(1 - beta),

whose deep-crack limit, with b = W - a the ligament, is K_II -> C_inf Q / sqrt(b),
C_inf = sqrt(pi) (1.122 - 0.561 + 0.085 + 0.180) = 1.464: the ligament carries the shear
force as a neck, whatever the crack's depth.  Our strip FE (:func:`gearcrack.mechanics.fracture.
strip_response`, ``"shear"``) gives K_II sqrt(b) / Q = 1.463, 1.461, 1.460 at a/W = 0.9, 0.95,
0.98 (``sif.csv``); the shallower values depend on how the shear enters the strip.

The crack adds to the strip's compliance what its energy-release rate G = K^2 / E' releases as it
grows (Irwin; Tada et al. part 2): per unit thickness,

    Delta C(a) = (2 / E') int_0^a (K(s) / P)^2 ds.

:mod:`gearcrack.mechanics.fracture` checks our finite-element model against both, and
:mod:`gearcrack.mechanics.crack_rules` builds the ``compliance`` crack rule of
``fillet_foundation`` on them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

CASES = ("bending", "tension")

#: The in-plane shear case (its K is K_II; module docstring).
SHEAR_CASE = "shear"


def geometry_factor(case: str, a_over_w: FloatArray) -> FloatArray:
    """F(a/W) of the edge-cracked strip in pure ``"bending"`` or ``"tension"``."""
    beta = np.asarray(a_over_w, dtype=float)
    t = math.pi * beta / 2
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(t > 0, np.tan(t) / t, 1.0)  # tan t / t -> 1 for a vanishing crack
    root = np.sqrt(ratio) / np.cos(t)
    if case == "bending":
        return root * (0.923 + 0.199 * (1 - np.sin(t)) ** 4)
    if case == "tension":
        return root * (0.752 + 2.02 * beta + 0.37 * (1 - np.sin(t)) ** 3)
    raise ValueError(f"case must be one of {CASES}, not {case!r}")


def _shear_polynomial(beta: FloatArray) -> FloatArray:
    return 1.122 - 0.561 * beta + 0.085 * beta**2 + 0.180 * beta**3


def shear_geometry_factor(a_over_w: FloatArray) -> FloatArray:
    """F_II(a/W) of the edge-cracked strip in in-plane shear (module docstring)."""
    beta = np.asarray(a_over_w, dtype=float)
    return _shear_polynomial(beta) / np.sqrt(1 - beta)


#: K_II sqrt(b) / Q of the edge-cracked strip in shear as its ligament b vanishes (a/W -> 1).
DEEP_SHEAR_FACTOR = math.sqrt(math.pi) * float(_shear_polynomial(np.float64(1.0)))


def brown_srawley_bending(a_over_w: FloatArray) -> FloatArray:
    """F(a/W) of the edge-cracked strip in pure bending by Brown & Srawley's polynomial."""
    b = np.asarray(a_over_w, dtype=float)
    return (1.99 - 2.47 * b + 12.97 * b**2 - 23.17 * b**3 + 24.80 * b**4) / math.sqrt(math.pi)


def nominal_stress(case: str, load: FloatArray, width: FloatArray) -> FloatArray:
    """The stress sigma of K: 6 M / W^2 in bending (``load`` = M [N m/m]), P / W in tension [Pa]."""
    return 6 * load / width**2 if case == "bending" else load / width


def stress_intensity(case: str, a: FloatArray, width: FloatArray, load: FloatArray) -> FloatArray:
    """K_I of an edge crack of depth ``a`` [m] in a strip of ``width`` [m] [Pa m^0.5]."""
    return (
        nominal_stress(case, load, width)
        * np.sqrt(math.pi * np.asarray(a, dtype=float))
        * geometry_factor(case, np.asarray(a) / width)
    )


def compliance(case: str, a: float, width: float, e_prime: float, nodes: int = 64) -> float:
    """Delta C(a) = (2/E') int_0^a (K/P)^2 ds per unit thickness [m/N per m, or 1/(N m)].

    K^2 / P^2 = sigma_1^2 pi s F(s/W)^2 is smooth on [0, a < W): Gauss-Legendre in s.
    """
    x, w = np.polynomial.legendre.leggauss(nodes)
    s = a * (x + 1) / 2
    k = stress_intensity(case, s, width, 1.0)
    return 2 / e_prime * float(np.sum(w * k**2)) * a / 2
