"""One Python function compiled twice: serially, and with threads (``prange`` over tiles or chunks).

numba names its cache files after a function's qualified name, so each
variant is compiled from a copy under a name of its own (else the two would
load each other's machine code from the cache).  ``calls`` replaces globals
of the copy (name=compiled function), e.g. the threaded variant of a
function that it calls.  The variants compute the same numbers bit for bit:
every tile or chunk writes only its own entries, and what is summed over
them is summed afterwards, in order.
"""

from __future__ import annotations

import types

from numba import njit


def compiled(function, name: str, parallel: bool, **calls):
    """``function`` compiled with numba under ``name`` (its module's), with threads if ``parallel``."""
    namespace = dict(function.__globals__, **calls) if calls else function.__globals__
    copy = types.FunctionType(function.__code__, namespace, name, function.__defaults__, function.__closure__)
    copy.__qualname__ = name
    copy.__doc__ = function.__doc__
    copy.__module__ = function.__module__
    return njit(cache=True, error_model="numpy", parallel=parallel)(copy)
