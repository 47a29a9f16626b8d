"""Every reader on mutated copies of every shipped file: parsed, or its own format error.

A reader of a text format has two honest answers: the parsed contents, or an error that
names the file and the line. Anything else on a damaged file (a raw ``UnicodeDecodeError``,
``ZeroDivisionError``, ``OverflowError``, ``MemoryError``, a hang while allocating what a
header promised) is a defect. The mutations are the ones real damage makes: a flipped
byte, a deleted or duplicated span or line, a truncated file, two lines swapped, a
number replaced by a huge, negative or non-ASCII one, a byte-order mark. They are seeded,
so a failure prints a mutant that reproduces it.
"""

from __future__ import annotations

import math
import os
import random
import signal
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from boss_tutorial.paths import data_path, package_data_dir
from boss_tutorial.world.movingai import MapFormatError, read_map, read_scen
from boss_tutorial.world.mprim import MprimFormatError, read_mprim
from boss_tutorial.world.mdf import read_mdf
from boss_tutorial.world.rndf import RNDFFormatError, load_course, read_rndf
from boss_tutorial.world.tokens import TokenError, parse_float, parse_int

#: Seconds one read of one mutant may take; a defect of this kind took 20 s and more.
TIME_BOUND_S = 3.0

NETWORKS = {}


def _mdf_with_network(path):
    """An MDF is read against the RNDF it names, as load_mission does."""
    name = "final_event" if "final_event" in os.path.basename(path) else "sample"
    if name not in NETWORKS:
        NETWORKS[name] = load_course(name)
    return read_mdf(path, NETWORKS[name])


READERS = {  # suffix -> (readers, the error each may raise)
    ".map": ((read_map,), MapFormatError),
    ".scen": ((read_scen,), MapFormatError),
    ".mprim": ((read_mprim,), MprimFormatError),
    ".rndf": ((read_rndf,), RNDFFormatError),
    ".mdf": ((read_mdf, _mdf_with_network), RNDFFormatError),
}

SHIPPED = sorted(str(p.relative_to(package_data_dir()))
                 for p in package_data_dir().rglob("*") if p.suffix in READERS)

HUGE = [b"1000000000000", b"99999999999999999999999", b"1e308", b"-1e308", b"1e999", b"-1",
        b"0", b"-0", b"+5", b"1_0", "\u0663".encode(), "\uff11".encode(), b"nan", b"inf",
        b"0x10", b"4294967297", b"-9223372036854775809", b"9" * 400]


def mutate(data: bytes, rng: random.Random) -> bytes:
    """One random mutation of ``data`` of the kinds real damage makes."""
    n = len(data)
    kind = rng.randrange(9)
    i = rng.randrange(n)
    if kind == 0:                                       # flip a byte
        return data[:i] + bytes([rng.randrange(256)]) + data[i + 1:]
    if kind == 1:                                       # delete a span
        return data[:i] + data[i + rng.randint(1, 40):]
    if kind == 2:                                       # duplicate a span
        j = i + rng.randint(1, 200)
        return data[:j] + data[i:j] + data[j:]
    if kind == 3:                                       # truncate
        return data[:i]
    lines = data.split(b"\n")
    a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
    if kind == 4:                                       # swap two lines
        lines[a], lines[b] = lines[b], lines[a]
    elif kind == 5:                                     # delete or duplicate a line
        if rng.random() < 0.5:
            del lines[a]
        else:
            lines.insert(a, lines[b])
    elif kind in (6, 7):                                # a number becomes a huge one
        words = lines[a].split(b" ") if b"\t" not in lines[a] else lines[a].split(b"\t")
        sep = b" " if b"\t" not in lines[a] else b"\t"
        k = rng.randrange(len(words))
        words[k] = rng.choice(HUGE)
        lines[a] = sep.join(words)
    else:                                               # a byte-order mark, or a stray one
        return (b"\xef\xbb\xbf" + data) if rng.random() < 0.5 else \
            data[:i] + rng.choice([b"\xef\xbb\xbf", b"\xc3\xa9", b"\x00", b"\x1c"]) + data[i:]
    return b"\n".join(lines)


def n_mutants(size: int) -> int:
    """300 mutants for a small file, fewer for a large one: about 2 MB of text read per
    file, so the whole test stays within about 15 s on the 21 shipped files."""
    return max(20, min(300, 2_000_000 // max(size, 1)))


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout()


def run_reader(reader, path, error):
    """Read ``path``; return None, or a description of what went wrong."""
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, 4 * TIME_BOUND_S)
    start = time.perf_counter()
    try:
        reader(path)
    except error as err:
        message = str(err)
        if not message.startswith(str(path)) and os.path.basename(path) not in message:
            return f"{type(err).__name__} does not name the file: {message!r}"
    except _Timeout:
        return f"still running after {4 * TIME_BOUND_S} s"
    except Exception as err:  # noqa: BLE001 - any other exception is the defect
        return f"raw {type(err).__name__}: {err}"[:300]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    elapsed = time.perf_counter() - start
    if elapsed > TIME_BOUND_S:
        return f"took {elapsed:.1f} s"
    return None


@pytest.mark.parametrize("name", SHIPPED)
def test_every_reader_on_mutated_shipped_files(name, tmp_path):
    source = data_path(name)
    data = source.read_bytes()
    readers, error = READERS[source.suffix]
    rng = random.Random(f"{name}-2026")
    failures = []
    target = tmp_path / source.name
    for k in range(n_mutants(len(data))):
        mutant = mutate(data, rng)
        target.write_bytes(mutant)
        for reader in readers:
            problem = run_reader(reader, target, error)
            if problem:
                keep = tmp_path / f"mutant{k}{source.suffix}"
                keep.write_bytes(mutant)
                failures.append(f"mutant {k} ({keep}), {reader.__name__}: {problem}")
        if len(failures) >= 5:
            break
    assert not failures, "\n".join(failures)


def test_the_shipped_files_parse():
    for name in SHIPPED:
        path = data_path(name)
        for reader in READERS[path.suffix][0]:
            reader(path)


# --------------------------------------------------------------------------- the known defects
def _tiny_rndf(old="", new=""):
    text = ("RNDF_name tiny\nnum_segments 1\nnum_zones 0\nsegment 1\nnum_lanes 1\nlane 1.1\n"
            "num_waypoints 2\ncheckpoint 1.1.2 1\n1.1.1 40.0 -80.0\n1.1.2 40.0 -79.999\n"
            "end_lane\nend_segment\nend_file\n")
    return text.replace(old, new) if old else text


@pytest.mark.parametrize("reader, text, error, needle", [
    (read_rndf, _tiny_rndf("num_lanes 1", "num_lanes 1000000000000"), RNDFFormatError,
     "num_lanes is 1000000000000, more than"),
    (read_rndf, "RNDF_name x\nnum_segments 0\nnum_zones 0\nend_file\n", RNDFFormatError,
     "num_segments must be >= 1"),
    (read_rndf, _tiny_rndf("num_waypoints 2", "num_waypoints 1_0"), RNDFFormatError,
     "num_waypoints must be a non-negative integer, got '1_0'"),
    (read_rndf, _tiny_rndf("num_waypoints 2", "num_waypoints +2"), RNDFFormatError,
     "got '+2'"),
    (read_rndf, _tiny_rndf("num_waypoints 2", "num_waypoints \u0662"), RNDFFormatError,
     "is not ASCII text"),
    (read_rndf, _tiny_rndf("checkpoint 1.1.2 1", "checkpoint 1.1.2 2\ncheckpoint 1.1.2 1"),
     RNDFFormatError, "waypoint 1.1.2 is already checkpoint 2 (line 8)"),
    (read_scen, "version 1\n0\tm\t3\t2\t0\t0\t2\t1\t2\xe9\n", MapFormatError,
     "2: byte 0xc3 at column 18 is not ASCII text"),
    (read_map, "type octile\nheight 2\nwidth 1000000000000\nmap\n..\n..\n", MapFormatError,
     "row 0 has 2 characters, expected width 1000000000000"),
    (read_map, "type octile\nheight 1_0\nwidth 2\nmap\n..\n..\n", MapFormatError,
     "height must be a positive integer"),
])
def test_known_defects_are_format_errors(tmp_path, reader, text, error, needle):
    path = tmp_path / "f.txt"
    path.write_bytes(text.encode("utf-8"))
    start = time.perf_counter()
    with pytest.raises(error) as info:
        reader(path)
    assert needle in str(info.value) and str(path) in str(info.value)
    assert time.perf_counter() - start < 1.0


MPRIM = ("resolution_m: 0.5\nnumberofangles: 1\ntotalnumberofprimitives: 1\nprimID: 0\n"
         "startangle_c: 0\nendpose_c: 2 0 0\nadditionalactioncostmult: 1\n"
         "intermediateposes: 2\n0 0 0\n1.0 0 0\n")


@pytest.mark.parametrize("old, new, needle", [
    ("intermediateposes: 2", "intermediateposes: 1000000000000", "only 6 numbers are left"),
    ("1.0 0 0", "1e308 0 0", "must be <= 1000000.0"),
    ("totalnumberofprimitives: 1", "totalnumberofprimitives: 100000000000",
     "too few for that many primitives"),
    ("numberofangles: 1", "numberofangles: 1000000000000", "numberofangles must be <= 1024"),
    ("endpose_c: 2 0 0", "endpose_c: \uff12 0 0", "byte 0xef at column 12 is not ASCII"),
])
def test_mprim_defects_are_format_errors(tmp_path, old, new, needle):
    path = tmp_path / "p.mprim"
    path.write_bytes(MPRIM.replace(old, new).encode("utf-8"))
    with pytest.raises(MprimFormatError, match="p.mprim, line") as info:
        read_mprim(path)
    assert needle in str(info.value)


def test_a_byte_order_mark_is_skipped_by_every_reader(tmp_path):
    for name in SHIPPED:
        source = data_path(name)
        if source.stat().st_size > 100_000:
            continue
        target = tmp_path / source.name
        target.write_bytes(b"\xef\xbb\xbf" + source.read_bytes())
        for reader in READERS[source.suffix][0]:
            reader(target)               # parses, and says nothing about '\ufeff'


def test_mdf_maximum_speed_of_zero_is_an_error(tmp_path):
    text = data_path("sample_mission.mdf").read_text()
    assert "\n1\t0\t30\n" in text
    path = tmp_path / "m.mdf"
    path.write_text(text.replace("\n1\t0\t30\n", "\n1\t0\t0\n"))
    with pytest.raises(RNDFFormatError, match="max > 0 mph, got 0 0"):
        read_mdf(path)


# --------------------------------------------------------------------------- property tests
@settings(max_examples=300, deadline=None)
@given(st.text(max_size=25))
def test_parse_int_takes_exactly_ascii_decimal_integers(text):
    body = text[1:] if text.startswith("-") else text
    ascii_int = 0 < len(body) <= 18 and all(c in "0123456789" for c in body)
    try:
        value = parse_int(text, "n", signed=True)
    except TokenError:
        assert not ascii_int
    else:
        assert ascii_int and value == int(text)


@settings(max_examples=300, deadline=None)
@given(st.one_of(st.text(alphabet="0123456789.-+eE_ \u0663infa", max_size=12),
                 st.floats(allow_nan=True).map(repr)))
def test_parse_float_never_takes_what_c_decimal_text_would_not(text):
    try:
        value = parse_float(text, "x", exponent=True)
    except TokenError:
        return
    assert all(c in "0123456789.-+eE" for c in text) and not text.startswith("+")
    assert "e+" in text.lower() or "+" not in text
    assert value == float(text) and math.isfinite(value)


@settings(max_examples=60, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(["sample_rndf_rev1.5.rndf", "sbpl/unicycle_noturninplace.mprim",
                        "movingai/maps/dao/arena.map", "movingai/scenarios/dao/arena.map.scen",
                        "sample_mission.mdf"]),
       st.integers(0, 10**6), st.binary(min_size=1, max_size=8))
def test_any_bytes_anywhere_give_parsed_or_format_error(tmp_path, name, where, junk):
    source = data_path(name)
    data = source.read_bytes()
    i = where % len(data)
    target = tmp_path / source.name
    target.write_bytes(data[:i] + junk + data[i:])
    readers, error = READERS[source.suffix]
    for reader in readers:
        assert run_reader(reader, target, error) is None
