"""Numba kernels called per step from Python with arguments of fixed types.

The step kernels take named records (named tuples of arrays: the step operators, the
shaft state, the history, the exchange state). Numba's dispatcher resolves the type of
a named tuple in Python on every call (a cost per array it holds), which the per-step
provider path would pay several times per step. The
arrays of these records never change type during a run, so :class:`BoundKernel`
resolves the signature once, at its first call, and then calls the compiled entry point
for it directly (``Dispatcher.compile(signature)`` returns it, loading it from the disk
cache when it is there).

The caller guarantees that every later call passes arguments of the first call's types
(the same records; fresh arrays of the same dtype, dimension and layout, e.g. the
``np.ascontiguousarray(..., dtype=np.float64)`` of a bearing answer): the entry point
does not check them again.
"""
from __future__ import annotations

from numba import typeof


class BoundKernel:
    """A numba kernel bound to the argument types of its first call.

    Parameters
    ----------
    kernel : numba dispatcher (``@njit``)

    Examples
    --------
    >>> import numpy as np
    >>> from numba import njit
    >>> total = BoundKernel(njit(lambda x, k: x.sum() * k))
    >>> total(np.ones(3), 2.0)
    6.0
    """

    __slots__ = ("kernel", "_entry")

    def __init__(self, kernel):
        self.kernel = kernel
        self._entry = None

    def __call__(self, *args):
        entry = self._entry
        if entry is None:
            entry = self._entry = self.kernel.compile(tuple(typeof(a) for a in args))
        return entry(*args)
