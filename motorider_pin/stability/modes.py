"""Eigenmode tracking across speed, identification by energy content, stability crossings.

Tracking matches the eigenpairs at one speed to those at the next by solving an assignment
problem whose cost combines the distance to the extrapolated eigenvalue and the
dissimilarity of the eigenvectors; the sort order of an eigen-solver is never used.

Names come from what a tracked branch *contains*: the kinetic and potential energy of its
eigenvector in each coordinate group (vehicle roll, steer, yaw/lateral, suspension, tyre
states, each rider group), whether it oscillates, and how roll and steer share its shape,
over the whole speed range of the branch (:func:`name_modes`; the rules are in the README,
"Mode names"). :func:`mode_column` is the one answer to "which column is mode X".
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cmp_to_key

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = [
    "NEUTRAL_RTOL",
    "ModalRates",
    "ModeBasis",
    "damping_ratios",
    "energy_shares",
    "frequencies_hz",
    "mode_basis",
    "mode_column",
    "name_modes",
    "neutral",
    "track_modes",
]


def _normalise(vecs: np.ndarray) -> np.ndarray:
    """Unit columns, each rotated so its largest entry is real and positive."""
    vecs = vecs / np.linalg.norm(vecs, axis=-2, keepdims=True)
    idx = np.argmax(np.abs(vecs), axis=-2)
    pivot = np.take_along_axis(vecs, idx[..., None, :], axis=-2)
    return vecs * (np.abs(pivot) / pivot)


def track_modes(eigenvalues: np.ndarray, eigenvectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reorder eigenpairs so that column ``j`` follows one mode across the speeds.

    Parameters
    ----------
    eigenvalues : numpy.ndarray, shape (n_speeds, n)
        Eigenvalues per speed [1/s], in any order.
    eigenvectors : numpy.ndarray, shape (n_speeds, n, n)
        Right eigenvectors per speed, column ``j`` belonging to eigenvalue ``j``.

    Returns
    -------
    (eigenvalues, eigenvectors) with the same shapes, columns tracked and eigenvectors
    normalised (unit norm, largest entry real positive).
    """
    lam = np.array(eigenvalues, dtype=complex)
    vec = _normalise(np.array(eigenvectors, dtype=complex))
    ns, n = lam.shape
    # Deterministic start: by real part, then imaginary part.
    order = np.lexsort((lam[0].imag, lam[0].real))
    lam[0], vec[0] = lam[0, order], vec[0][:, order]
    for k in range(1, ns):
        pred = lam[k - 1] if k == 1 else 2 * lam[k - 1] - lam[k - 2]
        scale = 1.0 + np.abs(lam[k - 1])
        dist = np.abs(pred[:, None] - lam[k][None, :]) / scale[:, None]
        sim = np.abs(vec[k - 1].conj().T @ vec[k])
        cost = dist + (1.0 - np.clip(sim, 0.0, 1.0))
        perm = np.argmin(cost, axis=1)
        # Each mode's best match distinct: that is the optimal assignment (every row at its
        # minimum), so the Hungarian algorithm is only needed when two modes compete.
        if np.unique(perm).size != n:
            rows, cols = linear_sum_assignment(cost)
            perm = cols[np.argsort(rows)]
        perm = _break_ties(cost, perm, lam[k - 1], lam[k])
        lam[k], vec[k] = lam[k, perm], vec[k][:, perm]
    return lam, vec


#: Two assignments whose costs differ by at most this are tied (rounding level of the
#: cost, which is of order one; structural ties differ by ~1e-15).
TIE_TOL = 1e-9


def _before(a: complex, b: complex) -> int:
    """-1, 0 or 1: ``a`` before, level with or after ``b`` in the order of real parts, then
    imaginary parts, each compared with the relative tolerance :data:`TIE_TOL`."""
    tol = TIE_TOL * (1.0 + abs(a) + abs(b))
    for x, y in ((a.real, b.real), (a.imag, b.imag)):
        if abs(x - y) > tol:
            return -1 if x < y else 1
    return 0


def _break_ties(cost: np.ndarray, perm: np.ndarray, lam_from: np.ndarray, lam_to: np.ndarray):
    """Make an optimal assignment ``row i -> column perm[i]`` independent of rounding.

    Where exchanging the columns of two rows changes the total cost by at most
    :data:`TIE_TOL`, the assignment is tied and rounding would decide it. Such ties are
    structural at the exceptional points where a complex pair becomes two real roots or two
    real roots a pair: a real eigenpair is exactly as close to a complex eigenpair as to its
    conjugate (value and eigenvector similarity alike). A tie is broken by order: the row
    with the smaller eigenvalue (real part, then imaginary part, each with the tolerance)
    takes the smaller column; the pair's member with negative imaginary part takes the
    smaller real root, the smaller real root the member with negative imaginary part.
    """
    perm = np.array(perm)
    cp = cost[:, perm]  # cp[i, m] = cost of row i taking row m's column
    d = np.diag(cp)
    delta = cp + cp.T - d[:, None] - d[None, :]
    rows, others = np.nonzero(np.triu(np.abs(delta) <= TIE_TOL, 1))
    for i, m in zip(rows.tolist(), others.tolist(), strict=True):
        swap = cost[i, perm[m]] + cost[m, perm[i]] - cost[i, perm[i]] - cost[m, perm[m]]
        if abs(swap) > TIE_TOL:  # an earlier exchange changed this pair's columns
            continue
        order_rows = _before(complex(lam_from[i]), complex(lam_from[m]))
        order_cols = _before(complex(lam_to[perm[i]]), complex(lam_to[perm[m]]))
        if order_rows * order_cols < 0:
            perm[i], perm[m] = perm[m], perm[i]
    return perm


def frequencies_hz(eigenvalues: np.ndarray) -> np.ndarray:
    """Damped natural frequencies ``|Im(lambda)| / (2 pi)`` [Hz]."""
    return np.abs(np.asarray(eigenvalues).imag) / (2 * np.pi)


def damping_ratios(eigenvalues: np.ndarray) -> np.ndarray:
    """Damping ratios ``-Re(lambda) / |lambda|``: 1 stable real root, -1 unstable, NaN at 0."""
    lam = np.asarray(eigenvalues)
    mag = np.abs(lam)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(mag > 0, -lam.real / np.where(mag > 0, mag, 1.0), np.nan)


class ModalRates:
    """``frequencies_hz`` and ``damping_ratios`` of a result's ``eigenvalues`` attribute."""

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Damped natural frequencies [Hz] (:func:`frequencies_hz`), shaped like
        ``eigenvalues``."""
        return frequencies_hz(self.eigenvalues)

    @property
    def damping_ratios(self) -> np.ndarray:
        """Damping ratios [-] (:func:`damping_ratios`), shaped like ``eigenvalues``; NaN at 0
        and where the eigenvalue is NaN."""
        return damping_ratios(self.eigenvalues)


# ---------------------------------------------------------------------------- energy content
#: Groups of the vehicle's lateral motion (weave, wobble, capsize, castor, tyre relaxation).
LATERAL_GROUPS: tuple[str, ...] = ("roll", "steer", "yaw/lateral", "tyres")
#: Group of the in-plane motion of the sprung mass (bounce, pitch).
IN_PLANE_GROUPS: tuple[str, ...] = ("suspension",)
#: ``|Re(lambda)| <= NEUTRAL_RTOL * max(1, |lambda|)`` [1/s] is neutral: neither stable nor
#: unstable, never a stability crossing (rounding level of the eigen-solver, with margin).
NEUTRAL_RTOL = 1e-8
#: A branch oscillating over at least this fraction of the speed range is oscillatory.
OSCILLATING = 0.5
#: A second family of groups with at least this energy share makes a mixed name (``a/b``).
MIXED_SHARE = 0.25
#: Roll over steer amplitude [rad/rad] below which a lateral oscillation is steer-dominated.
STEER_DOMINATED = 1.0 / 3.0
#: Weave candidates scoring within this fraction of the best are ranked by frequency.
WEAVE_TIE = 0.1


@dataclass(frozen=True)
class ModeBasis:
    """What the energy of an eigenvector is measured with.

    Attributes
    ----------
    states : tuple of str
        State names: ``nl`` coordinates, ``nr`` rate states, then tyre forces.
    coordinate_groups, rate_groups : tuple of str
        Group of each coordinate and of each rate state (a coordinate's rate shares its
        group; ``lateral_velocity`` and ``yaw_rate`` are ``yaw/lateral``).
    mass : numpy.ndarray, shape (nr, nr)
        Mass matrix of the rate states at the straight-running equilibrium [SI]: kinetic
        energy ``T = u^H M u / 4`` (time average of a mode of unit amplitude).
    stiffness : numpy.ndarray, shape (nl, nl)
        Static stiffness (gravity, springs, tyre twist; symmetric part) [SI]: potential
        energy ``V = q^H K q / 4``, taken in modulus per group (gravity makes it negative).
    tyre_compliance : numpy.ndarray, shape (n_force_states,)
        ``sigma / C_alpha`` [m/N] of each tyre: the energy ``|F|^2 sigma / (4 C_alpha)`` of its
        lateral carcass spring ``C_alpha / sigma``; with longitudinal slip then
        ``sigma_kappa / C_kappa``
        (:meth:`~motorider_pin.tyres.laws.TyreModel.longitudinal_compliance`).
    frame_vertical : numpy.ndarray or None, shape (2, nl)
        Vertical displacement of the rear frame at the rear and at the front wheel per unit
        coordinate [m] (suspension models; bounce and pitch), else None.
    """

    states: tuple[str, ...]
    coordinate_groups: tuple[str, ...]
    rate_groups: tuple[str, ...]
    mass: np.ndarray
    stiffness: np.ndarray
    tyre_compliance: np.ndarray
    frame_vertical: np.ndarray | None = None

    @property
    def groups(self) -> tuple[str, ...]:
        """Group names, vehicle groups first, then the rider's."""
        names = list(dict.fromkeys(self.coordinate_groups + self.rate_groups))
        if self.tyre_compliance.size:
            names.append("tyres")
        vehicle = [g for g in names if not g.startswith("rider")]
        return tuple(vehicle + [g for g in names if g.startswith("rider")])


def mode_basis(rd, canonical=None, polynomial=None) -> ModeBasis:
    """The :class:`ModeBasis` of a :class:`~motorider_pin.dynamics.reduced.ReducedDynamics`.

    With rolling contact the canonical form gives ``M`` and ``g K0``; with tyres the reduced
    mass matrix is evaluated at the equilibrium and the static stiffness is the
    speed-independent part of the state matrix (``K = -M A0[rates, coordinates]``).
    """
    veh = rd.vehicle
    coords = tuple(rd.coordinates)
    states = tuple(rd.states)
    nl, nt = len(coords), getattr(rd, "n_forces", 0)
    nr = len(states) - nl - nt
    groups = dict(veh.coordinate_groups or {})
    cgroups = tuple(groups.get(c, c) for c in coords)
    # the free speeds of cyclic coordinates: the forward ones with longitudinal slip
    forward = ("forward_velocity", "front_wheel_rate")
    rgroups = cgroups + tuple("forward" if s in forward else "yaw/lateral"
                              for s in states[2 * nl : nl + nr])
    if canonical is not None and canonical.M.shape == (nr, nr):
        M = np.asarray(canonical.M, dtype=float)
        g = canonical.gravity if canonical.gravity > 0 else 1.0
        K = g * np.asarray(canonical.K0, dtype=float)
    else:
        q, _ = rd.configuration(rd.equilibrium(1.0))
        args = [q, np.zeros(len(rd.ind_v)), np.zeros(veh.nv)] + ([np.zeros(nt)] if nt else [])
        Mr = np.asarray(rd.udot(*args)[2])
        M = Mr[np.ix_(rd.lin_u, rd.lin_u)]
        A0 = polynomial[0] if polynomial is not None else rd.linearise(1.0).A
        K = -(M @ A0[nl : nl + nr, :nl])[:nl]
    K = 0.5 * (K + K.T)
    tyres = getattr(rd, "tyres", {}) or {}
    compliance = [t.relaxation_length / t.cornering_stiffness for t in tyres.values()]
    if getattr(rd, "slip", False):
        compliance += [t.longitudinal_compliance() for t in tyres.values()]
    compliance = np.array(compliance)
    vertical = None
    if "suspension" in cgroups and hasattr(rd, "dependent"):
        vertical = _frame_vertical(rd, nl)
    return ModeBasis(states, cgroups, rgroups, M, K, compliance, vertical)


def _frame_vertical(rd, nl: int) -> np.ndarray:
    """Rear-frame height change at the rear and front wheel per unit linear coordinate [m]
    (central differences of the holonomic solution, step 1e-6)."""
    veh = rd.vehicle
    q0 = veh.q0.copy()
    x0 = rd.equilibrium(1.0)
    q0[rd.lin_q] = x0[:nl]
    iz, ip = list(rd.dep_q).index(veh.index("z")), list(rd.dep_q).index(veh.index("pitch"))
    w = float(veh.vp.wheelbase)

    def solve(q):
        return np.asarray(rd.dependent(q0[rd.dep_q], q)).ravel()

    out = np.zeros((2, nl))
    h = 1e-6
    for i, k in enumerate(rd.lin_q):
        qp, qm = q0.copy(), q0.copy()
        qp[k] += h
        qm[k] -= h
        d = (solve(qp) - solve(qm)) / (2 * h)
        # A point at x ahead of the frame origin rises by dz - x dpitch (pitch about +y).
        out[:, i] = [d[iz], d[iz] - w * d[ip]]
    return out


def energy_shares(eigenvectors: np.ndarray, basis: ModeBasis) -> np.ndarray:
    """Energy share of each group in each eigenvector.

    Parameters
    ----------
    eigenvectors : numpy.ndarray, shape (n_speeds, n, n_modes)
    basis : ModeBasis

    Returns
    -------
    numpy.ndarray, shape (n_speeds, len(basis.groups), n_modes)
        Per group: kinetic energy of its rate states (its block of the mass matrix), plus the
        modulus of the potential energy of its coordinates (its block of the static
        stiffness), plus (``tyres``) the carcass-spring energy of the tyre forces; divided by
        the sum over groups. Rows sum to one.
    """
    vec = np.asarray(eigenvectors)
    nl, nr = len(basis.coordinate_groups), len(basis.rate_groups)
    q, u, F = vec[:, :nl], vec[:, nl : nl + nr], vec[:, nl + nr :]
    out = np.zeros((vec.shape[0], len(basis.groups), vec.shape[2]))
    for k, g in enumerate(basis.groups):
        rows = [i for i, x in enumerate(basis.rate_groups) if x == g]
        cols = [i for i, x in enumerate(basis.coordinate_groups) if x == g]
        if rows:
            Mg = basis.mass[np.ix_(rows, rows)]
            out[:, k] += np.einsum("sim,ij,sjm->sm", u[:, rows].conj(), Mg, u[:, rows]).real
        if cols:
            Kg = basis.stiffness[np.ix_(cols, cols)]
            out[:, k] += np.abs(np.einsum("sim,ij,sjm->sm", q[:, cols].conj(), Kg, q[:, cols]))
        if g == "tyres":
            out[:, k] += np.einsum("sim,i->sm", np.abs(F) ** 2, basis.tyre_compliance)
    out = np.maximum(out, 0.0)
    return out / np.maximum(out.sum(axis=1, keepdims=True), 1e-300)


# ---------------------------------------------------------------------------- names
def neutral(eigenvalues: np.ndarray) -> np.ndarray:
    """Where ``|Re(lambda)|`` is at rounding level (:data:`NEUTRAL_RTOL`): neither sign."""
    lam = np.asarray(eigenvalues)
    return np.abs(lam.real) <= NEUTRAL_RTOL * np.maximum(1.0, np.abs(lam))


def _oscillating(lam: np.ndarray) -> np.ndarray:
    return np.abs(lam.imag) > 1e-9 * (1.0 + np.abs(lam))


def _units(lam: np.ndarray, w: np.ndarray) -> list[list[int]]:
    """Columns grouped into modes: a column and the column that is its complex conjugate
    over most of its oscillating range, when that holds both ways, are one mode (below the
    speed where a pair turns complex it is two real roots, e.g. the benchmark's weave)."""
    n = lam.shape[1]
    osc = _oscillating(lam)
    best: list[int | None] = []
    for j in range(n):
        if not osc[:, j].any():
            best.append(None)
            continue
        conj = np.abs(lam - lam[:, [j]].conj()) <= 1e-8 * (1.0 + np.abs(lam[:, [j]]))
        conj[:, j] = False
        weight = ((conj & osc[:, [j]]) * w[:, None]).sum(axis=0)
        k = int(np.argmax(weight))
        best.append(k if weight[k] > 0 else None)
    done: set[int] = set()
    units = []
    for j in range(n):
        if j in done:
            continue
        k = best[j]
        members = [j, k] if k is not None and best[k] == j and k not in done else [j]
        done.update(members)
        units.append(members)
    return units


def _mean(x: np.ndarray, w: np.ndarray) -> float:
    return float((x * w).sum() / max(w.sum(), 1e-300))


def name_modes(
    eigenvalues: np.ndarray,
    eigenvectors: np.ndarray,
    basis: ModeBasis,
    speeds: np.ndarray,
) -> tuple[list[str], list[dict]]:
    """Name tracked branches by their energy content over the speed range.

    Parameters
    ----------
    eigenvalues, eigenvectors : numpy.ndarray
        Tracked eigenpairs (:func:`track_modes`) on a speed grid.
    basis : ModeBasis
        From :func:`mode_basis`.
    speeds : numpy.ndarray, shape (n_speeds,)
        The grid [m/s]; averages over the branch weight each speed by its share of the range.

    Returns
    -------
    names : list of str
        One per column; the two members of a complex pair share a name; repeats of a name
        are numbered (``weave 2``), the best match of the rule keeping the bare name.
    info : list of dict
        Per column: ``family`` (``lateral``, ``in-plane`` or ``rider``), ``shares`` (group ->
        speed-averaged energy share), ``oscillates``, ``roll_steer`` (roll over steer
        amplitude where it oscillates, geometric mean), ``frequency_hz`` (mean where it
        oscillates).

    Notes
    -----
    The rules (README, "Mode names"):

    * family: the one of lateral (roll, steer, yaw/lateral, tyres), in-plane (suspension)
      and rider (all rider groups) with the largest energy share; a second family with at
      least :data:`MIXED_SHARE` (for the rider: its largest group's share) adds its name
      after a slash (``weave/rider lean``);
    * lateral, non-oscillating: *tyre relaxation* if the tyre states hold most of its
      lateral energy, else *capsize* (roll amplitude >= steer) or *castor*;
    * lateral, oscillating (over at least :data:`OSCILLATING` of the range): *wobble* when
      steer-dominated (roll/steer amplitude below :data:`STEER_DOMINATED`), else
      weave-like; the *weave* is the weave-like branch with the best score ``lateral share
      * min(rho, 1/rho)`` (roll and steer in proportion), within :data:`WEAVE_TIE` of it
      the lowest in frequency;
    * in-plane: *bounce* when the frame's vertical motions at the two wheels are in phase
      (node outside the wheelbase), *pitch* in anti-phase;
    * rider: the rider group with the largest share (``rider lean``...).

    No *wheel hop* is named: it needs an unsprung mass on a tyre spring (vertical tyre
    compliance), which these models do not have.
    """
    lam = np.asarray(eigenvalues)
    vec = np.asarray(eigenvectors)
    w = _speed_weights(speeds)
    shares = energy_shares(vec, basis)
    coords = list(basis.states[: len(basis.coordinate_groups)])
    ir = coords.index("roll") if "roll" in coords else None
    ist = coords.index("steer") if "steer" in coords else None
    info: list[dict] = [{} for _ in range(lam.shape[1])]
    records = []
    for members in _units(lam, w):
        record, unit_info = _describe_unit(members, lam, vec, shares, basis, w, ir, ist)
        records.append(record)
        for j in members:
            info[j] = dict(unit_info)  # one dict per column, as callers may edit one
    return _number_repeats(records, lam.shape[1]), info


def _speed_weights(speeds: np.ndarray) -> np.ndarray:
    """Each speed's share of the range (speeds [m/s]; weights dimensionless, summing to 1)."""
    v = np.asarray(speeds, dtype=float)
    w = np.gradient(v) if v.size > 1 else np.ones(1)
    return np.abs(w) / np.abs(w).sum()


def _unit_roll_steer(x: np.ndarray, ir, ist, w: np.ndarray, osc_w: np.ndarray, osc: bool):
    """Roll over steer amplitude of a unit's eigenvectors ``x`` (rad/rad, geometric means):
    ``(rho, rho_all)``, over its oscillating range and over the whole range."""
    if ir is not None and ist is not None:
        # Both members of a pair (two real roots where it does not oscillate).
        ratio = np.abs(x[:, ir]) / np.maximum(np.abs(x[:, ist]), 1e-300)
        logr = np.log(np.clip(ratio, 1e-12, 1e12)).mean(axis=1)
        rho_all = float(np.exp(_mean(logr, w)))
        rho = float(np.exp(_mean(logr, osc_w))) if osc else rho_all
    else:
        rho_all = rho = 1.0 if ir is not None else 0.0
    return rho, rho_all


def _unit_family(mean: dict) -> tuple[str, str, dict, dict]:
    """A unit's family from its speed-averaged group shares: ``(family, second, fam, mix)``,
    the family shares and the share each other family mixes in with."""
    fam = {
        "lateral": sum(mean.get(g, 0.0) for g in LATERAL_GROUPS),
        "in-plane": sum(mean.get(g, 0.0) for g in IN_PLANE_GROUPS),
        "rider": sum(s for g, s in mean.items() if g.startswith("rider")),
    }
    order = sorted(fam, key=fam.get, reverse=True)
    # A second family mixes in with its share; the rider's with its largest group's (a
    # lateral mode carries the whole rider along, a little in each joint).
    top_rider = max((s for g, s in mean.items() if g.startswith("rider")), default=0.0)
    mix = {f: (top_rider if f == "rider" else fam[f]) for f in order[1:]}
    return order[0], max(mix, key=mix.get), fam, mix


def _describe_unit(members, lam, vec, shares, basis, w, ir, ist) -> tuple[tuple, dict]:
    """Name, score and features of one unit (a column or a conjugate pair): the record
    ``(members, name, score, frequency [Hz], mean |lambda| [1/s])`` and its info dict."""
    sh = shares[:, :, members].mean(axis=2)  # (ns, groups)
    mean = {g: _mean(sh[:, k], w) for k, g in enumerate(basis.groups)}
    # Both members count alike (which one tracking puts first is no evidence).
    osc_m = _oscillating(lam[:, members])  # (ns, members)
    osc_w = w * osc_m.mean(axis=1)
    osc = bool(osc_w.sum() >= OSCILLATING * w.sum())
    rho, rho_all = _unit_roll_steer(vec[:, :, members], ir, ist, w, osc_w, osc)
    f_m = np.abs(lam[:, members].imag) / (2 * np.pi)
    freq = _mean((f_m * osc_m).sum(axis=1) / np.maximum(osc_m.sum(axis=1), 1), osc_w)
    freq = freq if osc else 0.0
    family, second, fam, mix = _unit_family(mean)
    feats = (mean, osc, rho, rho_all, vec[:, :, members], basis, w)
    base = _family_name(family, *feats)
    name = base if mix[second] < MIXED_SHARE else f"{base}/{_family_name(second, *feats)}"
    score = fam[family]
    if name == "weave":
        score *= min(rho, 1.0 / rho) if rho > 0 else 0.0
    size = _mean(np.abs(lam[:, members]).mean(axis=1), w)
    info = {
        "family": family,
        "shares": mean,
        "oscillates": osc,
        "roll_steer": rho,
        "frequency_hz": freq,
    }
    return (members, name, score, freq, size), info


def _number_repeats(records: list, n: int) -> list[str]:
    """One name per column from the unit records: of repeats of a name the best score keeps
    the bare name (within WEAVE_TIE of it: the lowest frequency, then the smallest
    |lambda|); the others are numbered by increasing |lambda|."""
    names = [""] * n
    by_name: dict[str, list] = {}
    for rec in records:
        by_name.setdefault(rec[1], []).append(rec)
    for name, recs in by_name.items():
        best = max(r[2] for r in recs)
        tied = [r for r in recs if r[2] >= (1.0 - WEAVE_TIE) * best]
        first = min(tied, key=cmp_to_key(_by_frequency))
        rest = sorted((r for r in recs if r is not first), key=cmp_to_key(_by_size))
        for rank, rec in enumerate([first, *rest], start=1):
            for j in rec[0]:
                names[j] = name if rank == 1 else f"{name} {rank}"
    return names


def _compare(a: float, b: float) -> int:
    """-1, 0 or 1, equal within the relative tolerance :data:`TIE_TOL`."""
    if abs(a - b) <= TIE_TOL * max(abs(a), abs(b), 1e-300):
        return 0
    return -1 if a < b else 1


def _by_size(r: tuple, s: tuple) -> int:
    """Mean |lambda| with a tolerance, then the lowest column (a deterministic order)."""
    return _compare(r[4], s[4]) or _compare(min(r[0]), min(s[0]))


def _by_frequency(r: tuple, s: tuple) -> int:
    return _compare(r[3], s[3]) or _by_size(r, s)


def _family_name(
    family: str,
    mean: dict[str, float],
    osc: bool,
    rho: float,
    rho_all: float,
    x: np.ndarray,
    basis: ModeBasis,
    w: np.ndarray,
) -> str:
    """The name a branch gets from one family of groups (rules: :func:`name_modes`)."""
    if family == "lateral":
        if not osc:
            lateral = sum(mean.get(g, 0.0) for g in LATERAL_GROUPS)
            if mean.get("tyres", 0.0) > 0.5 * lateral:
                return "tyre relaxation"
            return "capsize" if rho_all >= 1.0 else "castor"
        return "wobble" if rho < STEER_DOMINATED else "weave"
    if family == "in-plane":
        return _in_plane_name(x, basis, w)
    rider = {g: s for g, s in mean.items() if g.startswith("rider")}
    return max(rider, key=rider.get) if rider else "rider"


def _in_plane_name(x: np.ndarray, basis: ModeBasis, w: np.ndarray) -> str:
    """``bounce`` (frame ends in phase: node outside the wheelbase) or ``pitch``; ``x`` has
    shape (n_speeds, n, members), the phase is averaged over the members."""
    if basis.frame_vertical is None:
        return "bounce"
    nl = len(basis.coordinate_groups)
    ends = np.einsum("ei,sim->sem", basis.frame_vertical, x[:, :nl])  # (ns, 2, members)
    phase = (ends[:, 0] * ends[:, 1].conj()).real / np.maximum(
        np.abs(ends[:, 0]) * np.abs(ends[:, 1]), 1e-300
    )
    return "bounce" if _mean(phase.mean(axis=1), w) >= 0 else "pitch"


# ---------------------------------------------------------------------------- columns
def mode_column(
    labels: Sequence[str], eigenvalues: np.ndarray, label: str, row: int | None = None
) -> int:
    """The column of the mode named ``label`` -- the one rule for every caller.

    Parameters
    ----------
    labels : sequence of str
        Name of each column.
    eigenvalues : numpy.ndarray, shape (n_rows, n)
        Tracked eigenvalues (rows: speeds or roll angles).
    label : str
        Exact name (``weave`` is not ``weave 2``).
    row : int, optional
        The row the column is wanted for (a speed); by default the whole range counts.

    Returns
    -------
    int
        Of the columns with the name (a complex pair, or below its oscillation speed two
        real roots): the member with positive imaginary part at ``row`` (without ``row``:
        at the most rows); where none oscillates, the one with the largest real part (the
        least stable) at ``row`` (on average without it).

    Raises
    ------
    KeyError
        If no column has the name (the message lists the names).
    """
    cols = [j for j, lab in enumerate(labels) if lab == label]
    if not cols:
        known = ", ".join(dict.fromkeys(labels))
        raise KeyError(f"no mode labelled '{label}' (labels: {known})")
    lam = np.asarray(eigenvalues)
    lam = lam[:, cols] if row is None else lam[[row]][:, cols]
    upper = (lam.imag > 1e-9 * (1.0 + np.abs(lam))).sum(axis=0)
    if upper.max() > 0:
        return cols[int(np.argmax(upper))]
    return cols[int(np.argmax(lam.real.mean(axis=0)))]
