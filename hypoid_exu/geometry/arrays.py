"""Read-only arrays for the frozen results of the geometry and TCA stages.

Results such as PitchCone and TCAResult are cached and handed to every caller; their
arrays are made read-only so that one caller cannot change what the next one gets.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

__all__ = ["read_only"]

_Array = TypeVar("_Array", bound=np.ndarray)


def read_only(array: _Array) -> _Array:
    """Mark a freshly computed array read-only and return it (no copy).

    Parameters
    ----------
    array : ndarray
        An array the caller owns (just computed, not shared with its input).

    Returns
    -------
    ndarray
        The same array, with ``array.flags.writeable`` False.
    """
    array.setflags(write=False)
    return array
