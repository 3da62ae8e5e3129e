"""The ``fe_energy`` crack rule: a crack's compliance from its own finite-element SIFs.

Beyond the thesis (issue 24).  The ``compliance`` rule of :mod:`gearcrack.mechanics.crack_rules`
takes the stress intensity factor of a crack from the handbook's edge-cracked strip at the tip;
this rule takes it from our finite elements of the pinion tooth itself
(:func:`gearcrack.mechanics.cracked_tooth.sif_table`: the configured straight crack from the
fillet's 30-degree point, its faces in frictionless contact, K_I and K_II by the interaction
integral) and counts the same energy release.  By Irwin's relation and Castigliano's theorem
(the compliance method of fracture mechanics; Tada, Paris & Irwin, *The Stress Analysis of
Cracks Handbook*, introduction), a crack of length q adds to the compliance of the unit mesh
force at alpha_1

    Delta C(q, alpha_1) = (2 L / E) int_0^q [K_I^2 + K_II^2](s, alpha_1) ds,

K per newton on the tooth of face width L (plane stress, as the stiffness models).  The FE
crack compliance obeys this identity to 0.3-3 % (``sif_tooth.csv``); it is what the strip rule
misses where the contact lies low on the tooth, near or below a deep crack's tip: the load
then acts on the wedge between the crack and the loaded flank, which no section at the tip
represents (modelling note 32).

The table.  K is computed once per model and crack angle, when a crack first needs it
(:func:`gearcrack.mechanics.cracked_tooth.energy_table`, about 30 s on one core), at
:data:`TABLE_LENGTHS` crack lengths graded towards the longest,
q_j = q_end (1 - (1 - j/n)^TABLE_GRADING), and at :data:`TABLE_POSITIONS` contact positions
over the path of contact.  q_end is the length at which the ligament at the tip,
b = h(y_t) + x_t, is :data:`END_LIGAMENT` of the tooth's width there; a longer crack is
refused.  As the ligament vanishes K^2 grows like 1/b in shear and tension (the deep-crack
limits of the strip; faster in bending), so the table holds g = (K_I^2 + K_II^2) b, which
varies slowly; g is linear between the table's lengths (zero at q = 0, where K^2 ~ q) and
between its contact positions in alpha_1 (clamped outside), and
Delta C = (2 L / E) int g / b ds is summed by Gauss-Legendre over each table interval.
stiffness.nc keeps the table (:data:`STORED`), so that the growth stage's pair stiffness reads
it instead of computing it again.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

FloatArray = NDArray[np.float64]

#: Crack lengths of the FE table (besides q = 0), graded towards the longest (module docstring).
TABLE_LENGTHS = 16
#: Exponent of the table's grading towards its longest crack (1: uniform).
TABLE_GRADING = 1.5
#: Contact positions of the FE table, from the start (0) to the end (1) of the path of contact.
TABLE_POSITIONS = 13
#: The table's longest crack leaves this fraction of the tooth's width as the ligament.
END_LIGAMENT = 0.01
#: FE element size along the loaded tooth and the crack, in modules (as the verification's).
ELEMENT_SIZE_MODULES = 0.05
#: Gauss-Legendre nodes per table interval of the energy integral.
NODES = 16
#: The modules the FE table needs (the packages of the ``verification`` extra).
FE_PACKAGES = ("skfem", "triangle")


@dataclass(frozen=True)
class EnergyTable:
    """The FE table of one model and crack angle (module docstring).

    ``lengths`` (n + 1,) [m] from 0; ``alpha1`` (P,) [rad]; ``weighted_release`` (n + 1, P):
    g = (K_I^2 + K_II^2) b [Pa^2 m^2 / N^2], 0 at q = 0.
    """

    angle: float
    lengths: FloatArray
    alpha1: FloatArray
    weighted_release: FloatArray


def ligament(model, q: FloatArray, angle: float) -> FloatArray:
    """The section's width beyond the crack tip, b = h(y_t) + x_t, at crack lengths q [m]."""
    x0, y0 = model.crack_start()
    q = np.asarray(q, dtype=float)
    return model.pinion.half_thickness_at(y0 + q * math.cos(angle)) + x0 - q * math.sin(angle)


def end_length(model, angle: float) -> float:
    """q_end: the crack length whose ligament is :data:`END_LIGAMENT` of the section's width."""
    _, y0 = model.crack_start()

    def margin(q: float) -> float:
        width = 2 * float(model.pinion.half_thickness_at(np.array(y0 + q * math.cos(angle))))
        return float(ligament(model, q, angle)) - END_LIGAMENT * width

    upper = model.full_crack_length(angle)
    while margin(upper) > 0:  # a tooth wide enough to hold the full crack: search on
        upper *= 2
    return brentq(margin, 0.0, upper, xtol=1e-12)


def table_lengths(model, angle: float) -> FloatArray:
    """The table's crack lengths q_1 ... q_n [m], graded towards q_end (module docstring)."""
    steps = np.arange(1, TABLE_LENGTHS + 1) / TABLE_LENGTHS
    return end_length(model, angle) * (1 - (1 - steps) ** TABLE_GRADING)


class EnergySource:
    """Where a model's tables come from: ``compute(model, angle)``, kept per crack angle.

    A :class:`~gearcrack.mechanics.fillet_stiffness.FilletModel` with the ``fe_energy`` rule
    holds one (its ``energy``, :func:`gearcrack.mechanics.cracked_tooth.energy_source`, which
    the stiffness stage's callers hand to :func:`gearcrack.study.pipeline.stiffness_stage`),
    so that the stiffness models import no finite elements (nor do the stages that only read
    them) and a table is computed only when a crack asks for it.
    """

    def __init__(self, compute: Callable[[Any, float], EnergyTable]):
        self.compute = compute
        self.tables: dict[float, EnergyTable] = {}

    def table(self, model, angle: float) -> EnergyTable:
        """The table of ``model`` (this source's model's geometry) for ``angle``."""
        if angle not in self.tables:
            self.tables[angle] = self.compute(model, angle)
        return self.tables[angle]


#: stiffness.nc's names of a kept table: its variable, its two dimensions, its angle's attribute.
STORED = ("crack_energy_release", "energy_crack_length", "energy_alpha1", "energy_crack_angle")


def stored_variables(source: EnergySource) -> tuple[dict, dict, dict]:
    """(data variables, coordinates, attributes) of the table ``source`` computed, for a Dataset.

    Empty if it computed none (no crack needed one); the stiffness stage writes them into
    stiffness.nc, so that the later stages (growth) read the table instead of rerunning the FE.
    """
    if not source.tables:
        return {}, {}, {}
    ((angle, table),) = source.tables.items()
    name, length, alpha1, angle_attr = STORED
    units = {"units": "Pa2 m2 N-2", "long_name": "(K_I^2 + K_II^2) b of the fe_energy FE table"}
    coords = {
        length: (
            length,
            table.lengths,
            {"units": "m", "long_name": "fe_energy table's crack length"},
        ),
        alpha1: (alpha1, table.alpha1, {"units": "rad", "long_name": "fe_energy table's alpha_1"}),
    }
    return {name: ((length, alpha1), table.weighted_release, units)}, coords, {angle_attr: angle}


def stored_source(dataset) -> EnergySource:
    """A source that gives back the table kept in a stiffness.nc (:func:`stored_variables`)."""
    name, length, alpha1, angle_attr = STORED
    kept = EnergyTable(
        float(dataset.attrs[angle_attr]),
        dataset[length].to_numpy(),
        dataset[alpha1].to_numpy(),
        dataset[name].to_numpy(),
    )

    def compute(_model, angle: float) -> EnergyTable:
        if not math.isclose(angle, kept.angle, rel_tol=1e-12):
            raise ValueError(
                f"stiffness.nc keeps the fe_energy table of {kept.angle} rad, not {angle}"
            )
        return kept

    return EnergySource(compute)


def table_of(model, angle: float) -> EnergyTable:
    """``model``'s table for ``angle`` from its :class:`EnergySource` (ValueError if none)."""
    if model.energy is None:
        raise ValueError(
            "stiffness.crack_section_rule fe_energy: this model has no FE table source "
            "(its energy: gearcrack.mechanics.cracked_tooth.energy_source())"
        )
    return model.energy.table(model, angle)


def crack_compliance(
    model, table: EnergyTable, alpha1: FloatArray, lengths: FloatArray
) -> FloatArray:
    """Delta C of cracks of ``lengths`` (C,) [m] at contacts ``alpha1`` (A,), shape (C, A) [m/N].

    The module docstring's integral over ``table``; a crack longer than the table's longest
    is refused (ValueError).
    """
    pair = model.pair
    alpha1 = np.asarray(alpha1, dtype=float).ravel()
    lengths = np.asarray(lengths, dtype=float).ravel()
    grid = table.lengths
    if np.any(lengths > grid[-1] * (1 + 1e-12)):
        raise ValueError(
            f"a crack of {lengths.max():.4g} m is longer than the fe_energy rule's table "
            f"({grid[-1]:.4g} m, where {100 * END_LIGAMENT:g} % of the tooth's width is left)"
        )
    g = np.array(
        [np.interp(alpha1, table.alpha1, row) for row in table.weighted_release]
    )  # (n + 1, A)
    nodes, weights = np.polynomial.legendre.leggauss(NODES)

    def interval(lo: FloatArray, hi: FloatArray, j: FloatArray) -> FloatArray:
        """int_lo^hi g / b ds within table interval j (lo, hi, j of shape (K,)), (K, A)."""
        s = lo[:, None] + (hi - lo)[:, None] * (nodes + 1) / 2  # (K, nodes)
        fraction = (s - grid[j][:, None]) / (grid[j + 1] - grid[j])[:, None]
        g_s = g[j][:, None, :] + fraction[..., None] * (g[j + 1] - g[j])[:, None, :]
        b_s = ligament(model, s, table.angle)[..., None]
        return np.einsum("n,kna->ka", weights, g_s / b_s) * ((hi - lo) / 2)[:, None]

    whole = np.arange(len(grid) - 1)
    cumulative = np.vstack(
        [np.zeros((1, len(alpha1))), np.cumsum(interval(grid[:-1], grid[1:], whole), axis=0)]
    )
    j = np.clip(np.searchsorted(grid, lengths, side="right") - 1, 0, len(grid) - 2)
    energy = cumulative[j] + interval(grid[j], lengths, j)
    return 2 * pair.face_width / pair.youngs_modulus * energy
