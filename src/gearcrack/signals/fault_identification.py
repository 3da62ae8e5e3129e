"""Telling faults apart under noise: a classifier of fault kind and severity band (issue 22).

Beyond the thesis, whose future work asks for "new techniques that can identify different kinds
of gear damage".  The studies of one gearbox, one per ``fault.kind`` (the sweep
``fault_kinds``), give clean records of every level.  Monitoring campaigns
(:func:`gearcrack.signals.campaign.noisy_indicators`, the noise study's code) draw noisy records
of them at each SNR and evaluate the indicator catalogue on every signal kind; a record's
*indicator vector* is those values (every signal and indicator that applies) and the tooth
energy profiles of its TSA residual and difference signal
(:mod:`gearcrack.signals.tooth_profile`: where in the mesh of the most energetic tooth the
vibration lies, which the catalogue's summaries do not keep).  Its class is
``healthy`` for the healthy level, else ``kind:band`` with the severity band of its level,
``small`` (up to a third of the study's largest level), ``medium`` (up to two thirds) or
``large``.  A random forest (scikit-learn) is trained on the campaigns of one seed and tested on
those of another, at each SNR.

Outputs: the confusion of kinds, the accuracy per band (of the kind-and-band class and of the
kind alone) and, at one SNR, the indicators that carry each kind's decisions (permutation
importance on that kind's test records).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from gearcrack.level_dim import level_dim
from gearcrack.signals import campaign as cp
from gearcrack.signals import levels as level_sets
from gearcrack.signals.noise_study import _campaign
from gearcrack.signals.tooth_profile import profile_names
from gearcrack.study.settings import AnalysisSettings, NoiseSettings

__all__ = [
    "BANDS",
    "Records",
    "accuracy_rows",
    "campaign_records",
    "confusion_rows",
    "severity_band",
]

BANDS = ("small", "medium", "large")
"""Severity bands: thirds of a study's largest level."""


def severity_band(level: float, largest: float) -> str:
    """``healthy`` at 0, else the band of ``level`` among thirds of ``largest`` [percent]."""
    if level == 0:
        return "healthy"
    share = level / largest
    return BANDS[min(int(math.ceil(share * 3 - 1e-9)) - 1, 2)] if share > 0 else BANDS[0]


@dataclass(frozen=True)
class Records:
    """Indicator vectors of noisy records, with their kind, level and band."""

    features: np.ndarray  # (records, features)
    kind: np.ndarray  # (records,) fault kind, "healthy" at level 0
    band: np.ndarray  # (records,) severity band
    level: np.ndarray  # (records,) percent
    names: tuple[str, ...]  # "signal/indicator" of each feature

    @property
    def label(self) -> np.ndarray:
        """The class: ``healthy`` or ``kind:band``."""
        return np.where(self.kind == "healthy", "healthy", np.char.add(self.kind, ":" + self.band))


def campaign_records(
    kind: str,
    signals: xr.Dataset,
    analysis: AnalysisSettings,
    noise: NoiseSettings,
    *,
    snr_db: float,
    realizations: int,
    seed: int,
    smallest_percent: float,
    profile: tuple[int, int],
) -> Records:
    """Indicator vectors of ``realizations`` noisy campaigns of one study at one SNR.

    The study's campaign (:func:`gearcrack.signals.noise_study.noise_dataset`'s design: its
    analysis signal, Method 2 reference, sigma0 and spectral baseline records) with ``seed``;
    every level of every campaign is one record, except the faulty levels below
    ``smallest_percent`` of the study's largest (its near-healthy baseline).  ``profile``
    (``teeth_around``, ``bins_per_tooth``) shapes the tooth energy profiles that follow the
    indicators (features ``"tsa_residual/tooth_energy_01"`` ... ``"/peak_tooth_ratio"``).
    """
    dim = level_dim(signals)
    sets = level_sets.crack_level_sets(signals, analysis)
    x = level_sets.analysed_signal(signals, analysis).to_numpy().astype(np.float64)
    levels = signals[dim].to_numpy().astype(np.float64)
    design = _campaign(signals, sets, noise, analysis)
    result = cp.noisy_indicators(
        x,
        design,
        snr_db=[snr_db],
        realizations=realizations,
        seed=seed,
        level_keys=levels.tolist(),
        profile=profile,
    )
    values = result.values[0]  # (realization, signal, indicator, level)
    applies = ~np.all(np.isnan(values), axis=(0, 3))
    names = tuple(
        f"{signal}/{indicator}"
        for s, signal in enumerate(cp.NOISY_SIGNALS)
        for i, indicator in enumerate(cp.NOISY_INDICATORS)
        if applies[s, i]
    )
    features = values[:, applies, :].transpose(0, 2, 1).reshape(-1, len(names))
    # (realization, profile signal, level, feature) -> records in (realization, level) order.
    profiles = result.tooth_profiles[0].transpose(0, 2, 1, 3)
    profiles = profiles.reshape(features.shape[0], -1)
    features = np.hstack([features, profiles])
    names += tuple(
        f"{signal}/{name}" for signal in cp.PROFILE_SIGNALS for name in profile_names(*profile)
    )
    level = np.tile(levels, realizations)
    largest = float(levels.max())
    band = np.array([severity_band(v, largest) for v in level])
    kinds = np.where(level == 0, "healthy", kind)
    keep = (level == 0) | (level >= smallest_percent / 100 * largest)
    return Records(features[keep], kinds[keep], band[keep], level[keep], names)


def combine(parts: Sequence[Records]) -> Records:
    """Records of several studies together (their features must have the same names)."""
    names = parts[0].names
    if any(p.names != names for p in parts):
        raise ValueError("the studies' indicator vectors differ; they need the same analysis")
    return Records(
        np.vstack([p.features for p in parts]),
        np.concatenate([p.kind for p in parts]),
        np.concatenate([p.band for p in parts]),
        np.concatenate([p.level for p in parts]),
        names,
    )


def fit_classifier(train: Records, trees: int, seed: int):
    """A random forest of ``trees`` trees (scikit-learn) on ``train``'s classes."""
    from sklearn.ensemble import RandomForestClassifier  # noqa: PLC0415 (optional dependency)

    forest = RandomForestClassifier(n_estimators=trees, random_state=seed, n_jobs=1)
    return forest.fit(_clean(train.features), train.label)


def _clean(features: np.ndarray) -> np.ndarray:
    """Features with NaN (an undefined indicator of one record) as a value no record has."""
    return np.where(np.isnan(features), -1e30, features)


def predict(classifier, records: Records) -> tuple[np.ndarray, np.ndarray]:
    """Predicted kind and band of each record (``healthy``: band ``healthy``)."""
    label = classifier.predict(_clean(records.features)).astype(str)
    parts = np.char.partition(label, ":")
    kind, band = parts[:, 0], parts[:, 2]
    return kind, np.where(kind == "healthy", "healthy", band)


def confusion_rows(
    snr_db: float, records: Records, kind: np.ndarray, kinds: Sequence[str]
) -> list[dict[str, Any]]:
    """Rows ``snr_db, true_kind, predicted_kind, count`` of the confusion of kinds."""
    rows = []
    for true in kinds:
        for guess in kinds:
            count = int(np.sum((records.kind == true) & (kind == guess)))
            rows.append(
                {"snr_db": snr_db, "true_kind": true, "predicted_kind": guess, "count": count}
            )
    return rows


def accuracy_rows(
    snr_db: float, records: Records, kind: np.ndarray, band: np.ndarray
) -> list[dict[str, Any]]:
    """Rows ``snr_db, severity_band, accuracy, kind_accuracy, records`` per true band.

    ``accuracy``: kind and band both right (the classifier's class); ``kind_accuracy``: the
    kind right.  The healthy records form the band ``healthy``.
    """
    rows = []
    for name in ("healthy", *BANDS):
        chosen = records.band == name
        if not chosen.any():
            continue
        right_kind = kind[chosen] == records.kind[chosen]
        right = right_kind & (band[chosen] == records.band[chosen])
        rows.append(
            {
                "snr_db": snr_db,
                "severity_band": name,
                "accuracy": float(right.mean()),
                "kind_accuracy": float(right_kind.mean()),
                "records": int(chosen.sum()),
            }
        )
    return rows


def decision_rows(
    snr_db: float, classifier, records: Records, kinds: Sequence[str], *, top: int, seed: int
) -> list[dict[str, Any]]:
    """The ``top`` indicators that carry each kind's decisions, by permutation importance.

    For each true kind, the drop of the kind accuracy on that kind's test records when one
    feature is shuffled among all test records (mean of 3 shuffles with ``seed``); ties (a kind
    whose decisions several redundant indicators carry, so that no single shuffle moves them)
    are ranked by the forest's impurity importance, which the rows also give.
    """
    rng = np.random.default_rng(seed)
    base_kind, _ = predict(classifier, records)
    rows = []
    shuffled = []
    for j in range(records.features.shape[1]):
        kinds_j = []
        for _ in range(3):
            features = records.features.copy()
            features[:, j] = rng.permutation(features[:, j])
            permuted = Records(features, records.kind, records.band, records.level, records.names)
            kinds_j.append(predict(classifier, permuted)[0])
        shuffled.append(kinds_j)
    for true in kinds:
        chosen = records.kind == true
        base = float(np.mean(base_kind[chosen] == true))
        drops = [
            base - float(np.mean([np.mean(k[chosen] == true) for k in shuffled[j]]))
            for j in range(len(records.names))
        ]
        importance = classifier.feature_importances_
        order = np.lexsort((-importance, -np.round(drops, 12)))
        for rank, j in enumerate(order[:top], start=1):
            rows.append(
                {
                    "snr_db": snr_db,
                    "true_kind": true,
                    "rank": rank,
                    "indicator": records.names[j],
                    "accuracy_drop": drops[j],
                    "forest_importance": float(importance[j]),
                    "kind_accuracy": base,
                }
            )
    return rows


def signature_table(parts: Mapping[str, xr.Dataset]) -> dict[str, np.ndarray]:
    """Clean indicator changes [percent] of each kind's study (signal, indicator, level)."""
    return {
        kind: data["indicator_change"].transpose("signal", "indicator", level_dim(data)).to_numpy()
        for kind, data in parts.items()
    }
