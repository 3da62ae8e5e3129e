"""The real tooth profile of a rack-generated spur gear: involute and trochoidal root fillet.

Beyond the thesis, whose tooth is an involute standing on the base circle (modelling note 13).  A
gear cut by the standard basic rack (ISO 53: addendum of the rack = dedendum of the gear
``h_f m``, tip radius ``rho_f m``, no profile shift) has the involute from the *form radius*,
where the rack's straight flank meets its tip round, up to the tip, and below it the root
fillet: the envelope of the rack's tip round as the rack rolls on the pitch circle, an offset
trochoid (Litvin & Fuentes 2004, *Gear Geometry and Applied Theory*; Ma et al. 2014,
*Eng. Fail. Anal.* 44, "improved" profile with the transition curve).  The fillet ends on the
root circle ``r_f = r - h_f m`` at the angle ``theta_f`` from the tooth centre line; beyond it
the flat tip of the rack cuts the root circle.

Coordinates: gear centre at the origin, the tooth's centre line along +y, the loaded flank
(right, the side of the thesis's crack) at x > 0.  Lengths in metres, angles in radians.

Envelope.  With the rack displaced by ``s`` (the gear turned by ``s / r``), the rack round's
centre is ``C = (x_c + s, y_c)`` in the fixed frame and the instantaneous centre of the rolling
motion is the pitch point ``I = (0, r)``; the generated point is the point of the round on the
line ``CI`` (the contact normal passes through ``I``), turned back into the gear's frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Angle between the fillet tangent and the tooth centre line at the critical section of
#: ISO 6336-3 method B (external gears): where the tooth root stress peaks and root cracks
#: start (Lewicki & Ballarini 1997, *J. Mech. Des.* 119, 88).
CRITICAL_TANGENT_ANGLE = math.radians(30.0)


#: Points of the fillet and of the involute in the flank's section table.
SECTION_TABLE_POINTS = 801


@dataclass(frozen=True)
class ToothProfile:
    """One gear's rack-generated tooth (zero profile shift).

    Parameters
    ----------
    teeth
        Tooth count z.
    module
        Module m [m].
    pressure_angle
        Pressure angle alpha_0 of the rack [rad].
    addendum_coefficient
        Addendum h_a in modules (tip radius r + h_a m).
    dedendum_coefficient
        Dedendum h_f in modules (= addendum of the generating rack; root radius r - h_f m).
    fillet_radius_coefficient
        Tip radius of the generating rack rho_f in modules.
    bore_radius_ratio
        Inner radius of the gear body over the root radius, r_int / r_f (1 / h_fi of Sainsot et
        al. 2004); the finite-element reference clamps the body there.
    """

    teeth: int
    module: float
    pressure_angle: float
    addendum_coefficient: float = 1.0
    dedendum_coefficient: float = 1.25
    fillet_radius_coefficient: float = 0.38
    bore_radius_ratio: float = 0.5

    # --- radii --------------------------------------------------------------------------
    @property
    def pitch_radius(self) -> float:
        """Pitch radius r = z m / 2 [m]."""
        return self.teeth * self.module / 2

    @property
    def base_radius(self) -> float:
        """r_b = r cos(alpha_0) [m]."""
        return self.pitch_radius * math.cos(self.pressure_angle)

    @property
    def tip_radius(self) -> float:
        """r_a = r + h_a m [m]."""
        return self.pitch_radius + self.addendum_coefficient * self.module

    @property
    def root_radius(self) -> float:
        """r_f = r - h_f m [m]."""
        return self.pitch_radius - self.dedendum_coefficient * self.module

    @property
    def bore_radius(self) -> float:
        """r_int: inner radius of the body [m]."""
        return self.bore_radius_ratio * self.root_radius

    @property
    def alpha2(self) -> float:
        """Half base-tooth angle pi/(2z) + inv(alpha_0) (thesis eq 3.10) [rad]."""
        a0 = self.pressure_angle
        return math.pi / (2 * self.teeth) + math.tan(a0) - a0

    # --- the generating rack ------------------------------------------------------------
    @property
    def _rho(self) -> float:
        return self.fillet_radius_coefficient * self.module

    @property
    def _round_drop(self) -> float:
        """h_f m - rho: depth of the round's centre below the rack's pitch line [m]."""
        return self.dedendum_coefficient * self.module - self._rho

    @property
    def round_centre_x(self) -> float:
        """x_c: distance of the rack round's centre from the tooth centre line at s = 0 [m]."""
        a0 = self.pressure_angle
        return (
            math.pi * self.module / 4 + self._rho / math.cos(a0) + self._round_drop * math.tan(a0)
        )

    @property
    def root_angle(self) -> float:
        """theta_f: angle from the centre line where the fillet meets the root circle [rad]."""
        return self.round_centre_x / self.pitch_radius

    @property
    def form_depth(self) -> float:
        """Depth below the pitch line where the rack's flank meets its round [m]."""
        return self._round_drop + self._rho * math.sin(self.pressure_angle)

    @property
    def form_radius(self) -> float:
        """Radius where the involute meets the fillet (start of the involute) [m]."""
        roll = self.pitch_radius * math.sin(self.pressure_angle) - self.form_depth / math.sin(
            self.pressure_angle
        )
        return math.hypot(self.base_radius, roll)

    @property
    def alpha_form(self) -> float:
        """The thesis's profile parameter alpha of the form point (alpha_2 at the base)."""
        return self.alpha2 - math.sqrt(max(self.form_radius**2 / self.base_radius**2 - 1, 0.0))

    @property
    def alpha_tip(self) -> float:
        """The profile parameter alpha of the tip (negative: -alpha_1 at the tip)."""
        return self.alpha2 - math.sqrt(self.tip_radius**2 / self.base_radius**2 - 1)

    @property
    def fillet_range(self) -> tuple[float, float]:
        """Rack displacements s generating the fillet: (form point, root circle) [m]."""
        start = -self.round_centre_x - self._round_drop / math.tan(self.pressure_angle)
        return start, -self.round_centre_x

    # --- points -------------------------------------------------------------------------
    def involute(self, alpha: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Loaded-flank involute point (x, y) and dy/dalpha at profile parameter alpha.

        x = r_b [sin a + (a2 - a) cos a], y = r_b [cos a - (a2 - a) sin a] (thesis eqs 3.7-3.9).
        """
        alpha = np.asarray(alpha, dtype=float)
        rb, a2 = self.base_radius, self.alpha2
        x = rb * (np.sin(alpha) + (a2 - alpha) * np.cos(alpha))
        y = rb * (np.cos(alpha) - (a2 - alpha) * np.sin(alpha))
        dy = -rb * (a2 - alpha) * np.cos(alpha)
        return x, y, dy

    def fillet(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Loaded-flank fillet point (x, y) and (dx/ds, dy/ds) at rack displacement ``s``."""
        s = np.asarray(s, dtype=float)
        rho, drop, r = self._rho, self._round_drop, self.pitch_radius
        u = self.round_centre_x + s
        d = np.hypot(u, drop)
        fx = u + rho * u / d
        fy = (r - drop) - rho * drop / d
        dfx = 1 + rho / d - rho * u**2 / d**3
        dfy = rho * drop * u / d**3
        phi = s / r
        c, sn = np.cos(phi), np.sin(phi)
        x = c * fx - sn * fy
        y = sn * fx + c * fy
        dx = c * dfx - sn * dfy + (-sn * fx - c * fy) / r
        dy = sn * dfx + c * dfy + (c * fx - sn * fy) / r
        return x, y, dx, dy

    def critical_point(self) -> tuple[float, float, float]:
        """(s, x, y) of the fillet point whose tangent makes 30 degrees with the centre line.

        ISO 6336-3's critical section of the tooth root, where root cracks start.  Where the
        fillet's tangent never gets that steep (very short fillets), its steepest point, the
        form point.
        """
        return self._critical_point

    @cached_property
    def _critical_point(self) -> tuple[float, float, float]:
        """:meth:`critical_point`, found once by bisection."""
        lo, hi = self.fillet_range  # form point (steep) ... root (flat)
        _, _, dx, dy = self.fillet(np.array([lo, hi]))
        angle = np.arctan2(np.abs(dx), np.abs(dy))
        if angle[0] >= CRITICAL_TANGENT_ANGLE:
            s = lo
        else:
            for _ in range(80):
                mid = (lo + hi) / 2
                _, _, dxm, dym = self.fillet(np.array(mid))
                if math.atan2(abs(float(dxm)), abs(float(dym))) < CRITICAL_TANGENT_ANGLE:
                    lo = mid
                else:
                    hi = mid
            s = (lo + hi) / 2
        x, y, _, _ = self.fillet(np.array(s))
        return s, float(x), float(y)

    def half_thickness_at(self, y: FloatArray) -> FloatArray:
        """Half thickness h(y) of the tooth section at height y along the centre line [m].

        0 above the tip; the root circle's chord half-width below the fillet's end.
        """
        y = np.asarray(y, dtype=float)
        table_y, table_h = self.section_table()
        inside = np.interp(y, table_y, table_h)
        below = np.sqrt(np.maximum(self.root_radius**2 - y**2, 0.0))
        return np.where(y > table_y[-1], 0.0, np.where(y < table_y[0], below, inside))

    def half_thickness_slope_at(self, y: FloatArray) -> FloatArray:
        """dh/dy of :meth:`half_thickness_at` on the flank (fillet and involute) [-].

        The table's derivative, interpolated linearly between its points; 0 outside the flank.
        """
        table_y, _ = self.section_table()
        return np.interp(y, table_y, self._section_slope, left=0.0, right=0.0)

    def section_table(self, points: int = SECTION_TABLE_POINTS) -> tuple[FloatArray, FloatArray]:
        """Heights (ascending) and half thicknesses of the loaded flank, root to tip.

        ``points`` on the fillet and as many on the involute; the default table is computed
        once per profile (read-only arrays).
        """
        if points == SECTION_TABLE_POINTS:
            return self._section_table
        return self._flank_points(points)

    def _flank_points(self, points: int) -> tuple[FloatArray, FloatArray]:
        s = np.linspace(*self.fillet_range, points)[::-1]
        fx, fy, _, _ = self.fillet(s)
        alpha = np.linspace(self.alpha_form, self.alpha_tip, points)[1:]
        ix, iy, _ = self.involute(alpha)
        return np.concatenate([fy, iy]), np.concatenate([fx, ix])

    @cached_property
    def _section_table(self) -> tuple[FloatArray, FloatArray]:
        table = self._flank_points(SECTION_TABLE_POINTS)
        for array in table:
            array.flags.writeable = False
        return table

    @cached_property
    def _section_slope(self) -> FloatArray:
        table_y, table_h = self.section_table()
        return np.gradient(table_h, table_y)

    def outline(self, points: int = 60) -> FloatArray:
        """Closed polygon (N, 2) of the tooth above the root circle, right root to left root.

        Right root circle end, right fillet, right involute, tip arc, and the mirror images.
        """
        s = np.linspace(*self.fillet_range, points)[::-1]  # root -> form point
        fx, fy, _, _ = self.fillet(s)
        alpha = np.linspace(self.alpha_form, self.alpha_tip, points)[1:]
        ix, iy, _ = self.involute(alpha)
        right = np.column_stack([np.concatenate([fx, ix]), np.concatenate([fy, iy])])
        tip_angle = math.atan2(right[-1, 0], right[-1, 1])
        arc = np.linspace(tip_angle, -tip_angle, max(points // 4, 3))[1:-1]
        tip = self.tip_radius * np.column_stack([np.sin(arc), np.cos(arc)])
        left = right[::-1] * np.array([-1.0, 1.0])
        return np.vstack([right, tip, left])

    # --- checks -------------------------------------------------------------------------
    def problems(self, mating_addendum_coefficient: float) -> list[tuple[str, str]]:
        """(key, reason) for every reason this profile cannot be generated; empty if it can.

        ``mating_addendum_coefficient`` is the other gear's addendum (tip clearance).
        """
        found = []
        a0, m = self.pressure_angle, self.module
        if self.dedendum_coefficient * math.tan(a0) >= math.pi / 4:
            found.append(
                (
                    "dedendum_coefficient",
                    f"{self.dedendum_coefficient} modules: the generating rack's tooth comes to a "
                    "point above that depth, so the tooth spaces of neighbouring teeth would "
                    "overlap (h_f tan(alpha_0) must stay below pi/4)",
                )
            )
            return found
        if self.dedendum_coefficient <= mating_addendum_coefficient:
            found.append(
                (
                    "dedendum_coefficient",
                    f"{self.dedendum_coefficient} modules is not deeper than the mating gear's "
                    f"addendum ({mating_addendum_coefficient} modules): its tip would hit the "
                    "root (no tip clearance)",
                )
            )
        if self.fillet_radius_coefficient >= self.dedendum_coefficient:
            found.append(
                (
                    "root_fillet_radius_coefficient",
                    f"{self.fillet_radius_coefficient} modules is not smaller than the "
                    f"dedendum ({self.dedendum_coefficient} modules)",
                )
            )
            return found
        if self.round_centre_x > math.pi * m / 2 + 1e-12 * m:
            largest = (math.pi / 4 - self.dedendum_coefficient * math.tan(a0)) / (
                1 / math.cos(a0) - math.tan(a0)
            )
            found.append(
                (
                    "root_fillet_radius_coefficient",
                    f"{self.fillet_radius_coefficient} modules is too large for the tooth space: "
                    "the two tip rounds of the generating rack would overlap (at most "
                    f"{largest:.3f} modules with this dedendum and pressure angle)",
                )
            )
        if self.form_depth > self.pitch_radius * math.sin(a0) ** 2:
            limit = 2 * self.form_depth / m / math.sin(a0) ** 2
            found.append(
                (
                    "dedendum_coefficient",
                    f"with {self.teeth} teeth the generating rack cuts through the base of the "
                    f"tooth (undercut: needs at least {limit:.1f} teeth for this dedendum and "
                    "fillet radius); the fillet model needs a full involute above the fillet",
                )
            )
        if self.root_radius <= 0 or not 0 < self.bore_radius < self.root_radius:
            found.append(
                (
                    "dedendum_coefficient",
                    "the root circle must lie outside the gear body's bore",
                )
            )
        return found
