"""Lubricated (EHL) cylindrical roller bearing model and its ROS 2 service node.

The physics modules are pure Python/numba; ``bearing_service`` is the thin ROS adapter
returning race forces and tangent matrices per co-simulation step.
"""

import sys as _sys

from tribo_common.numba_cache import ensure_writable_cache as _ensure_writable_cache

# before any kernel is defined: numba raises at a cache=True decorator whose cache folder
# cannot be written; move it to a writable one and say so (tribo_common.numba_cache)
_note = _ensure_writable_cache()
if _note:
    print(f"{__name__}: {_note}", file=_sys.stderr, flush=True)
