"""search.keys: packed keys order exactly as the pairs they pack, or are refused."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from boss_tutorial.search.keys import KEY_BITS, KEY_LIMIT, pack_key, unpack_key

firsts = st.integers(-(2**200), 2**200)  # Python ints: any size
seconds = st.integers(-KEY_LIMIT, KEY_LIMIT - 1)  # the whole packable range, ends included


def sign(x) -> int:
    return (x > 0) - (x < 0)


@given(a1=firsts, a2=seconds, b1=firsts, b2=seconds)
def test_packed_keys_compare_exactly_as_the_pairs(a1, a2, b1, b2):
    a, b = pack_key(a1, a2), pack_key(b1, b2)
    pair = (a1, a2) > (b1, b2)
    assert (a > b) == pair and (a == b) == ((a1, a2) == (b1, b2))
    assert sign(a - b) == sign((a1 > b1) - (a1 < b1) or (a2 > b2) - (a2 < b2))


@given(k1=firsts, k2=seconds)
def test_unpack_returns_the_pair(k1, k2):
    assert unpack_key(pack_key(k1, k2)) == (k1, k2)
    assert type(pack_key(k1, k2)) is int


@given(k1=st.integers(0, 2**40), d=st.integers(0, 2**40))
def test_neighbours_at_the_range_edges_stay_in_order(k1, d):
    """The extreme second components are where a narrower packing would overlap."""
    top, bottom = pack_key(k1, KEY_LIMIT - 1), pack_key(k1 + 1, -KEY_LIMIT)
    assert top < bottom and bottom - top == 1
    assert pack_key(k1, -d) > pack_key(k1, -d - 1)


def test_infinite_key_packs_above_every_finite_key():
    assert pack_key(math.inf, math.inf) == math.inf
    assert pack_key(10**30, KEY_LIMIT - 1) < pack_key(math.inf, math.inf)
    assert unpack_key(math.inf) == (math.inf, math.inf)


def test_numpy_integers_pack_as_python_ints():
    packed = pack_key(np.int64(3), np.int64(-2))
    assert type(packed) is int and packed == pack_key(3, -2) == 3 * 2**KEY_BITS - 2


@pytest.mark.parametrize("k1,k2,match", [
    (1, KEY_LIMIT, "outside"), (1, -KEY_LIMIT - 1, "outside"), (1.5, 0, "integers"),
    (1, 2.0, "integers"), (True, 0, "integers"), (math.inf, 0, "integers"),
    (math.nan, math.nan, "integers"), ("1", 0, "integers"),
])
def test_keys_that_cannot_be_packed_exactly_are_refused(k1, k2, match):
    with pytest.raises(ValueError, match=match):
        pack_key(k1, k2)
