"""Velocity profiles over arc length, and the choice of the fastest safe one.

Lecture slides, "On-road planning / Velocity profiles": *for every trajectory there is a
velocity profile to be chosen; Boss chooses the profile which maximises the speed of the
vehicle while being safe.* Boss used four profile types: **constant**, **linear**,
**linear ramp** and **trapezoidal** (reference spec section 3.1). Their exact Boss
definitions are not public; the ones here are a reconstruction [edu] consistent with the
trapezoidal (v0, a0, v_t, a_f, v_f) parameterisation of public model-predictive
trajectory generators.

Every profile is a chain of segments of constant acceleration over arc length ``s``. On a
segment that starts at ``(s_i, v_i)`` with acceleration ``a_i``::

    v(s)^2 = v_i^2 + 2 a_i (s - s_i)          (so d(v^2)/ds = 2 a)
    t(s)   = t_i + (v(s) - v_i) / a_i          (a_i != 0)
    t(s)   = t_i + (s - s_i) / v_i             (a_i == 0)

Choosing a profile (spec section 3.2, an [edu] structure built from standard physics):

1. a *speed envelope* along the trajectory, the pointwise minimum of the caps
   speed limit; lateral acceleration ``v <= sqrt(a_lat_max / |kappa|)``; stop line
   ``v <= sqrt(v_stop^2 + 2 a_brake (s_stop - s))``; lead vehicle (distance keeping).
   A vehicle faster than the speed limit or the follow speed brakes down to it at
   ``a_brake`` (those caps are ``max(limit, sqrt(v0^2 - 2 a_brake s))``);
2. candidate profiles of the four types, one for each cruise speed the envelope suggests;
3. the *safe* candidates stay under the envelope at every sample and keep the
   acceleration and braking bounds; the *fastest* safe one (least time) wins, and the
   limit it touches is reported (``"lateral acceleration at s = 23.4 m"``).

All quantities are SI: metres, seconds, m/s, m/s^2, 1/m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

CONSTANT = "constant"
LINEAR = "linear"
LINEAR_RAMP = "linear_ramp"
TRAPEZOIDAL = "trapezoidal"
#: Profile types in order of simplicity; ties in travel time go to the simpler type.
PROFILE_TYPES = (CONSTANT, LINEAR, LINEAR_RAMP, TRAPEZOIDAL)

#: Names of the caps in a :class:`SpeedEnvelope`.
SPEED_LIMIT = "speed limit"
LATERAL = "lateral acceleration"
STOP_LINE = "stop line"
LEAD = "lead vehicle"

#: Relative slack when a profile is compared with a cap (floating-point noise only).
_TOL = 1e-9


# --------------------------------------------------------------------------- checks
def _number(name: str, value, *, positive=False, nonnegative=False) -> float:
    """Return ``value`` as a float, or raise a clear error naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number, got {type(value).__name__} {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if nonnegative and value < 0:
        raise ValueError(f"{name} must be >= 0 (a negative value is not allowed), got {value!r}")
    return value


def _sample_points(s_m, name: str = "s_m") -> np.ndarray:
    s = np.asarray(s_m, dtype=float)
    if s.ndim > 1:
        raise ValueError(f"{name} must be a number or a 1-D array, got shape {s.shape}")
    if np.isnan(s).any():
        raise ValueError(f"{name} contains NaN at index {int(np.flatnonzero(np.isnan(s))[0])}")
    return s


# --------------------------------------------------------------------------- profile
@dataclass(frozen=True, eq=False)
class VelocityProfile:
    """Speed over arc length, built of segments of constant acceleration.

    Attributes
    ----------
    kind : str
        ``"constant"``, ``"linear"``, ``"linear_ramp"`` or ``"trapezoidal"``.
    knots_s_m : ndarray, shape (n + 1,)
        Arc length (m) where segments begin and end; ``knots_s_m[0] == 0`` and
        ``knots_s_m[-1]`` is the profile's length.
    knots_v_mps : ndarray, shape (n + 1,)
        Speed (m/s) at each knot.
    accel_mps2 : ndarray, shape (n,)
        Constant acceleration (m/s^2) of each segment, negative when braking.
    params : dict
        The parameters the profile was built from (speeds in m/s, accelerations in
        m/s^2, distances in m), plus ``"triangular"`` and ``"v_peak_mps"`` for the
        trapezoidal type.

    Notes
    -----
    Build profiles with :func:`constant_profile`, :func:`linear_profile`,
    :func:`linear_ramp_profile` and :func:`trapezoidal_profile`, which check their input.
    A profile whose final speed is 0 is *standing* after its end: ``speed`` gives 0 and
    ``time`` gives ``inf`` there. Past the end of a moving profile is an error.
    """

    kind: str
    knots_s_m: np.ndarray
    knots_v_mps: np.ndarray
    accel_mps2: np.ndarray
    params: dict = field(default_factory=dict)

    # knot times are derived once; frozen dataclass, so set through object.__setattr__
    def __post_init__(self):
        v = self.knots_v_mps
        # on constant acceleration dt = 2 ds / (v_i + v_j): exact, and well conditioned
        # near a stop, unlike (v_j - v_i) / a with v_j from a square root
        with np.errstate(over="ignore"):  # a speed like 1e-310 m/s takes forever: inf
            dt = 2.0 * np.diff(self.knots_s_m) / (v[1:] + v[:-1])
        object.__setattr__(self, "_knots_t", np.concatenate([[0.0], np.cumsum(dt)]))

    @property
    def length_m(self) -> float:
        """Arc length (m) the profile covers."""
        return float(self.knots_s_m[-1])

    @property
    def total_time_s(self) -> float:
        """Time (s) to cover the whole profile."""
        return float(self._knots_t[-1])

    @property
    def v0_mps(self) -> float:
        """Initial speed (m/s)."""
        return float(self.knots_v_mps[0])

    @property
    def v_final_mps(self) -> float:
        """Speed (m/s) at the end of the profile."""
        return float(self.knots_v_mps[-1])

    @property
    def v_peak_mps(self) -> float:
        """Highest speed (m/s) along the profile (speeds change monotonically per segment)."""
        return float(self.knots_v_mps.max())

    @property
    def max_accel_mps2(self) -> float:
        """Largest acceleration (m/s^2) used, 0 if the profile never speeds up."""
        return float(max(0.0, self._accel.max()))

    @property
    def max_decel_mps2(self) -> float:
        """Largest deceleration (m/s^2, as a magnitude) used, 0 if it never brakes."""
        return float(max(0.0, -self._accel.min()))

    def _segment(self, s: np.ndarray) -> np.ndarray:
        i = np.searchsorted(self.knots_s_m, s, side="right") - 1
        return np.clip(i, 0, max(0, len(self.accel_mps2) - 1))

    @property
    def _accel(self) -> np.ndarray:
        # a standing profile has no segment: treat it as one segment of length 0 at rest
        return self.accel_mps2 if len(self.accel_mps2) else np.zeros(1)

    def _check_range(self, s: np.ndarray) -> None:
        if (s < -_TOL).any():
            raise ValueError(f"arc length must be >= 0, got {float(s.min())} m")
        beyond = s > self.length_m * (1 + _TOL) + _TOL
        if beyond.any() and self.v_final_mps > 0:
            raise ValueError(f"arc length {float(s[beyond].max())} m is past the end of the "
                             f"profile ({self.length_m} m), which is still moving")

    def _speed_in_segment(self, s: np.ndarray, i: np.ndarray) -> np.ndarray:
        """v(s) on segment i, from whichever end is nearer: then a stop at a knot gives
        exactly 0 rather than the square root of a rounding error."""
        j = np.minimum(i + 1, len(self.knots_s_m) - 1)
        a = self._accel[i]
        from_start = self.knots_v_mps[i] ** 2 + 2.0 * a * (s - self.knots_s_m[i])
        from_end = self.knots_v_mps[j] ** 2 - 2.0 * a * (self.knots_s_m[j] - s)
        near_start = (s - self.knots_s_m[i]) <= (self.knots_s_m[j] - s)
        return np.sqrt(np.maximum(0.0, np.where(near_start, from_start, from_end)))

    def speed(self, s_m) -> np.ndarray:
        """Speed ``v(s)`` (m/s) at arc lengths ``s_m`` (m, scalar or 1-D array).

        Raises
        ------
        ValueError
            If ``s_m`` holds NaN, a negative value, or a value past the end of a profile
            that does not stop there.
        """
        s = _sample_points(s_m)
        self._check_range(s)
        sc = np.clip(s, 0.0, self.length_m)
        i = self._segment(sc)
        v = self._speed_in_segment(sc, i)
        v = np.where(s > self.length_m, 0.0, v)  # standing after a full stop
        return v if v.ndim else float(v)

    def time(self, s_m) -> np.ndarray:
        """Time ``t(s)`` (s) at which arc length ``s_m`` (m) is reached; ``inf`` past a stop.

        Raises
        ------
        ValueError
            As :meth:`speed`.
        """
        s = _sample_points(s_m)
        self._check_range(s)
        sc = np.clip(s, 0.0, self.length_m)
        i = self._segment(sc)
        v_i = self.knots_v_mps[i]
        ds = sc - self.knots_s_m[i]
        v = self._speed_in_segment(sc, i)
        with np.errstate(divide="ignore", invalid="ignore"):
            dt = np.where(ds > 0, 2.0 * ds / (v_i + v), 0.0)
        t = self._knots_t[i] + dt
        t = np.where(s > self.length_m * (1 + _TOL) + _TOL, math.inf, t)
        return t if t.ndim else float(t)

    def _segment_at_time(self, t: np.ndarray) -> np.ndarray:
        i = np.searchsorted(self._knots_t, t, side="right") - 1
        return np.clip(i, 0, max(0, len(self.accel_mps2) - 1))

    def at_time(self, t_s):
        """Position and speed at times ``t_s`` (s): returns ``(s(t) in m, v(t) in m/s)``.

        After the end of a profile that stops, the vehicle stands at its end.

        Raises
        ------
        ValueError
            If ``t_s`` holds NaN, a negative time, or a time after the end of a profile
            that does not stop.
        """
        t = _sample_points(t_s, "t_s")
        if (t < -_TOL).any():
            raise ValueError(f"time must be >= 0, got {float(t.min())} s")
        T = self.total_time_s
        if (t > T * (1 + 1e-7) + 1e-9).any() and self.v_final_mps > 0:
            raise ValueError(f"time {float(t.max())} s is after the end of the profile ({T} s)")
        tc = np.clip(t, 0.0, T)
        i = self._segment_at_time(tc)
        tau = tc - self._knots_t[i]
        v_i, a_i = self.knots_v_mps[i], self._accel[i]
        v = np.maximum(0.0, v_i + a_i * tau)
        s_end = self.knots_s_m[np.minimum(i + 1, len(self.knots_s_m) - 1)]
        s = np.minimum(self.knots_s_m[i] + v_i * tau + 0.5 * a_i * tau ** 2, s_end)
        return (s if s.ndim else float(s)), (v if v.ndim else float(v))

    def __repr__(self) -> str:
        shape = " (triangular)" if self.params.get("triangular") else ""
        return (f"VelocityProfile({self.kind}{shape}, {self.length_m:.2f} m in "
                f"{self.total_time_s:.2f} s, v {self.v0_mps:.2f} -> {self.v_final_mps:.2f} m/s, "
                f"peak {self.v_peak_mps:.2f} m/s)")


def _from_phases(kind, v0, phases, params) -> VelocityProfile:
    """Chain phases ``(distance m, acceleration m/s^2, end speed m/s)``; drop empty ones.

    The end speed of each phase is given exactly (it is what the phase was built to
    reach), so rounding in the distances cannot leave a "stop" at 1e-5 m/s.
    """
    s, v, a = [0.0], [v0], []
    for ds, acc, v_end in phases:
        if ds <= 0:
            continue
        s.append(s[-1] + ds)
        v.append(v_end)
        a.append(acc)
    if not a:  # every phase was empty (cannot happen for a valid request): one cruise
        raise ValueError(f"{kind} profile would have zero length")
    return VelocityProfile(kind, np.array(s), np.array(v), np.array(a), params)


def standstill_profile() -> VelocityProfile:
    """The vehicle stays where it is: no segments, length 0, speed 0 everywhere.

    Examples
    --------
    >>> p = standstill_profile()
    >>> p.length_m, p.total_time_s, float(p.speed(5.0))
    (0.0, 0.0, 0.0)
    """
    return VelocityProfile(CONSTANT, np.zeros(1), np.zeros(1), np.zeros(0),
                           {"v0_mps": 0.0, "length_m": 0.0, "standing": True})


def constant_profile(v0_mps, length_m) -> VelocityProfile:
    """Constant speed ``v0`` over ``length_m``: ``T = length / v0``.

    Parameters
    ----------
    v0_mps : float
        The speed (m/s), > 0 (at 0 the vehicle would never arrive: use a ramp).
    length_m : float
        Distance (m), > 0.

    Returns
    -------
    VelocityProfile

    Raises
    ------
    ValueError
        If ``v0_mps <= 0`` or ``length_m <= 0`` or either is not finite.

    Examples
    --------
    >>> p = constant_profile(5.0, 20.0)
    >>> p.total_time_s, float(p.speed(7.0))
    (4.0, 5.0)
    """
    length = _number("length_m", length_m, positive=True)
    v0 = _number("v0_mps", v0_mps, nonnegative=True)
    if v0 == 0:
        raise ValueError("constant profile needs v0_mps > 0: at 0 m/s the time would be "
                         "infinite (use a linear ramp to start moving)")
    return _from_phases(CONSTANT, v0, [(length, 0.0, v0)], {"v0_mps": v0, "length_m": length})


def linear_profile(v0_mps, v_final_mps, length_m) -> VelocityProfile:
    """Constant acceleration from ``v0`` to ``v_f`` over the whole distance.

    ``a = (v_f^2 - v0^2) / (2 length)`` and ``T = 2 length / (v0 + v_f)``. The profile
    does not know the vehicle's bounds; :func:`check_profile` compares ``a`` with them.

    Parameters
    ----------
    v0_mps, v_final_mps : float
        Initial and final speed (m/s), >= 0, not both 0.
    length_m : float
        Distance (m), > 0.

    Returns
    -------
    VelocityProfile

    Raises
    ------
    ValueError
        On a negative or non-finite input, or when both speeds are 0.

    Examples
    --------
    >>> p = linear_profile(10.0, 0.0, 25.0)     # brake from 10 m/s to rest in 25 m
    >>> float(p.accel_mps2[0]), p.total_time_s
    (-2.0, 5.0)
    """
    length = _number("length_m", length_m, positive=True)
    v0 = _number("v0_mps", v0_mps, nonnegative=True)
    vf = _number("v_final_mps", v_final_mps, nonnegative=True)
    if v0 == 0 and vf == 0:
        raise ValueError("linear profile from 0 m/s to 0 m/s never moves")
    a = (vf ** 2 - v0 ** 2) / (2.0 * length)
    return _from_phases(LINEAR, v0, [(length, a, vf)],
                        {"v0_mps": v0, "v_final_mps": vf, "length_m": length, "a_mps2": a})


def linear_ramp_profile(v0_mps, v_target_mps, a_mps2, length_m) -> VelocityProfile:
    """Ramp at ``|a|`` from ``v0`` toward ``v_t``, then hold ``v_t``.

    The ramp needs ``s_ramp = |v_t^2 - v0^2| / (2 |a|)``. If ``length < s_ramp`` it is cut
    short and ends at ``v_f = sqrt(v0^2 +- 2 |a| length)``. A ramp down to ``v_t = 0``
    ends where the vehicle stops (the profile is then shorter than ``length_m``).

    Parameters
    ----------
    v0_mps : float
        Initial speed (m/s), >= 0.
    v_target_mps : float
        Target speed (m/s), >= 0; not both 0.
    a_mps2 : float
        Magnitude of the ramp's acceleration (m/s^2), > 0; its sign follows
        ``v_t - v0``.
    length_m : float
        Distance (m), > 0.

    Returns
    -------
    VelocityProfile

    Raises
    ------
    ValueError
        On a negative or non-finite input, ``a_mps2 <= 0``, or both speeds 0.

    Examples
    --------
    >>> p = linear_ramp_profile(0.0, 10.0, 2.0, 100.0)   # 25 m of ramp, then 75 m cruise
    >>> p.knots_s_m.tolist(), p.total_time_s
    ([0.0, 25.0, 100.0], 12.5)
    >>> round(linear_ramp_profile(0.0, 10.0, 2.0, 16.0).v_final_mps, 6)  # cut short
    8.0
    """
    length = _number("length_m", length_m, positive=True)
    v0 = _number("v0_mps", v0_mps, nonnegative=True)
    vt = _number("v_target_mps", v_target_mps, nonnegative=True)
    a = abs(_number("a_mps2", a_mps2, positive=True))
    if v0 == 0 and vt == 0:
        raise ValueError("linear ramp from 0 m/s to 0 m/s never moves")
    sign = 1.0 if vt >= v0 else -1.0
    s_ramp = abs(vt ** 2 - v0 ** 2) / (2.0 * a)
    params = {"v0_mps": v0, "v_target_mps": vt, "a_mps2": a, "length_m": length,
              "s_ramp_m": s_ramp, "truncated": s_ramp > length}
    if vt == 0 and s_ramp <= length:  # stops before the end: the profile ends at the stop
        return _from_phases(LINEAR_RAMP, v0, [(s_ramp, -a, 0.0)], params)
    if s_ramp > length:  # cut short
        v_end = math.sqrt(max(0.0, v0 ** 2 + sign * 2.0 * a * length))
        return _from_phases(LINEAR_RAMP, v0, [(length, sign * a, v_end)], params)
    return _from_phases(LINEAR_RAMP, v0, [(s_ramp, sign * a, vt), (length - s_ramp, 0.0, vt)],
                        params)


def trapezoid_peak_speed(v0_mps, v_final_mps, length_m, a_acc_mps2, a_dec_mps2) -> float:
    """Peak of the triangular profile: accelerate at ``a_acc``, then brake at ``a_dec``.

    The two ramps ``v^2 = v0^2 + 2 a_acc s`` and ``v^2 = v_f^2 + 2 a_dec (L - s)`` meet
    where ``v_p^2 = (2 a_acc a_dec L + a_dec v0^2 + a_acc v_f^2) / (a_acc + a_dec)``
    (both accelerations as magnitudes).

    Examples
    --------
    >>> round(trapezoid_peak_speed(0.0, 0.0, 20.0, 2.0, 2.0), 4)   # sqrt(40)
    6.3246
    """
    v0, vf, L = float(v0_mps), float(v_final_mps), float(length_m)
    a1, a2 = float(a_acc_mps2), float(a_dec_mps2)
    return math.sqrt((2.0 * a1 * a2 * L + a2 * v0 ** 2 + a1 * vf ** 2) / (a1 + a2))


def trapezoidal_profile(v0_mps, v_cruise_mps, v_final_mps, length_m,
                        a_acc_mps2, a_dec_mps2) -> VelocityProfile:
    """Ramp ``v0 -> v_t``, cruise at ``v_t``, ramp ``v_t -> v_f`` ending exactly at ``length``.

    Speeding up uses ``a_acc``, slowing down ``a_dec`` (magnitudes). With
    ``v0 <= v_t`` the ramps need ``d_up = (v_t^2 - v0^2) / (2 a_acc)`` and
    ``d_down = (v_t^2 - v_f^2) / (2 a_dec)``; when ``d_up + d_down > length`` there is no
    room to reach ``v_t`` and the profile is **triangular**, peaking at
    :func:`trapezoid_peak_speed`. With ``v0 > v_t`` (start above cruise) it brakes to
    ``v_t`` first, cruises, and brakes to ``v_f``.

    Parameters
    ----------
    v0_mps : float
        Initial speed (m/s), >= 0.
    v_cruise_mps : float
        Cruise speed ``v_t`` (m/s), > 0.
    v_final_mps : float
        Final speed (m/s), ``0 <= v_f <= v_t``.
    length_m : float
        Distance (m), > 0.
    a_acc_mps2, a_dec_mps2 : float
        Acceleration and braking bounds (m/s^2), > 0.

    Returns
    -------
    VelocityProfile
        ``params`` holds ``"triangular"`` (bool) and ``"v_peak_mps"``.

    Raises
    ------
    ValueError
        On a negative or non-finite input, a bound <= 0, ``v_f > v_t`` (an inconsistent
        request), or when ``v_f`` cannot be reached within ``length`` under the bounds
        (the message gives the acceleration it would need).

    Examples
    --------
    >>> p = trapezoidal_profile(0.0, 20.0, 0.0, 20.0, 2.0, 2.0)  # spec test: no room
    >>> p.params["triangular"], round(p.v_peak_mps, 4)
    (True, 6.3246)
    >>> p = trapezoidal_profile(0.0, 10.0, 0.0, 100.0, 2.0, 2.0)
    >>> p.knots_s_m.tolist(), p.params["triangular"]
    ([0.0, 25.0, 75.0, 100.0], False)
    """
    L = _number("length_m", length_m, positive=True)
    v0 = _number("v0_mps", v0_mps, nonnegative=True)
    vt = _number("v_cruise_mps", v_cruise_mps, positive=True)
    vf = _number("v_final_mps", v_final_mps, nonnegative=True)
    a1 = _number("a_acc_mps2", a_acc_mps2, positive=True)
    a2 = _number("a_dec_mps2", a_dec_mps2, positive=True)
    if vf > vt:
        raise ValueError(f"inconsistent request: v_final_mps {vf!r} > v_cruise_mps {vt!r}")
    if vf ** 2 > v0 ** 2 + 2.0 * a1 * L * (1 + _TOL):
        need = (vf ** 2 - v0 ** 2) / (2.0 * L)
        raise ValueError(f"cannot reach v_final {vf:g} m/s from {v0:g} m/s within {L:g} m: "
                         f"needs {need:.3f} m/s^2 > a_acc_mps2 {a1:g}")
    if v0 ** 2 - vf ** 2 > 2.0 * a2 * L * (1 + _TOL):
        need = (v0 ** 2 - vf ** 2) / (2.0 * L)
        raise ValueError(f"cannot brake from {v0:g} m/s to {vf:g} m/s within {L:g} m: "
                         f"needs {need:.3f} m/s^2 > a_dec_mps2 {a2:g}")
    params = {"v0_mps": v0, "v_cruise_mps": vt, "v_final_mps": vf, "length_m": L,
              "a_acc_mps2": a1, "a_dec_mps2": a2, "triangular": False, "v_peak_mps": max(v0, vt)}
    d_down = (vt ** 2 - vf ** 2) / (2.0 * a2)
    if v0 > vt:  # start above cruise: brake to v_t, cruise, brake to v_f (room checked)
        d_first = (v0 ** 2 - vt ** 2) / (2.0 * a2)
        cruise = max(0.0, L - d_first - d_down)
        return _from_phases(TRAPEZOIDAL, v0, [(d_first, -a2, vt), (cruise, 0.0, vt),
                                              (L - d_first - cruise, -a2, vf)], params)
    d_up = (vt ** 2 - v0 ** 2) / (2.0 * a1)
    if d_up + d_down <= L:
        return _from_phases(TRAPEZOIDAL, v0, [(d_up, a1, vt), (L - d_up - d_down, 0.0, vt),
                                              (d_down, -a2, vf)], params)
    vp = trapezoid_peak_speed(v0, vf, L, a1, a2)
    d_up = min(L, max(0.0, (vp ** 2 - v0 ** 2) / (2.0 * a1)))
    params.update(triangular=True, v_peak_mps=vp)
    return _from_phases(TRAPEZOIDAL, v0, [(d_up, a1, vp), (L - d_up, -a2, vf)], params)


# --------------------------------------------------------------------------- limits
@dataclass(frozen=True)
class SpeedLimits:
    """The vehicle's and the road's bounds (defaults: spec section 3, [edu]).

    Attributes
    ----------
    v_max_mps : float
        Road speed limit / behavioural cap (m/s); 10 m/s ~ 22 mph.
    a_lat_max_mps2 : float
        Lateral acceleration bound (m/s^2): ``v^2 |kappa| <= a_lat_max``.
    a_acc_mps2 : float
        Acceleration bound (m/s^2).
    a_brake_mps2 : float
        Comfortable braking bound (m/s^2), used for every planned slow-down.
    a_emergency_mps2 : float
        Emergency braking (m/s^2), used only when no comfortable profile is safe.
    """

    v_max_mps: float = 10.0
    a_lat_max_mps2: float = 2.0
    a_acc_mps2: float = 1.5
    a_brake_mps2: float = 2.5
    a_emergency_mps2: float = 6.0

    def __post_init__(self):
        for name in ("v_max_mps", "a_lat_max_mps2", "a_acc_mps2", "a_brake_mps2",
                     "a_emergency_mps2"):
            _number(f"SpeedLimits.{name}", getattr(self, name), positive=True)
        if self.a_emergency_mps2 < self.a_brake_mps2:
            raise ValueError(f"a_emergency_mps2 {self.a_emergency_mps2!r} must be >= "
                             f"a_brake_mps2 {self.a_brake_mps2!r}")


@dataclass(frozen=True)
class StopLine:
    """A point where the vehicle must be at ``v_stop_mps`` (usually stopped).

    Attributes
    ----------
    s_m : float
        Arc length (m) of the stop line along the trajectory, > 0; it may lie beyond the
        trajectory's end (the vehicle must then arrive slow enough to stop in time).
    v_stop_mps : float
        Speed (m/s) required at the line, >= 0.
    """

    s_m: float
    v_stop_mps: float = 0.0

    def __post_init__(self):
        _number("StopLine.s_m", self.s_m, positive=True)
        _number("StopLine.v_stop_mps", self.v_stop_mps, nonnegative=True)


@dataclass(frozen=True)
class LeadVehicle:
    """A vehicle ahead in the lane, for distance keeping (spec section 7.2, [edu]).

    The follow speed is ``v_follow = clip(v_lead + k_gap (gap - gap_des), 0, v_max)`` with
    the desired gap ``gap_des = max(d_min, time_gap * v_lead)``. The default time gap
    5.1 m / 4.47 m/s = 1.14 s is "one vehicle length per 10 mph" as a time gap.

    Attributes
    ----------
    gap_m : float
        Bumper-to-bumper distance (m) to the lead vehicle now, >= 0.
    speed_mps : float
        Its speed (m/s), >= 0.
    time_gap_s : float
        Desired time gap (s), >= 0.
    d_min_m : float
        Desired gap at standstill (m), >= 0.
    k_gap_1ps : float
        Gain (1/s) turning a gap error into a speed correction, >= 0.
    """

    gap_m: float
    speed_mps: float
    time_gap_s: float = 5.1 / 4.47
    d_min_m: float = 6.0
    k_gap_1ps: float = 0.3

    def __post_init__(self):
        _number("LeadVehicle.gap_m", self.gap_m, nonnegative=True)
        _number("LeadVehicle.speed_mps", self.speed_mps, nonnegative=True)
        _number("LeadVehicle.time_gap_s", self.time_gap_s, nonnegative=True)
        _number("LeadVehicle.d_min_m", self.d_min_m, nonnegative=True)
        _number("LeadVehicle.k_gap_1ps", self.k_gap_1ps, nonnegative=True)

    @property
    def desired_gap_m(self) -> float:
        """``gap_des = max(d_min, time_gap * v_lead)`` (m)."""
        return max(self.d_min_m, self.time_gap_s * self.speed_mps)

    def follow_speed(self, v_max_mps: float) -> float:
        """``v_follow`` (m/s): the lead's speed corrected toward the desired gap.

        Examples
        --------
        >>> lead = LeadVehicle(gap_m=20.0, speed_mps=8.0, time_gap_s=2.0, d_min_m=6.0)
        >>> lead.desired_gap_m, lead.follow_speed(15.0)
        (16.0, 9.2)
        """
        v = self.speed_mps + self.k_gap_1ps * (self.gap_m - self.desired_gap_m)
        return float(min(max(v, 0.0), v_max_mps))


def lateral_speed_cap(kappa_1pm, a_lat_max_mps2) -> np.ndarray:
    """``sqrt(a_lat_max / |kappa|)`` (m/s), ``inf`` where the path is straight.

    Examples
    --------
    >>> round(float(lateral_speed_cap(0.05, 2.0)), 4)   # spec test: 6.32 m/s
    6.3246
    """
    k = np.abs(np.asarray(kappa_1pm, dtype=float))
    with np.errstate(divide="ignore", over="ignore"):  # tiny kappa: no cap
        return np.where(k > 0, np.sqrt(a_lat_max_mps2 / np.where(k > 0, k, 1.0)), math.inf)


def stop_speed_cap(s_m, stop: StopLine, a_brake_mps2) -> np.ndarray:
    """``sqrt(v_stop^2 + 2 a_brake max(0, s_stop - s))`` (m/s): slow enough to stop in time.

    Examples
    --------
    >>> stop_speed_cap([0.0, 12.5, 25.0, 30.0], StopLine(25.0), 2.0).tolist()
    [10.0, 7.0710678118654755, 0.0, 0.0]
    """
    s = np.asarray(s_m, dtype=float)
    return np.sqrt(stop.v_stop_mps ** 2 + 2.0 * a_brake_mps2 * np.maximum(0.0, stop.s_m - s))


def lead_speed_cap(s_m, lead: LeadVehicle, v0_mps, v_max_mps, a_brake_mps2) -> np.ndarray:
    """Distance keeping: ``v <= v_follow``, reached by braking at ``a_brake`` when faster.

    The cap is ``max(v_follow, sqrt(v0^2 - 2 a_brake s))``: a vehicle already faster than
    ``v_follow`` must brake to it at once, one that is slower may not pass it. (The lead
    moves; this is one planning cycle's cap, recomputed at every replan.)

    Examples
    --------
    >>> lead = LeadVehicle(gap_m=20.0, speed_mps=8.0, time_gap_s=2.0, d_min_m=6.0)
    >>> lead_speed_cap([0.0, 10.0], lead, v0_mps=5.0, v_max_mps=15.0, a_brake_mps2=2.0).tolist()
    [9.2, 9.2]
    """
    s = np.asarray(s_m, dtype=float)
    v_follow = lead.follow_speed(v_max_mps)
    braking = np.sqrt(np.maximum(0.0, v0_mps ** 2 - 2.0 * a_brake_mps2 * s))
    return np.maximum(v_follow, braking)


@dataclass(frozen=True, eq=False)
class SpeedEnvelope:
    """The caps on speed at each sample of a trajectory, and their pointwise minimum.

    Attributes
    ----------
    s_m : ndarray
        Sample arc lengths (m), strictly increasing from 0.
    kappa_1pm : ndarray
        Curvature (1/m) at each sample.
    caps_mps : dict of str -> ndarray
        One cap per active limit (``"speed limit"``, ``"lateral acceleration"``,
        ``"stop line"``, ``"lead vehicle"``), m/s, ``inf`` where a limit does not bind.
    v_max_mps : ndarray
        Pointwise minimum of the caps (m/s).
    binding : ndarray of str
        Name of the lowest cap at each sample.
    stop_line : StopLine or None
    lead : LeadVehicle or None
    limits : SpeedLimits
    a_brake_mps2 : float
        The braking bound the stop-line and lead caps were built with.
    """

    s_m: np.ndarray
    kappa_1pm: np.ndarray
    caps_mps: dict
    v_max_mps: np.ndarray
    binding: np.ndarray
    stop_line: StopLine | None
    lead: LeadVehicle | None
    limits: SpeedLimits
    a_brake_mps2: float

    def describe(self, k: int) -> str:
        """Say which limit caps the speed at sample ``k``, e.g. ``"stop line at 40.0 m"``."""
        name = str(self.binding[k])
        if name == LATERAL:
            return f"lateral acceleration at s = {self.s_m[k]:.1f} m"
        if name == STOP_LINE:
            return f"stop line at {self.stop_line.s_m:.1f} m"
        if name == LEAD:
            return (f"lead vehicle (gap {self.lead.gap_m:.1f} m, "
                    f"{self.lead.speed_mps:.1f} m/s)")
        return f"speed limit ({self.limits.v_max_mps:.1f} m/s)"


def check_trajectory(s_m, kappa_1pm):
    """Validate a trajectory given as arrays; return them as float arrays.

    Raises
    ------
    ValueError
        If the arrays are not 1-D of the same length >= 2, hold NaN or inf, or ``s_m``
        does not start at 0 and increase strictly (a zero-length trajectory included).
    """
    s = np.asarray(s_m, dtype=float)
    k = np.asarray(kappa_1pm, dtype=float)
    if s.ndim != 1 or k.ndim != 1 or s.shape != k.shape:
        raise ValueError(f"s_m and kappa_1pm must be 1-D arrays of one length, got shapes "
                         f"{s.shape} and {k.shape}")
    if len(s) < 2:
        raise ValueError(f"a trajectory needs at least 2 samples, got {len(s)}")
    for name, arr in (("s_m", s), ("kappa_1pm", k)):
        bad = ~np.isfinite(arr)
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(f"{name}[{i}] is {float(arr[i])}; every sample must be finite")
    if s[0] != 0:
        raise ValueError(f"s_m must start at 0 (arc length from the vehicle), got {float(s[0])}")
    steps = np.diff(s)
    if (steps <= 0).any():
        i = int(np.flatnonzero(steps <= 0)[0])
        what = "zero-length trajectory" if s[-1] <= 0 else "s_m must increase strictly"
        raise ValueError(f"{what}: s_m[{i + 1}] = {float(s[i + 1])} <= s_m[{i}] = {float(s[i])}")
    return s, k


def speed_envelope(s_m, kappa_1pm, v0_mps, limits: SpeedLimits = SpeedLimits(),
                   stop_line: StopLine | None = None, lead: LeadVehicle | None = None,
                   a_brake_mps2: float | None = None) -> SpeedEnvelope:
    """The speed envelope along a trajectory: every cap, and their minimum.

    Parameters
    ----------
    s_m, kappa_1pm : array_like
        Arc length (m, from 0, strictly increasing) and curvature (1/m) samples.
    v0_mps : float
        Current speed (m/s), >= 0 (the lead-vehicle cap brakes from it).
    limits : SpeedLimits
    stop_line : StopLine, optional
    lead : LeadVehicle, optional
    a_brake_mps2 : float, optional
        Braking bound for the stop-line and lead caps; ``limits.a_brake_mps2`` by default.

    Returns
    -------
    SpeedEnvelope

    Raises
    ------
    ValueError, TypeError
        On a malformed trajectory (see :func:`check_trajectory`) or bad numbers.

    Examples
    --------
    >>> env = speed_envelope([0.0, 10.0, 20.0], [0.0, 0.05, 0.0], 5.0)
    >>> env.v_max_mps.round(3).tolist(), env.describe(1)
    ([10.0, 6.325, 10.0], 'lateral acceleration at s = 10.0 m')
    """
    s, k = check_trajectory(s_m, kappa_1pm)
    v0 = _number("v0_mps", v0_mps, nonnegative=True)
    if not isinstance(limits, SpeedLimits):
        raise TypeError(f"limits must be a SpeedLimits, got {type(limits).__name__}")
    if stop_line is not None and not isinstance(stop_line, StopLine):
        raise TypeError(f"stop_line must be a StopLine or None, got {type(stop_line).__name__}")
    if lead is not None and not isinstance(lead, LeadVehicle):
        raise TypeError(f"lead must be a LeadVehicle or None, got {type(lead).__name__}")
    a_brake = limits.a_brake_mps2 if a_brake_mps2 is None else \
        _number("a_brake_mps2", a_brake_mps2, positive=True)
    # a vehicle already above the speed limit brakes down to it at a_brake (it cannot
    # obey a lower limit instantly); the lead-vehicle cap does the same
    caps = {SPEED_LIMIT: np.maximum(limits.v_max_mps,
                                    np.sqrt(np.maximum(0.0, v0 ** 2 - 2.0 * a_brake * s))),
            LATERAL: lateral_speed_cap(k, limits.a_lat_max_mps2)}
    if stop_line is not None:
        caps[STOP_LINE] = stop_speed_cap(s, stop_line, a_brake)
    if lead is not None:
        caps[LEAD] = lead_speed_cap(s, lead, v0, limits.v_max_mps, a_brake)
    names = list(caps)
    stack = np.vstack([caps[n] for n in names])
    # on ties the earlier name wins: speed limit, then curvature, stop line, lead
    binding = np.array(names, dtype=object)[np.argmin(stack, axis=0)]
    return SpeedEnvelope(s, k, caps, stack.min(axis=0), binding, stop_line, lead, limits,
                         a_brake)


def time_optimal_speed(envelope: SpeedEnvelope, v0_mps, a_acc_mps2=None,
                       a_brake_mps2=None) -> np.ndarray:
    """The fastest speeds any profile can have at the samples: backward and forward passes.

    Backward: ``v_k <= sqrt(v_{k+1}^2 + 2 a_brake ds)`` (be able to slow down for what
    comes); forward from ``v0``: ``v_k <= sqrt(v_{k-1}^2 + 2 a_acc ds)``. Every profile
    that respects the envelope at the samples and the bounds is pointwise below this
    curve, so its travel time is a lower bound for any candidate. Needs
    ``v0 <= `` the backward-pass speed at 0, else no comfortable profile exists.

    Examples
    --------
    >>> env = speed_envelope([0.0, 25.0, 50.0], [0.0, 0.0, 0.0], 0.0,
    ...                      SpeedLimits(v_max_mps=20.0, a_acc_mps2=2.0, a_brake_mps2=2.0),
    ...                      stop_line=StopLine(50.0))
    >>> time_optimal_speed(env, 0.0).tolist()
    [0.0, 10.0, 0.0]
    """
    lim = envelope.limits
    a_acc = lim.a_acc_mps2 if a_acc_mps2 is None else a_acc_mps2
    a_brake = envelope.a_brake_mps2 if a_brake_mps2 is None else a_brake_mps2
    v = envelope.v_max_mps.copy()
    ds = np.diff(envelope.s_m)
    for i in range(len(v) - 2, -1, -1):
        v[i] = min(v[i], math.sqrt(v[i + 1] ** 2 + 2.0 * a_brake * ds[i]))
    v[0] = min(v[0], float(v0_mps))
    for i in range(1, len(v)):
        v[i] = min(v[i], math.sqrt(v[i - 1] ** 2 + 2.0 * a_acc * ds[i - 1]))
    return v


# --------------------------------------------------------------------------- choosing
def check_profile(profile: VelocityProfile, envelope: SpeedEnvelope, a_acc_mps2=None,
                  a_brake_mps2=None) -> list:
    """Ways ``profile`` breaks the envelope or the bounds (empty list: it is safe).

    The profile is compared with every cap at every sample ``s_k <= profile length`` (a
    profile that stops early stands still after its end), and its accelerations with
    ``a_acc`` and ``a_brake`` (default: the envelope's bounds).

    Examples
    --------
    >>> env = speed_envelope([0.0, 10.0, 20.0], [0.0, 0.05, 0.0], 5.0)
    >>> check_profile(constant_profile(8.0, 20.0), env)
    ['8.00 m/s exceeds lateral acceleration at s = 10.0 m (6.32 m/s)']
    """
    a_acc = envelope.limits.a_acc_mps2 if a_acc_mps2 is None else a_acc_mps2
    a_brake = envelope.a_brake_mps2 if a_brake_mps2 is None else a_brake_mps2
    problems = []
    if profile.max_accel_mps2 > a_acc * (1 + _TOL) + _TOL:
        problems.append(f"accelerates at {profile.max_accel_mps2:.2f} m/s^2 > "
                        f"a_acc {a_acc:.2f} m/s^2")
    if profile.max_decel_mps2 > a_brake * (1 + _TOL) + _TOL:
        problems.append(f"brakes at {profile.max_decel_mps2:.2f} m/s^2 > "
                        f"a_brake {a_brake:.2f} m/s^2")
    horizon = planning_horizon_m(envelope)
    if profile.v_final_mps > 0 and profile.length_m < horizon * (1 - _TOL):
        problems.append(f"ends at {profile.length_m:.2f} m, before the horizon "
                        f"{horizon:.2f} m, still moving")
        return problems
    # a profile that stops stands still afterwards: check it everywhere; else up to its end
    k = np.ones(len(envelope.s_m), dtype=bool) if profile.v_final_mps == 0 else \
        envelope.s_m <= profile.length_m * (1 + _TOL) + _TOL
    v = profile.speed(envelope.s_m[k])
    over = v > envelope.v_max_mps[k] * (1 + _TOL) + _TOL
    if over.any():
        i = int(np.flatnonzero(over)[0])
        j = int(np.flatnonzero(k)[i])
        problems.append(f"{v[i]:.2f} m/s exceeds {envelope.describe(j)} "
                        f"({envelope.v_max_mps[j]:.2f} m/s)")
    return problems


def planning_horizon_m(envelope: SpeedEnvelope) -> float:
    """Where profiles end: the stop line if it lies on the trajectory, else its end (m)."""
    s_f = float(envelope.s_m[-1])
    if envelope.stop_line is not None and envelope.stop_line.s_m <= s_f:
        return float(envelope.stop_line.s_m)
    return s_f


def candidate_profiles(envelope: SpeedEnvelope, v0_mps, a_acc_mps2=None,
                       a_brake_mps2=None) -> list:
    """Profiles of the four types that :func:`choose_profile` picks from.

    The cruise speeds tried are ``v0`` and every distinct value of the envelope over the
    horizon: the fastest safe cruise speed of a ramp or trapezoid is always one of them
    (it is the cap of the first sample the profile would cross), so nothing finer is
    needed. With a stop line on the trajectory every candidate ends there at ``v_stop``
    (linear, trapezoidal); otherwise: constant ``v0``, linear ``v0 -> v``, linear ramps
    ``v0 -> v``, and trapezoids that slow down to the envelope's value at the end (for a
    curve or a stop line just past the horizon). Requests the bounds make impossible are
    left out.

    Returns
    -------
    list of VelocityProfile
    """
    lim = envelope.limits
    a_acc = lim.a_acc_mps2 if a_acc_mps2 is None else a_acc_mps2
    a_brake = envelope.a_brake_mps2 if a_brake_mps2 is None else a_brake_mps2
    v0 = float(v0_mps)
    L = planning_horizon_m(envelope)
    inside = envelope.s_m <= L * (1 + _TOL)
    speeds = np.unique(np.concatenate([envelope.v_max_mps[inside], [v0]]))
    speeds = speeds[np.isfinite(speeds)]
    out = []

    def add(build, *args):
        try:
            out.append(build(*args))
        except ValueError:  # impossible under the bounds, or never moves: not a candidate
            pass

    stop = envelope.stop_line
    if stop is not None and stop.s_m <= envelope.s_m[-1]:
        add(linear_profile, v0, stop.v_stop_mps, L)
        for vt in speeds[(speeds > 0) & (speeds >= stop.v_stop_mps)]:
            add(trapezoidal_profile, v0, vt, stop.v_stop_mps, L, a_acc, a_brake)
        return out
    if v0 > 0:
        add(constant_profile, v0, L)
    for v in speeds:
        add(linear_profile, v0, v, L)
        add(linear_ramp_profile, v0, v, a_acc if v >= v0 else a_brake, L)
    # slowing down toward the end (a curve or a stop line just past the horizon)
    v_end = float(envelope.v_max_mps[-1])
    for vt in speeds[(speeds > 0) & (speeds >= v_end)]:
        add(trapezoidal_profile, v0, vt, v_end, L, a_acc, a_brake)
    return out


@dataclass(frozen=True, eq=False)
class ProfileChoice:
    """The outcome of :func:`choose_profile`.

    Attributes
    ----------
    profile : VelocityProfile
        The fastest safe profile (or, when ``feasible`` is False, the best fallback).
    feasible : bool
        True when ``profile`` keeps every cap and the *comfortable* bounds.
    bound_by : str
        The limit that caps the profile, e.g. ``"lateral acceleration at s = 23.4 m"``,
        ``"stop line at 40.0 m"``, ``"lead vehicle (...)"``, ``"speed limit (10.0 m/s)"``,
        or ``"acceleration bound (1.5 m/s^2)"`` when it never reaches any cap.
    reason : str
        Why the choice is infeasible (empty when feasible).
    envelope : SpeedEnvelope
    candidates : list of VelocityProfile
        Every candidate considered (with the comfortable braking bound).
    safe : list of bool
        Whether each candidate passed :func:`check_profile`.
    """

    profile: VelocityProfile
    feasible: bool
    bound_by: str
    reason: str
    envelope: SpeedEnvelope
    candidates: list
    safe: list

    def __repr__(self) -> str:
        flag = "" if self.feasible else f", INFEASIBLE: {self.reason}"
        return f"ProfileChoice({self.profile!r}, bound by {self.bound_by}{flag})"


def profile_rank(profile: VelocityProfile):
    """Sort key, smaller is better: go furthest, then take the least time, then simplest."""
    return (-profile.length_m, round(profile.total_time_s, 9), PROFILE_TYPES.index(profile.kind))


def _binding_limit(profile: VelocityProfile, envelope: SpeedEnvelope, a_acc: float) -> str:
    """Name the cap the profile touches; prefer one touched while cruising."""
    k = np.flatnonzero(envelope.s_m <= profile.length_m * (1 + _TOL) + _TOL)
    v = profile.speed(envelope.s_m[k])
    touch = k[v >= envelope.v_max_mps[k] * (1 - 1e-7) - 1e-9]
    moving = touch[envelope.v_max_mps[touch] > 0]  # standing at a stop says little
    touch = moving if len(moving) else touch
    if len(touch) == 0:
        return f"acceleration bound ({a_acc:.1f} m/s^2)"
    seg = profile._segment(envelope.s_m[touch])
    cruising = touch[profile.accel_mps2[seg] == 0]
    return envelope.describe(int(cruising[0] if len(cruising) else touch[0]))


def choose_profile(s_m, kappa_1pm, v0_mps, limits: SpeedLimits = SpeedLimits(),
                   stop_line: StopLine | None = None,
                   lead: LeadVehicle | None = None) -> ProfileChoice:
    """The fastest safe velocity profile along a trajectory, and the limit that bounds it.

    Builds the speed envelope (:func:`speed_envelope`), the candidates
    (:func:`candidate_profiles`), keeps those that pass :func:`check_profile` and returns
    the best by :func:`profile_rank` (furthest, then fastest, then simplest type). If no
    candidate is safe with comfortable braking, the search is repeated with emergency
    braking, and the result is flagged infeasible; if even that fails, the vehicle
    brakes at the emergency rate (the profile may then run past the stop line).

    Parameters
    ----------
    s_m, kappa_1pm : array_like
        The trajectory: arc length (m, from 0, strictly increasing) and curvature (1/m).
    v0_mps : float
        Current speed (m/s), >= 0.
    limits : SpeedLimits
    stop_line : StopLine, optional
    lead : LeadVehicle, optional

    Returns
    -------
    ProfileChoice

    Raises
    ------
    ValueError, TypeError
        On a malformed trajectory, NaN, a negative speed or distance, a bound <= 0.

    Examples
    --------
    >>> s = np.linspace(0.0, 60.0, 121)
    >>> kappa = np.where((s > 20) & (s < 30), 0.05, 0.0)     # a curve of radius 20 m
    >>> c = choose_profile(s, kappa, 5.0, SpeedLimits(v_max_mps=10.0))
    >>> c.profile.kind, round(c.profile.v_peak_mps, 3), c.bound_by
    ('linear_ramp', 6.325, 'lateral acceleration at s = 20.5 m')
    >>> c = choose_profile(s, np.zeros_like(s), 10.0, SpeedLimits(a_brake_mps2=2.0),
    ...                    stop_line=StopLine(20.0))
    >>> c.feasible, c.reason.split(": ")[0]
    (False, 'stopping from 10.0 m/s within 20.0 m needs 2.50 m/s^2 > a_brake 2.0 m/s^2')
    """
    envelope = speed_envelope(s_m, kappa_1pm, v0_mps, limits, stop_line, lead)
    v0 = float(v0_mps)
    candidates = candidate_profiles(envelope, v0)
    safe = [not check_profile(p, envelope) for p in candidates]
    good = [p for p, ok in zip(candidates, safe) if ok]
    if good:
        best = min(good, key=profile_rank)
        return ProfileChoice(best, True, _binding_limit(best, envelope, limits.a_acc_mps2), "",
                             envelope, candidates, safe)

    if v0 == 0:  # standing and nothing may move (a lead vehicle stopped too close): wait
        return ProfileChoice(standstill_profile(), True, envelope.describe(0), "", envelope,
                             candidates, safe)
    # nothing comfortable: brake as gently as the limits allow, up to the emergency bound
    reason = _why_infeasible(envelope, v0)
    a_need = _needed_braking(envelope, v0)
    if a_need <= limits.a_emergency_mps2:
        a_em = min(limits.a_emergency_mps2, max(a_need, limits.a_brake_mps2) * (1 + 1e-9))
        env_em = speed_envelope(s_m, kappa_1pm, v0, limits, stop_line, lead, a_brake_mps2=a_em)
        em = [p for p in candidate_profiles(env_em, v0, a_brake_mps2=a_em)
              if not check_profile(p, env_em, a_brake_mps2=a_em)]
        if em:
            best = min(em, key=profile_rank)
            return ProfileChoice(best, False, _binding_limit(best, env_em, limits.a_acc_mps2),
                                 reason + f": emergency braking at {a_need:.2f} m/s^2",
                                 envelope, candidates, safe)
    stop = linear_ramp_profile(v0, 0.0, limits.a_emergency_mps2, float(envelope.s_m[-1]))
    return ProfileChoice(stop, False, "emergency stop", reason + ": even emergency braking "
                         "cannot keep the limits, braking at the emergency rate", envelope,
                         candidates, safe)


def _needed_braking(envelope: SpeedEnvelope, v0: float) -> float:
    """The least braking rate (m/s^2) that keeps the caps which do not depend on it.

    Curvature caps ``c_k`` at ``s_k`` need ``(v0^2 - c_k^2) / (2 s_k)``; a stop line needs
    ``(v0^2 - v_stop^2) / (2 s_stop)``; the speed-limit and lead-vehicle caps brake at
    whatever rate is used. ``inf`` when the curvature cap at ``s = 0`` is below ``v0``.
    """
    s = envelope.s_m
    fixed = envelope.caps_mps[LATERAL]
    if fixed[0] < v0 * (1 - _TOL):
        return math.inf
    need = np.max((v0 ** 2 - fixed[1:] ** 2) / (2.0 * s[1:]), initial=0.0)
    stop = envelope.stop_line
    if stop is not None:
        need = max(need, (v0 ** 2 - stop.v_stop_mps ** 2) / (2.0 * stop.s_m))
    return float(need)


def _why_infeasible(envelope: SpeedEnvelope, v0: float) -> str:
    """A one-line reason why no comfortable profile exists."""
    a_brake = envelope.a_brake_mps2
    stop = envelope.stop_line
    if stop is not None and v0 ** 2 - stop.v_stop_mps ** 2 > 2 * a_brake * stop.s_m:
        need = (v0 ** 2 - stop.v_stop_mps ** 2) / (2 * stop.s_m)
        return (f"stopping from {v0:.1f} m/s within {stop.s_m:.1f} m needs {need:.2f} m/s^2 "
                f"> a_brake {a_brake:.1f} m/s^2")
    best = time_optimal_speed(envelope, math.inf)
    if v0 > best[0] * (1 + _TOL):
        k = int(np.argmax(np.sqrt(np.maximum(0.0, v0 ** 2 - 2 * a_brake * envelope.s_m))
                          > envelope.v_max_mps * (1 + _TOL)))
        return (f"{v0:.1f} m/s is too fast to slow down for {envelope.describe(k)} "
                f"({envelope.v_max_mps[k]:.2f} m/s) at a_brake {a_brake:.1f} m/s^2")
    return "no candidate profile keeps every limit"
