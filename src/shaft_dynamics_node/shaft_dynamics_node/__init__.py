"""Flexible Timoshenko finite-element shaft, modal analysis and implicit integrator.

``shaft_dynamics`` is the co-simulation master node (ROS 2 adapter).
"""

import sys as _sys

from tribo_common.numba_cache import ensure_writable_cache as _ensure_writable_cache

# before any kernel is defined: numba raises at a cache=True decorator whose cache folder
# cannot be written; move it to a writable one and say so (tribo_common.numba_cache)
_note = _ensure_writable_cache()
if _note:
    print(f"{__name__}: {_note}", file=_sys.stderr, flush=True)
