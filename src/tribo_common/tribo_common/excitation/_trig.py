"""Element-wise sine that gives bit-for-bit the numbers of :func:`math.sin`.

The excitation is evaluated two ways: per step with scalars (``math.sin``, fast
for one value) and over arrays of times. numpy's ``np.sin`` may use SIMD
kernels whose results differ from the C library's in the last bit on some
CPUs, so the array path maps ``math.sin`` over the values instead (about
60 ns per value): ``Excitation.sample`` and ``Excitation.evaluate`` then agree
exactly on every platform.
"""
from __future__ import annotations

import math

import numpy as np


def sin(x: np.ndarray) -> np.ndarray:
    """``math.sin`` of every element of a 1-D float array.

    Parameters
    ----------
    x : numpy.ndarray
        Angles, rad (1-D, float64).

    Returns
    -------
    numpy.ndarray
        Sines, same shape.

    Examples
    --------
    >>> sin(np.array([0.0, math.pi / 2])).tolist()
    [0.0, 1.0]
    """
    return np.fromiter(map(math.sin, x.tolist()), dtype=np.float64, count=x.size)
