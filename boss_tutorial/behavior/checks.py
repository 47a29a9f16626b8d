"""Input checks shared by the behavior modules: clear errors naming the bad value."""

from __future__ import annotations

import math
import numbers


def check_number(name: str, value, minimum=None, allow_inf: bool = False) -> float:
    """Return ``value`` as a float, or raise naming ``name``.

    Raises
    ------
    TypeError
        If ``value`` is not a real number (booleans are refused too).
    ValueError
        If it is NaN, infinite (unless ``allow_inf``), or below ``minimum``.

    Examples
    --------
    >>> check_number("speed", 3)
    3.0
    >>> check_number("gap", -1.0, minimum=0)
    Traceback (most recent call last):
    ...
    ValueError: gap must be >= 0, got -1.0
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}")
    value = float(value)
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        raise ValueError(f"{name} must be finite, got {value}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return value
