"""Fourier-series models of the mesh stiffness (thesis section 4.2-4.3, eqs 4.8-4.9).

Eq 4.8, healthy gears:  k(t) = a0/2 + sum_r [a_r cos(2 pi r f_m t) + b_r sin(2 pi r f_m t)].
Eq 4.9, cracked pinion: k(t) = (1 + sum_l [c_l cos(2 pi l f_1 t) + d_l sin(2 pi l f_1 t)])
                               * (eq 4.8 part),
with R = 40 mesh harmonics and L = 80 shaft harmonics in the thesis (NOTES item 12).

Fitting.  Eq 4.8 is linear in its coefficients, so it is solved as linear least squares
(:func:`fit_mesh_series`); on samples spaced uniformly over whole mesh periods this equals the
discrete Fourier coefficients.  Eq 4.9 is bilinear: linear in (a, b) for fixed (c, d) and the
other way round.  :func:`fit_product_series` minimizes its squared error by alternating least
squares (exact solves for one group with the other fixed), started from the eq 4.8 fit and
c = d = 0.  The first sweep removes almost all of the error that eq 4.8 leaves at a crack
(at 79 % crack, from 12 % to 2.2 % relative RMS); later sweeps creep along nearly redundant
directions (the mesh harmonics are shaft harmonics too, so the product form is almost
degenerate), which change the fitted curve little: a trust-region solver (MATLAB's
``lsqcurvefit``, which the thesis used, or scipy's ``least_squares``) reaches 2.07 % after
100 evaluations and 200 times the cost.  Plain Gauss-Newton diverges for the same reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve

FloatArray = NDArray[np.float64]


def harmonic_design(t: FloatArray, fundamental: float, harmonics: int) -> FloatArray:
    """Columns [1/2, cos(2 pi r f t) for r = 1..R, sin(2 pi r f t) for r = 1..R], (n, 2R + 1)."""
    phase = 2 * np.pi * fundamental * np.asarray(t)[:, None] * np.arange(1, harmonics + 1)
    return np.hstack([np.full((phase.shape[0], 1), 0.5), np.cos(phase), np.sin(phase)])


@dataclass(frozen=True)
class MeshSeries:
    """Eq 4.8: ``coefficients = [a0, a_1..a_R, b_1..b_R]`` at ``mesh_frequency`` [Hz]."""

    coefficients: FloatArray
    mesh_frequency: float

    @property
    def harmonics(self) -> int:
        """R, the number of mesh harmonics."""
        return (self.coefficients.size - 1) // 2

    def __call__(self, t: FloatArray) -> FloatArray:
        """k(t) [N/m]."""
        return harmonic_design(t, self.mesh_frequency, self.harmonics) @ self.coefficients


@dataclass(frozen=True)
class ProductSeries:
    """Eq 4.9: the mesh series times (1 + shaft series), ``shaft = [c_1..c_L, d_1..d_L]``."""

    mesh: MeshSeries
    shaft: FloatArray
    shaft_frequency: float

    @property
    def shaft_harmonics(self) -> int:
        """L, the number of shaft harmonics."""
        return self.shaft.size // 2

    def modulation(self, t: FloatArray) -> FloatArray:
        """The shaft factor 1 + sum_l [c_l cos + d_l sin]."""
        return 1 + harmonic_design(t, self.shaft_frequency, self.shaft_harmonics)[:, 1:] @ (
            self.shaft
        )

    def __call__(self, t: FloatArray) -> FloatArray:
        """k(t) [N/m]."""
        return self.modulation(t) * self.mesh(t)


def fit_mesh_series(t: FloatArray, k: FloatArray, mesh_frequency: float, harmonics: int):
    """Least-squares fit of eq 4.8 to samples ``k`` at times ``t``."""
    design = harmonic_design(t, mesh_frequency, harmonics)
    coefficients, *_ = np.linalg.lstsq(design, k, rcond=None)
    return MeshSeries(coefficients, mesh_frequency)


@dataclass(frozen=True)
class FitReport:
    """How a fit went: sweeps and the relative RMS error before the first and after each."""

    iterations: int
    errors: FloatArray


def fit_product_series(
    t: FloatArray,
    k: FloatArray,
    mesh_frequency: float,
    shaft_frequency: float,
    mesh_harmonics: int,
    shaft_harmonics: int,
    *,
    max_sweeps: int = 20,
    tolerance: float = 1e-3,
) -> tuple[ProductSeries, FitReport]:
    """Least-squares fit of eq 4.9 by alternating least squares (see the module docstring).

    Each sweep solves exactly for the shaft coefficients (c, d) with the mesh part fixed, then
    for the mesh coefficients (a, b) with the shaft factor fixed; the error cannot increase.
    Sweeps stop when one lowers the relative RMS error by less than ``tolerance`` (relative).
    """
    mesh_basis = harmonic_design(t, mesh_frequency, mesh_harmonics)
    shaft_basis = harmonic_design(t, shaft_frequency, shaft_harmonics)[:, 1:]
    mesh_coef = _weighted_lstsq(mesh_basis, np.ones_like(k), k)
    shaft_coef = np.zeros(shaft_basis.shape[1])
    errors = [relative_rms_error(k, mesh_basis @ mesh_coef)]
    for _ in range(max_sweeps):
        mesh_part = mesh_basis @ mesh_coef
        shaft_coef = _weighted_lstsq(shaft_basis, mesh_part, k - mesh_part)
        modulation = 1 + shaft_basis @ shaft_coef
        mesh_coef = _weighted_lstsq(mesh_basis, modulation, k)
        errors.append(relative_rms_error(k, modulation * (mesh_basis @ mesh_coef)))
        if errors[-2] - errors[-1] <= tolerance * errors[-2]:
            break
    series = ProductSeries(MeshSeries(mesh_coef, mesh_frequency), shaft_coef, shaft_frequency)
    return series, FitReport(len(errors) - 1, np.array(errors))


def _weighted_lstsq(basis: FloatArray, weight: FloatArray, target: FloatArray) -> FloatArray:
    """argmin_x ||weight (basis x) - target|| by the normal equations (well conditioned)."""
    design = weight[:, None] * basis
    return solve(design.T @ design, design.T @ target, assume_a="pos")


def relative_rms_error(k: FloatArray, fitted: FloatArray) -> float:
    """RMS of (fit - data) over RMS of the data [-]."""
    return float(np.sqrt(np.mean((fitted - k) ** 2) / np.mean(k**2)))


class TrigSeries:
    """A real trigonometric polynomial of period ``period`` with an exact antiderivative.

    f(t) = C_0 + 2 Re sum_{n=1}^{H} C_n exp(i n w t), w = 2 pi / period.  Used as k_t(t) by
    :func:`gearcrack.dynamics.simulate`, which needs its exact mean over each time step.
    """

    def __init__(self, coefficients: NDArray[np.complex128], period: float):
        self.coefficients = np.asarray(coefficients, dtype=complex)
        self.period = period
        self._omega = 2 * np.pi / period * np.arange(self.coefficients.size)

    @classmethod
    def from_series(cls, series: MeshSeries | ProductSeries, shaft_frequency: float):
        """Expand eq 4.8 or eq 4.9 in harmonics of the shaft frequency."""
        mesh = series.mesh if isinstance(series, ProductSeries) else series
        ratio = round(mesh.mesh_frequency / shaft_frequency)
        if not np.isclose(ratio * shaft_frequency, mesh.mesh_frequency):
            raise ValueError("the mesh frequency must be a whole multiple of the shaft frequency")
        r = mesh.harmonics
        mesh_c = np.zeros(ratio * r + 1, dtype=complex)
        a = mesh.coefficients
        mesh_c[0] = a[0] / 2
        mesh_c[ratio * np.arange(1, r + 1)] = (a[1 : r + 1] - 1j * a[r + 1 :]) / 2
        if isinstance(series, MeshSeries):
            return cls(mesh_c, 1 / shaft_frequency)
        el = series.shaft_harmonics
        shaft_c = np.zeros(el + 1, dtype=complex)
        shaft_c[0] = 1.0
        shaft_c[1:] = (series.shaft[:el] - 1j * series.shaft[el:]) / 2
        # Product of two real series: convolution of their two-sided coefficient sequences.
        two_sided = np.convolve(_two_sided(mesh_c), _two_sided(shaft_c))
        centre = (two_sided.size - 1) // 2
        return cls(two_sided[centre:], 1 / shaft_frequency)

    def __call__(self, t: FloatArray) -> FloatArray:
        """f(t)."""
        return self._evaluate(t, self.coefficients)

    def integral(self, t: FloatArray) -> FloatArray:
        """Exact integral of f from 0 to ``t``."""
        t = np.asarray(t, dtype=float)
        periodic = self.coefficients.copy()
        periodic[0] = 0
        periodic[1:] /= 1j * self._omega[1:]
        start = self._evaluate(np.zeros(1), periodic)[0]
        return self.coefficients[0].real * t + self._evaluate(t, periodic) - start

    def grid_values(self, steps: int) -> FloatArray:
        """Values f(t_j) at t_j = j period / steps, j = 0..steps, by one FFT (exact)."""
        if steps <= 2 * (self.coefficients.size - 1):
            return self(np.arange(steps + 1) * self.period / steps)
        spectrum = np.zeros(steps, dtype=complex)
        n = np.arange(1, self.coefficients.size)
        spectrum[n] = self.coefficients[1:]
        spectrum[-n] += np.conj(self.coefficients[1:])
        values = (np.fft.ifft(spectrum) * steps).real + self.coefficients[0].real
        return np.append(values, values[0])

    def grid_integral(self, steps: int) -> FloatArray:
        """:meth:`integral` at t_j = j period / steps, j = 0..steps, by one FFT (exact)."""
        size = max(steps, 2 * self.coefficients.size + 1)
        if size % steps:
            return self.integral(np.arange(steps + 1) * self.period / steps)
        spectrum = np.zeros(size, dtype=complex)
        periodic = self.coefficients[1:] / (1j * self._omega[1:])
        n = np.arange(1, self.coefficients.size)
        spectrum[n] = periodic
        spectrum[-n] += np.conj(periodic)
        values = (np.fft.ifft(spectrum) * size).real  # sum over +-n of C_n e^{i n w t}
        values = values[:: size // steps]
        t = np.arange(steps + 1) * self.period / steps
        out = self.coefficients[0].real * t
        out[:-1] += values - values[0]  # after a whole period the periodic part is back at 0
        return out

    def _evaluate(self, t: FloatArray, coefficients) -> FloatArray:
        t = np.asarray(t, dtype=float)
        flat = t.ravel()
        result = np.empty(flat.size)
        for start in range(0, flat.size, 1024):  # bounded memory: 1024 x H at a time
            phases = np.exp(1j * np.outer(flat[start : start + 1024], self._omega))
            result[start : start + 1024] = (
                coefficients[0].real + 2 * (phases[:, 1:] @ coefficients[1:]).real
            )
        return result.reshape(t.shape)


def _two_sided(one_sided: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """[conj(C_H) .. conj(C_1), C_0, C_1 .. C_H] of a real series."""
    return np.concatenate([np.conj(one_sided[:0:-1]), one_sided])
