"""Two-component keys packed into one integer, for the heaps of every planner.

Every planner orders OPEN by a key of two integers compared lexicographically: A* and
ARA* by ``(f, -g)`` (smallest f, ties to the larger g), D* Lite and AD* by the papers'
``[k1, k2]``. A heap of tuples compares them element by element through Python's generic
comparison; one integer per key compares in a single machine-level step. So the key
``[k1, k2]`` is stored as::

    pack_key(k1, k2) = k1 * 2**KEY_BITS + k2

Why it is exact. Python integers have no fixed width, so nothing overflows or rounds;
and for ``|k2| < 2**(KEY_BITS - 1)`` the packed order is the lexicographic order: if
``k1 < k1'`` then ``k1 * 2**B + k2 < k1' * 2**B + k2'`` because the two second components
differ by less than ``2**B``, and if ``k1 == k1'`` the second components decide. With
``KEY_BITS = 64`` the second component may be any cost below ``2**63``: every g-value of a
grid is below that (a cost map's largest multiplier keeps a path through every cell of the
largest map under it), and :func:`pack_key` refuses, with a clear error, any key outside
the range rather than order it wrongly. An infinite key (a state nobody can reach, the
key of an empty queue) packs to ``inf``, which compares above every integer. Floats are
refused: the planners keep their keys integral (``costs``), which is what makes D* Lite's
and AD*'s stopping tests exact.

Examples
--------
>>> pack_key(3, -5) < pack_key(3, -4) < pack_key(4, -10**9)
True
>>> unpack_key(pack_key(7, -2)), unpack_key(pack_key(7, 2)), unpack_key(pack_key(0, 0))
((7, -2), (7, 2), (0, 0))
>>> pack_key(float("inf"), float("inf")), unpack_key(float("inf"))
(inf, (inf, inf))
>>> pack_key(1, 2**63)
Traceback (most recent call last):
...
ValueError: key [1, 9223372036854775808]: the second component is outside [-2**63, 2**63)
"""

from __future__ import annotations

import math
import operator

#: Bits below the first key component: the second component lives in them.
KEY_BITS = 64
_HALF = 1 << (KEY_BITS - 1)
#: The second component must stay below this (and at or above its negative).
KEY_LIMIT = _HALF
INF = math.inf


def pack_key(k1, k2, bits: int = KEY_BITS):
    """The key ``[k1, k2]`` as one integer ordered as the pair (``inf`` for an infinite key).

    Parameters
    ----------
    k1, k2 : int
        The key's components; ``-2**63 <= k2 < 2**63``. Both ``inf`` (a state with no
        path yet) gives ``inf``.
    bits : int
        The bits below ``k1`` (``KEY_BITS``); ``k2`` must fit in ``bits - 1`` bits and a
        sign. A search of scaled float costs needs more room.

    Raises
    ------
    ValueError
        If ``k2`` is outside the packable range, or the components are not integers
        (or both infinite).

    Examples
    --------
    >>> pack_key(2, 5) == 2 * 2**64 + 5
    True
    """
    half = _HALF if bits == KEY_BITS else 1 << (bits - 1)
    if type(k1) is int and type(k2) is int and -half <= k2 < half:  # the common case
        return (k1 << bits) + k2
    if k1 == INF and k2 == INF:
        return INF
    try:  # any integer type (numpy's int64 is not a Python int), never a float or bool
        if isinstance(k1, bool) or isinstance(k2, bool):
            raise TypeError
        k1, k2 = operator.index(k1), operator.index(k2)
    except TypeError:
        raise ValueError(f"key [{k1!r}, {k2!r}]: components must be integers (or both inf)")\
            from None
    if -half <= k2 < half:
        return (k1 << bits) + k2
    raise ValueError(f"key [{k1}, {k2}]: the second component is outside "
                     f"[-2**{bits - 1}, 2**{bits - 1})")


def unpack_key(packed, bits: int = KEY_BITS) -> tuple:
    """The pair ``(k1, k2)`` that :func:`pack_key` packed into ``packed``.

    Examples
    --------
    >>> unpack_key(pack_key(-3, -1))
    (-3, -1)
    """
    if packed == INF:
        return (INF, INF)
    k1 = (packed + (1 << (bits - 1))) >> bits  # rounds k2 into [-2**63, 2**63)
    return (k1, packed - (k1 << bits))
