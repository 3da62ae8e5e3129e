"""Where in the mesh a fault acts: the energy of one revolution around its most energetic tooth.

Beyond the thesis (issue 22).  The catalogue's indicators summarise a record's energy and
peakedness; they say little about *where* along a tooth's engagement the vibration changes,
which is what tells the fault kinds apart (a chip acts at the end of the path of contact, pits
in its middle, a crack over the whole single-pair zone, a broken tooth on the timing of the
pair change).  The tooth energy profile of a TSA residual keeps that: the revolution is cut into
``teeth`` equal tooth periods, the period with the largest energy is found (so the profile does
not depend on where the faulty tooth lies against the tachometer), and the energy of
``teeth_around`` periods centred on it, in ``bins_per_tooth`` bins each, is given as shares of
the revolution's energy, with the peak-tooth ratio (largest tooth-period energy over the mean).
"""

from __future__ import annotations

import numpy as np

from gearcrack._checks import FloatArray

__all__ = ["profile_names", "tooth_energy_profile"]


def profile_names(teeth_around: int, bins_per_tooth: int) -> tuple[str, ...]:
    """Names of :func:`tooth_energy_profile`'s features, in its order."""
    bins = teeth_around * bins_per_tooth
    return (*(f"tooth_energy_{b + 1:02d}" for b in range(bins)), "peak_tooth_ratio")


def tooth_energy_profile(
    revolution: FloatArray, teeth: int, *, teeth_around: int, bins_per_tooth: int
) -> FloatArray:
    """The tooth energy profile of one revolution of a signal (module docstring).

    Parameters
    ----------
    revolution
        Samples of one revolution, shape ``(..., n)``, uniform in shaft angle (a TSA residual or
        difference signal).
    teeth
        Teeth of the gear on the averaged shaft: the tooth periods of a revolution.
    teeth_around
        Tooth periods of the profile, centred on the most energetic one (``<= teeth``; for an
        even count the window starts half a period earlier).
    bins_per_tooth
        Bins per tooth period (``n >= teeth * bins_per_tooth``).

    Returns
    -------
    numpy.ndarray
        Shape ``(..., teeth_around * bins_per_tooth + 1)``: the share of the revolution's energy
        ``sum x**2`` in each bin, in angle order, then the peak-tooth ratio (1 for a revolution
        whose tooth periods hold equal energy, ``teeth`` for all of it in one).  A revolution of
        zero energy has shares 0 and ratio 1.
    """
    x = np.asarray(revolution, dtype=np.float64)
    n = x.shape[-1]
    if not 1 <= teeth_around <= teeth:
        raise ValueError(f"teeth_around must be 1 ... teeth ({teeth}), got {teeth_around}")
    if bins_per_tooth < 1 or n < teeth * bins_per_tooth:
        raise ValueError(
            f"bins_per_tooth must be >= 1 with teeth x bins <= samples per revolution ({n}), "
            f"got {bins_per_tooth}"
        )
    energy = x.reshape(-1, n) ** 2
    # Tooth period of each sample: floor(sample * teeth / n), exact in integers.
    period = np.arange(n) * teeth // n
    per_tooth = np.zeros((energy.shape[0], teeth))
    np.add.at(per_tooth, (slice(None), period), energy)
    peak = per_tooth.argmax(axis=1)
    first = peak - teeth_around // 2
    # Bin of each sample counted from the window's start, in units of n / (teeth * bins).
    fine = teeth * bins_per_tooth
    offset = (np.arange(n)[None, :] * fine - first[:, None] * bins_per_tooth * n) % (fine * n)
    index = offset // n
    bins = teeth_around * bins_per_tooth
    inside = index < bins
    rows = np.broadcast_to(np.arange(energy.shape[0])[:, None], index.shape)
    shares = np.zeros((energy.shape[0], bins))
    np.add.at(shares, (rows[inside], index[inside]), energy[inside])
    total = energy.sum(axis=1)
    positive = total > 0
    shares[positive] /= total[positive, None]
    ratio = np.ones(energy.shape[0])
    ratio[positive] = per_tooth[positive].max(axis=1) / (total[positive] / teeth)
    out = np.concatenate([shares, ratio[:, None]], axis=1)
    return out.reshape(*x.shape[:-1], bins + 1)
