"""Involute spur-gear pair geometry (thesis ch. 3, eqs 3.10, 3.23-3.32).

All lengths are in metres and all angles in radians.  The tooth model of Yang & Lin (1987) and
Tian (2004), which the thesis uses, starts the involute at the base circle; the parameter
``alpha`` of a point on the profile is the angle, seen from the gear centre, between the tooth
centre line and the radius to the point where the profile's normal touches the base circle
(eqs 3.7-3.9).  A contact point is then described by ``alpha_1``: the contact lies at
``alpha = -alpha_1`` (eq 3.9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

INCH = 0.0254  # m


@dataclass(frozen=True)
class GearPair:
    """A standard (full-depth, addendum = one module) involute spur gear pair.

    Parameters
    ----------
    n_pinion, n_gear
        Tooth counts N1 (driving pinion) and N2 (driven gear).
    module
        Module m [m]; a diametral pitch P [1/inch] converts as m = 0.0254 / P.
    pressure_angle
        Pressure angle alpha_0 [rad].
    face_width
        Tooth width L [m].
    youngs_modulus
        E [Pa].
    poisson_ratio
        nu [-].
    addendum_coefficient
        Addendum in modules (1 for the thesis's full-depth teeth, eqs 3.27-3.28).
    """

    n_pinion: int
    n_gear: int
    module: float
    pressure_angle: float
    face_width: float
    youngs_modulus: float
    poisson_ratio: float
    addendum_coefficient: float = 1.0

    # --- radii (eqs 3.27-3.30) -------------------------------------------------------------
    @property
    def pitch_radius_pinion(self) -> float:
        """Pitch radius of the pinion, N1 m / 2 [m]."""
        return self.n_pinion * self.module / 2

    @property
    def pitch_radius_gear(self) -> float:
        """Pitch radius of the gear, N2 m / 2 [m]."""
        return self.n_gear * self.module / 2

    @property
    def base_radius_pinion(self) -> float:
        """Base radius R_b1 (eq 3.29) [m]."""
        return self.pitch_radius_pinion * math.cos(self.pressure_angle)

    @property
    def base_radius_gear(self) -> float:
        """Base radius R_b2 (eq 3.30) [m]."""
        return self.pitch_radius_gear * math.cos(self.pressure_angle)

    @property
    def outside_radius_pinion(self) -> float:
        """Outside (tip) radius R_O1 = (N1 + 2) m / 2 (eq 3.27) [m]."""
        return (self.n_pinion + 2 * self.addendum_coefficient) * self.module / 2

    @property
    def outside_radius_gear(self) -> float:
        """Outside (tip) radius R_O2 = (N2 + 2) m / 2 (eq 3.28) [m]."""
        return (self.n_gear + 2 * self.addendum_coefficient) * self.module / 2

    @property
    def centre_distance(self) -> float:
        """Centre distance, the sum of the pitch radii [m]."""
        return self.pitch_radius_pinion + self.pitch_radius_gear

    @property
    def gear_ratio(self) -> float:
        """Speed ratio N2 / N1 [-]."""
        return self.n_gear / self.n_pinion

    # --- tooth angles ----------------------------------------------------------------------
    @property
    def alpha2_pinion(self) -> float:
        """Half base-tooth angle of the pinion, pi/(2 N1) + inv(alpha_0) (eq 3.10) [rad]."""
        return half_base_tooth_angle(self.n_pinion, self.pressure_angle)

    @property
    def alpha2_gear(self) -> float:
        """Half base-tooth angle of the gear (eq 3.10 with N2) [rad]."""
        return half_base_tooth_angle(self.n_gear, self.pressure_angle)

    # --- line of action --------------------------------------------------------------------
    @property
    def line_of_action_length(self) -> float:
        """Distance between the two base-circle tangent points, a sin(alpha_0) [m]."""
        return self.centre_distance * math.sin(self.pressure_angle)

    @property
    def tip_roll_length_pinion(self) -> float:
        """Tangent length from the pinion base circle to its tip, sqrt(R_O1^2 - R_b1^2) [m].

        This is MN of eq 3.32 with the sign typo corrected (modelling note 3).
        """
        return math.sqrt(self.outside_radius_pinion**2 - self.base_radius_pinion**2)

    @property
    def tip_roll_length_gear(self) -> float:
        """Tangent length from the gear base circle to its tip, sqrt(R_O2^2 - R_b2^2) [m]."""
        return math.sqrt(self.outside_radius_gear**2 - self.base_radius_gear**2)

    @property
    def contact_length(self) -> float:
        """Length of the path of contact along the line of action [m]."""
        return self.tip_roll_length_pinion + self.tip_roll_length_gear - self.line_of_action_length

    @property
    def base_pitch(self) -> float:
        """Base pitch, 2 pi R_b1 / N1 [m]."""
        return 2 * math.pi * self.base_radius_pinion / self.n_pinion

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio: path of contact over base pitch [-]."""
        return self.contact_length / self.base_pitch

    @property
    def mesh_angle(self) -> float:
        """Pinion rotation during one mesh period, 2 pi / N1 [rad]."""
        return 2 * math.pi / self.n_pinion

    @property
    def contact_angle(self) -> float:
        """Pinion rotation during which one tooth pair is in contact, C_r 2 pi / N1 [rad]."""
        return self.contact_length / self.base_radius_pinion

    @property
    def alpha1_start(self) -> float:
        """Pinion alpha_1 where a tooth enters contact (at the gear tip) [rad].

        The contact point lies on the line of action at the roll length
        R_b1 (alpha_1 + alpha_2) from the pinion's base tangent point (eqs 3.8-3.9).
        """
        roll = self.line_of_action_length - self.tip_roll_length_gear
        return roll / self.base_radius_pinion - self.alpha2_pinion

    @property
    def alpha1_end(self) -> float:
        """Pinion alpha_1 where a tooth leaves contact (at its own tip), angle PO1N of eq 3.32."""
        return self.tip_roll_length_pinion / self.base_radius_pinion - self.alpha2_pinion

    def alpha1_along_path(self, positions: np.ndarray) -> np.ndarray:
        """Pinion alpha_1 at fractions 0-1 (start to end) of one tooth's path of contact [rad]."""
        return self.alpha1_start + np.asarray(positions) * (self.alpha1_end - self.alpha1_start)

    @property
    def double_pair_angle(self) -> float:
        """Double-tooth-pair duration theta_d by Tian's eqs 3.23-3.24 [rad].

        Equals (C_r - 1) 2 pi / N1, which :func:`double_pair_angle_from_contact_ratio` gives;
        the tests check the two agree (modelling note 5).
        """
        n1, n2, a0 = self.n_pinion, self.n_gear, self.pressure_angle
        tip = 2 * self.addendum_coefficient  # the thesis's "+ 2"
        tip_angle_gear = math.acos(n2 * math.cos(a0) / (n2 + tip))
        radius = math.sqrt(
            (n2 + tip) ** 2
            + (n1 + n2) ** 2
            - 2 * (n2 + tip) * (n1 + n2) * math.cos(tip_angle_gear - a0)
        )
        delta = math.acos(n1 * math.cos(a0) / radius)
        tip_angle_pinion = math.acos(n1 * math.cos(a0) / (n1 + tip))
        return math.tan(tip_angle_pinion) - 2 * math.pi / n1 - math.tan(delta)

    @property
    def single_pair_angle(self) -> float:
        """Single-tooth-pair duration theta_s = 2 pi / N1 - theta_d (eq 3.25) [rad]."""
        return self.mesh_angle - self.double_pair_angle

    def double_pair_angle_from_contact_ratio(self) -> float:
        """Double-pair duration (C_r - 1) 2 pi / N1 [rad]."""
        return (self.contact_ratio - 1) * self.mesh_angle

    # --- crack geometry --------------------------------------------------------------------
    @property
    def root_half_thickness(self) -> float:
        """Half tooth thickness of the pinion at the base circle, R_b1 sin(alpha_2) [m]."""
        return self.base_radius_pinion * math.sin(self.alpha2_pinion)

    @property
    def tip_half_thickness(self) -> float:
        """Half chordal tooth thickness h_r of the pinion at its tip (eqs 3.31-3.32) [m]."""
        return half_thickness(self.alpha1_end, self.alpha2_pinion) * self.base_radius_pinion

    def q1_max(self, crack_angle: float) -> float:
        """Crack length at which the crack reaches the centre line (eq 3.26) [m].

        The crack leaves the root at ``crack_angle`` to the centre line, so it crosses the root
        half thickness R_b1 sin(alpha_2) after R_b1 sin(alpha_2) / sin(nu), consistent with
        h_c1 of eq 3.33.  Eq 3.26 prints cos(nu), which agrees only at the thesis's 45 degrees
        (modelling note 18).
        """
        return self.root_half_thickness / math.sin(crack_angle)

    def case12_boundary_q1(self, crack_angle: float) -> float:
        """q1 at which h_c1 (eq 3.33) equals h_r: the Case 1/Case 2 boundary [m]."""
        return (self.root_half_thickness - self.tip_half_thickness) / math.sin(crack_angle)

    def case34_boundary_q2(self, crack_angle: float) -> float:
        """q2 at which h_c2 (eq 3.42) equals h_r: the Case 3/Case 4 boundary [m]."""
        return self.tip_half_thickness / math.sin(crack_angle)

    def full_crack_length(self, crack_angle: float) -> float:
        """Crack length through the whole tooth, 2 q1_max (7.8 mm in the thesis) [m]."""
        return 2 * self.q1_max(crack_angle)

    def half_thickness_at_height(self, height: float) -> float:
        """Pinion half thickness h_x at ``height`` above the base circle (eq 3.7 inverted) [m].

        Zero above the tip: a point there is outside the tooth.
        """
        alpha = np.linspace(-self.alpha1_end, self.alpha2_pinion, 2001)
        rb, a2 = self.base_radius_pinion, self.alpha2_pinion
        x = rb * (np.cos(alpha) - (a2 - alpha) * np.sin(alpha) - np.cos(a2))
        h = rb * (np.sin(alpha) + (a2 - alpha) * np.cos(alpha))
        if height > x[0]:
            return 0.0
        return float(np.interp(height, x[::-1], h[::-1]))

    def crack_leaves_tooth(self, q2: float, crack_angle: float) -> bool:
        """Whether a crack through the centre line (q1_max, then q2) ends outside the tooth."""
        height = (self.q1_max(crack_angle) + q2) * math.cos(crack_angle)
        return q2 * math.sin(crack_angle) >= self.half_thickness_at_height(height)

    # --- checks ----------------------------------------------------------------------------
    def problems(self) -> list[str]:
        """Reasons why this pair cannot be modelled, as sentences; empty when it can."""
        found = []
        if self.contact_ratio < 1:
            found.append(
                f"contact ratio {self.contact_ratio:.3f} is below 1: the teeth lose contact "
                "between mesh cycles"
            )
        undercut_limit = 2 * self.addendum_coefficient / math.sin(self.pressure_angle) ** 2
        for name, teeth in (("pinion", self.n_pinion), ("gear", self.n_gear)):
            if teeth < undercut_limit:
                found.append(
                    f"{name} has {teeth} teeth, fewer than 2 h_a/sin^2(alpha_0) = "
                    f"{undercut_limit:.1f} for this pressure angle: a rack-generated tooth is "
                    "undercut, so the involute profile the stiffness model integrates does "
                    "not exist down to the base circle"
                )
        if self.alpha1_start + self.alpha2_pinion <= 0:
            found.append(
                "the gear tip reaches below the pinion base circle (involute interference): "
                "contact would start off the pinion involute"
            )
        return found


def half_base_tooth_angle(teeth: int, pressure_angle: float) -> float:
    """Half of the base tooth angle, alpha_2 = pi/(2N) + tan(alpha_0) - alpha_0 (eq 3.10)."""
    return math.pi / (2 * teeth) + math.tan(pressure_angle) - pressure_angle


def half_thickness(alpha1, alpha2):
    """Half thickness of the tooth at a profile point, in units of R_b (eq 3.9).

    h / R_b = (alpha_1 + alpha_2) cos(alpha_1) - sin(alpha_1), i.e. the Yang-Lin
    h_x / R_b = sin(alpha) + (alpha_2 - alpha) cos(alpha) at alpha = -alpha_1 (modelling note 2).
    Works on floats and numpy arrays.
    """
    return (alpha1 + alpha2) * np.cos(alpha1) - np.sin(alpha1)


def module_from_diametral_pitch(diametral_pitch_per_inch: float) -> float:
    """Module [m] of a diametral pitch P [1/inch]: m = 25.4 mm / P."""
    return INCH / diametral_pitch_per_inch
