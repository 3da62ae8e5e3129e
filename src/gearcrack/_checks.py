"""Argument checks shared by the signal-processing modules (one message for one mistake)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


def as_signal(x: ArrayLike, name: str, min_samples: int = 2) -> NDArray[np.float64]:
    """``x`` as a float64 array with ``min_samples`` or more on its last axis (real-valued)."""
    arr = np.asarray(x)
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be real-valued, got dtype {arr.dtype}")
    arr = arr.astype(np.float64, copy=False)
    if arr.ndim == 0 or arr.shape[-1] < min_samples:
        raise ValueError(
            f"{name} must have >= {min_samples} samples on its last axis, got shape {arr.shape}"
        )
    return arr


def positive(value: float, name: str) -> float:
    """``value`` as a float, raising unless it is finite and > 0."""
    out = float(value)
    if not (math.isfinite(out) and out > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return out


def count(value: int, name: str, minimum: int = 0) -> int:
    """``value`` as an int, raising unless it is an integer >= ``minimum`` (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)
