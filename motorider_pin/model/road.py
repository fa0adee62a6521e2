"""Roads: constant slope and banking, and a height profile on top, read from a YAML file.

A road file (SI units)::

    slope: 0.05            # rise over run along the path, positive uphill [-]
    bank: 0.0              # lateral inclination [rad], positive when the road falls to the right
    profile:               # optional: height [m] above the sloped plane against station [m]
      station: [0, 10, 10.2, 10.4, 30]
      height:  [0, 0, 0.05, 0, 0]
      lateral_slope: [0, 0, 0, 0, 0]   # optional: dh/dy at the stations [-], left up
    random:                # optional: an ISO 8608 random profile, added to the profile
      class: B             # A..H
      seed: 1
      length: 100.0        # [m], the profile's period and its longest wavelength
      spacing: 0.1         # [m], half the shortest wavelength
    source: where the road comes from

Frames. The model lives in the *road frame*: x along the path, y to the left, z normal to the
sloped and banked plane (REP-103). The plane is the world's horizontal rotated by the slope
angle ``theta = atan(slope)`` about -y (nose up uphill) and then by ``bank`` about x, so that
``R_world_road = Ry(-theta) Rx(bank)``; gravity in the road frame is
``R^T (0, 0, -g)`` (:meth:`Road.gravity`). A constant slope and bank is therefore exactly a
rotation of gravity: the rolling contact stays the flat-ground one.

Surface. On that plane the surface has the height ``h(x, y) = H(x) + S(x) y`` [m] along the
road frame's z: ``H`` the profile (plus the random one), ``S`` the lateral slope. Between the
stations ``H`` and ``S`` are quintic Hermite pieces with the shape-preserving (PCHIP) slopes
and zero second derivative at the stations: C2 and through the points; the PCHIP slope is
zero at a local extremum of the points, so a bump's top and feet are not overshot (a
not-a-knot cubic spline through the issue's example bump dips to -61 m at 20 m); beyond the
end stations they stay at their end values (zero slope there). The random profile is the
harmonic series of ISO 8608 (2016), ``sum_i sqrt(2 G_d(n_i) dn) cos(2 pi n_i x + phi_i)`` with
``G_d(n) = G_d(n0) (n / n0)^-2``, ``n0 = 0.1`` cycle/m, the class's geometric-mean
``G_d(n0)``, ``n_i = i / length`` up to ``1 / (2 spacing)`` and seeded uniform phases:
smooth, with exact derivatives. All height functions use only arithmetic and comparisons, so
they serve NumPy floats and CasADi SX alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np
import yaml

from motorider_pin.formats import did_you_mean, plain, yaml_syntax_error
from motorider_pin.params.parse import _yaml_key_lines
from motorider_pin.params.schema import ParameterError

__all__ = ["ISO8608_CLASSES", "Road", "load_road", "parse_road_text"]

#: ISO 8608 geometric-mean displacement PSD at n0 = 0.1 cycle/m [m^3], by class.
ISO8608_CLASSES = {c: 16e-6 * 4.0**k for k, c in enumerate("ABCDEFGH")}
_N0 = 0.1  # reference spatial frequency [cycle/m]
_MAX_HARMONICS = 20_000
_KEYS = {"slope", "bank", "profile", "random", "source"}
_PROFILE_KEYS = {"station", "height", "lateral_slope"}
_RANDOM_KEYS = {"class", "seed", "length", "spacing"}


def _pieces(station: np.ndarray, value: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Local power-basis coefficients (highest first, shape (6, n - 1)) of the C2 quintic
    Hermite interpolant with PCHIP slopes (zero at the ends) and zero curvature at the
    stations."""
    from scipy.interpolate import BPoly, PchipInterpolator, PPoly  # profiled roads only

    slope = PchipInterpolator(station, value).derivative()(station)
    slope[[0, -1]] = 0.0
    ends = [[v, m, 0.0] for v, m in zip(value, slope, strict=True)]
    pp = PPoly.from_bernstein_basis(BPoly.from_derivatives(station, ends))
    return pp.x, pp.c


@dataclass(frozen=True, eq=False)
class Road:
    """A road: slope and bank of its plane, and the surface height on it.

    Attributes
    ----------
    slope : float
        Rise over run along the path [-], positive uphill.
    bank : float
        Lateral inclination [rad], positive when the road falls to the right.
    station, height, lateral_slope : numpy.ndarray or None
        The profile's stations [m] (strictly increasing), heights [m] and lateral slopes
        dh/dy [-] (None: zero).
    random : dict or None
        The ISO 8608 random profile: ``class``, ``seed``, ``length`` [m], ``spacing`` [m].
    source : str
        Where the road comes from.
    origin : str
        The file it was read from (messages).
    """

    slope: float = 0.0
    bank: float = 0.0
    station: np.ndarray | None = None
    height: np.ndarray | None = None
    lateral_slope: np.ndarray | None = None
    random: dict | None = None
    source: str = ""
    origin: str = "<road>"
    _harmonics: tuple = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.random is not None:
            r = self.random
            rng = np.random.default_rng(int(r["seed"]))
            k = int(r["length"] / (2.0 * r["spacing"]))
            n = np.arange(1, k + 1) / r["length"]  # spatial frequencies [cycle/m]
            gd = ISO8608_CLASSES[r["class"]] * (n / _N0) ** -2.0
            amp = np.sqrt(2.0 * gd / r["length"])
            phase = rng.uniform(0.0, 2.0 * math.pi, k)
            object.__setattr__(self, "_harmonics", (2.0 * math.pi * n, amp, phase))

    # ------------------------------------------------------------------ the plane
    @property
    def theta(self) -> float:
        """Slope angle ``atan(slope)`` [rad]."""
        return math.atan(self.slope)

    @property
    def rotation(self) -> np.ndarray:
        """``R_world_road = Ry(-theta) Rx(bank)``, shape (3, 3)."""
        ct, st = math.cos(self.theta), math.sin(self.theta)
        cb, sb = math.cos(self.bank), math.sin(self.bank)
        ry = np.array([[ct, 0.0, -st], [0.0, 1.0, 0.0], [st, 0.0, ct]])
        rx = np.array([[1.0, 0.0, 0.0], [0.0, cb, -sb], [0.0, sb, cb]])
        return ry @ rx

    def gravity(self, g: float) -> np.ndarray:
        """Gravity in the road frame [m/s^2], shape (3,), for acceleration ``g`` [m/s^2]."""
        return self.rotation.T @ np.array([0.0, 0.0, -g])

    @property
    def has_surface(self) -> bool:
        """Whether the surface is not the plane itself (a profile or a random profile)."""
        return self.station is not None or self.random is not None

    @property
    def is_flat(self) -> bool:
        """No slope, no bank, no surface: the flat-ground model, unchanged."""
        return self.slope == 0.0 and self.bank == 0.0 and not self.has_surface

    # ------------------------------------------------------------------ the surface
    def surface(self, x: Any, y: Any) -> Any:
        """Height ``h(x, y)`` [m] of the surface above the road plane at ``(x, y)`` [m]
        (road frame); NumPy floats or arrays, or CasADi SX."""
        h = 0.0 * x
        if self.station is not None:
            h = h + _piecewise(x, *self._coeffs("height"))
            if self.lateral_slope is not None:
                h = h + _piecewise(x, *self._coeffs("lateral_slope")) * y
        if self._harmonics:
            w, amp, phase = self._harmonics
            if isinstance(x, ca.SX | ca.MX):
                h = h + ca.sum1(ca.DM(amp) * ca.cos(ca.DM(w) * x + ca.DM(phase)))
            else:
                xa = np.asarray(x, dtype=float)
                h = h + np.cos(np.multiply.outer(xa, w) + phase) @ amp
        return h

    def derivatives(self, x: float, y: float) -> tuple[float, np.ndarray, np.ndarray]:
        """``h`` [m], gradient (2,) [-] and Hessian (2, 2) [1/m] at a point, exact (CasADi)."""
        f = self._derivative_function()
        h, g, H = f(x, y)
        return float(h), np.asarray(g).ravel(), np.asarray(H)

    def _derivative_function(self) -> ca.Function:
        cached = self.__dict__.get("_fd")
        if cached is None:
            x, y = ca.SX.sym("x"), ca.SX.sym("y")
            h = self.surface(x, y)
            g = ca.gradient(h, ca.vertcat(x, y))
            cached = ca.Function("road", [x, y], [h, g, ca.jacobian(g, ca.vertcat(x, y))])
            object.__setattr__(self, "_fd", cached)
        return cached

    def _coeffs(self, what: str) -> tuple[np.ndarray, np.ndarray]:
        key = "_pp_" + what
        if key not in self.__dict__:
            object.__setattr__(self, key, _pieces(self.station, getattr(self, what)))
        return self.__dict__[key]

    def to_yaml(self) -> str:
        """The road as a road file (YAML, SI; the run file keeps it): :func:`parse_road_text`
        reads it back to the same road (floats written to round-trip exactly)."""
        doc: dict[str, Any] = {"slope": float(self.slope), "bank": float(self.bank)}
        if self.station is not None:
            doc["profile"] = {"station": self.station.tolist(), "height": self.height.tolist()}
            if self.lateral_slope is not None:
                doc["profile"]["lateral_slope"] = self.lateral_slope.tolist()
        if self.random is not None:
            doc["random"] = dict(self.random)
        doc["source"] = self.source or self.origin
        return yaml.safe_dump(doc, sort_keys=False)

    def describe(self) -> str:
        """One line: slope, bank and surface."""
        parts = [f"slope {plain(self.slope)} ({math.degrees(self.theta):.3g} deg)",
                 f"bank {plain(self.bank)} rad ({math.degrees(self.bank):.3g} deg)"]
        if self.station is not None:
            parts.append(f"profile of {len(self.station)} stations")
        if self.random is not None:
            parts.append(f"ISO 8608 class {self.random['class']} (seed {self.random['seed']})")
        return ", ".join(parts)


def _piecewise(x: Any, breaks: np.ndarray, c: np.ndarray) -> Any:
    """A piecewise polynomial (local power basis ``c``, highest power first, on ``breaks``)
    held constant beyond its ends, with steps only: coefficients and origin switch at each
    break by a comparison, so NumPy and SX share it."""
    deg = c.shape[0] - 1
    # Segment -1 (before the first break): the first value, constant.
    end_first = np.zeros(deg + 1)
    end_first[-1] = c[-1, 0]
    last = np.array([np.polyval(c[:, -1], breaks[-1] - breaks[-2]) if k == deg else 0.0
                     for k in range(deg + 1)])
    cols = np.column_stack([end_first, c, last])  # segments -1 .. n - 1
    origins = np.concatenate([[breaks[0]], breaks])
    coef = [cols[k, 0] + 0.0 * x for k in range(deg + 1)]
    origin = origins[0] + 0.0 * x
    for i in range(len(breaks)):
        on = x >= breaks[i]
        for k in range(deg + 1):
            coef[k] = coef[k] + on * (cols[k, i + 1] - cols[k, i])
        origin = origin + on * (origins[i + 1] - origins[i])
    u = x - origin
    out = coef[0]
    for k in range(1, deg + 1):
        out = out * u + coef[k]
    return out


# ----------------------------------------------------------------------------- reading


def load_road(path: str | Path) -> Road:
    """Read and check a road file (see the module docstring).

    Raises
    ------
    ParameterError
        One line with the file and line: unreadable file, bad YAML, unknown or missing
        keys, wrong types, non-finite values, non-monotone stations.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{path}: cannot read the road file: {exc}") from None
    return parse_road_text(text, str(path))


def parse_road_text(text: str, origin: str = "<road>") -> Road:
    """Parse a road document (YAML); see :func:`load_road`."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ParameterError(yaml_syntax_error(origin, exc)) from None
    if not isinstance(doc, dict):
        raise ParameterError(f"{origin}:1: a road file holds a mapping (slope, bank, ...)")
    keys = _RoadKeys(origin, _yaml_key_lines(text, origin))
    keys.check(doc, _KEYS, "")
    if not isinstance(doc.get("source"), str) or not doc["source"].strip():
        raise ParameterError(f"{keys.where('source')}: a road file needs 'source', a text saying"
                             " where the road comes from")
    slope = keys.number("slope", doc.get("slope", 0.0))
    bank = keys.number("bank", doc.get("bank", 0.0))
    if not abs(bank) < 0.5 * math.pi:
        raise ParameterError(f"{keys.where('bank')}: road key 'bank' must lie in (-pi/2, pi/2)"
                             f" rad, got {plain(bank)}")
    station = height = lateral = None
    if "profile" in doc:
        station, height, lateral = _profile(doc["profile"], keys)
    random = _random(doc["random"], keys) if "random" in doc else None
    return Road(slope=slope, bank=bank, station=station, height=height,
                lateral_slope=lateral, random=random, source=doc["source"].strip(),
                origin=origin)


class _RoadKeys:
    """Reading a road document's values, each error naming the key's file and line."""

    def __init__(self, origin: str, lines: dict[str, int]) -> None:
        self.origin, self.lines = origin, lines

    def where(self, key: str) -> str:
        return f"{self.origin}:{self.lines.get(key, 1)}"

    def check(self, mapping: dict, allowed: set, prefix: str) -> None:
        """Every key of ``mapping`` is one of ``allowed`` (else the closest, and the known)."""
        for k in mapping:
            if str(k) not in allowed:
                close = did_you_mean(str(k), sorted(allowed))
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise ParameterError(
                    f"{self.where(prefix + str(k))}: unknown road key '{prefix}{k}'{hint};"
                    f" known: {', '.join(sorted(allowed))}"
                )

    def number(self, key: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ParameterError(f"{self.where(key)}: road key '{key}' must be a number, got"
                                 f" {value!r}")
        if not math.isfinite(value):
            raise ParameterError(
                f"{self.where(key)}: road key '{key}' must be finite, got {value}"
            )
        return float(value)

    def numbers(self, key: str, value: Any) -> np.ndarray:
        if not isinstance(value, list) or not value:
            raise ParameterError(f"{self.where(key)}: road key '{key}' must be a list of numbers")
        return np.array([self.number(key, v) for v in value])


def _profile(
    prof: Any, keys: _RoadKeys
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """``profile``: stations [m] (strictly increasing), heights [m], lateral slopes [rad]."""
    lateral = None
    if not isinstance(prof, dict):
        raise ParameterError(f"{keys.where('profile')}: 'profile' must be a mapping with"
                             " station and height")
    keys.check(prof, _PROFILE_KEYS, "profile.")
    for k in ("station", "height"):
        if k not in prof:
            raise ParameterError(f"{keys.where('profile')}: 'profile' needs '{k}'")
    station = keys.numbers("profile.station", prof["station"])
    if len(station) < 2:
        raise ParameterError(f"{keys.where('profile.station')}: 'profile.station' needs at"
                             " least 2 stations")
    bad = np.flatnonzero(np.diff(station) <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise ParameterError(
            f"{keys.where('profile.station')}: 'profile.station' must be strictly increasing:"
            f" station {i + 2} ({plain(station[i + 1])} m) does not come after station"
            f" {i + 1} ({plain(station[i])} m)"
        )
    height = keys.numbers("profile.height", prof["height"])
    if "lateral_slope" in prof:
        lateral = keys.numbers("profile.lateral_slope", prof["lateral_slope"])
    for k, arr in (("height", height), ("lateral_slope", lateral)):
        if arr is not None and len(arr) != len(station):
            raise ParameterError(
                f"{keys.where('profile.' + k)}: 'profile.{k}' has {len(arr)} values for"
                f" {len(station)} stations"
            )
    return station, height, lateral


def _random(rnd: Any, keys: _RoadKeys) -> dict[str, Any]:
    """``random``: an ISO 8608 class, a seed, a length and a spacing [m]."""
    if not isinstance(rnd, dict):
        raise ParameterError(f"{keys.where('random')}: 'random' must be a mapping (class, seed,"
                             " length, spacing)")
    keys.check(rnd, _RANDOM_KEYS, "random.")
    missing = sorted(_RANDOM_KEYS - set(rnd))
    if missing:
        raise ParameterError(f"{keys.where('random')}: 'random' needs {', '.join(missing)}")
    cls = rnd["class"]
    if cls not in ISO8608_CLASSES:
        raise ParameterError(f"{keys.where('random.class')}: 'random.class' must be an ISO 8608"
                             f" class A..H, got {cls!r}")
    seed = rnd["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**32:
        raise ParameterError(f"{keys.where('random.seed')}: 'random.seed' must be an integer"
                             f" in [0, 2^32), got {seed!r}")
    length = keys.number("random.length", rnd["length"])
    spacing = keys.number("random.spacing", rnd["spacing"])
    for k, v in (("length", length), ("spacing", spacing)):
        if v <= 0.0:
            raise ParameterError(f"{keys.where('random.' + k)}: 'random.{k}' must be > 0 m,"
                                 f" got {plain(v)}")
    if not 1 <= length / (2.0 * spacing) <= _MAX_HARMONICS:
        raise ParameterError(
            f"{keys.where('random.spacing')}: length / (2 spacing) = "
            f"{plain(length / (2 * spacing))} harmonics; it must lie in [1, {_MAX_HARMONICS}]"
        )
    return {"class": cls, "seed": seed, "length": length, "spacing": spacing}
