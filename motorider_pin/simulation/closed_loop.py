"""Compiled closed-loop simulation: the whole rider-motorcycle loop as one CasADi graph.

:func:`motorider_pin.simulation.reference.simulate` integrates the same state ``z = (q, u, F, I,
a)``
with SciPy and Python controllers in the loop; here every piece is a CasADi SX
expression, composed into one right-hand side ``dz/dt = f(t, z)``:

* **plant** (:func:`schur_plant`): the reduced dynamics of
  :class:`~motorider_pin.dynamics.reduced.ReducedDynamics` in a sparse Schur-complement form instead
  of QR on ``S^T M S``: the tree's mass matrix is factorised ``M = L^T D L`` without fill
  (branch-induced sparsity, Featherstone's LTL), the constraint forces come from the small
  system ``(A M^-1 A^T) lambda = -(A M^-1 f + dA/dt v)`` (its matrix ``W^T D^-1 W`` from
  the sparse ``W = L^-T A^T``, solved by ``L D L^T``), and ``du/dt`` are the
  independent entries of ``M^-1 (f + A^T lambda)``; plus the tyre force lags;
* **controller** (:func:`controller`, a separate function composed in): the laws the
  Python loop evaluates numerically, called on symbols (the loop table's measurements and
  PID, the arms' joint state and steer map, the speed loop, the manoeuvre's disturbance,
  the energy): the PID loops (integrals as states), the neural command (allocation of the
  demand to excitations, activation dynamics, Hill muscles with force-length-velocity and
  passive force, as :class:`~motorider_pin.control.neural.NeuralCommand` does) and the
  longitudinal speed controller (drive and brakes) on the manoeuvre's speed reference, on
  the loop table (:data:`~motorider_pin.control.loops.LOOPS`) with reference.py's actuators:
  with hands on the grips the steer demand is allocated to both arms' twelve muscles on
  their steer-equivalent moment arms ``R_i = sum_j r_ij s_j(q)`` of
  :class:`~motorider_pin.control.arms.ArmSteering` (the closures' steer map evaluated at
  the current state, in SX), whose tendon forces act on the elbows and the shoulders;
  massless arms act along their spring direction. It returns one torque per actuator
  channel (per loop; per arm joint, elbow and shoulder elevation, for the steer loop
  through the arms); a constant generalised-force map (``force_map``, n x channels) says
  where each acts;
* the manoeuvre's roll and speed references and disturbance, traced with a symbolic time;
* the recorded signals, with the Python path's names (per loop, per arm, per muscle),
  and the handlebar torque from the hand closures' reactions of the plant graph.

CVODES (BDF) integrates it with Newton's method on the exact derivatives of ``f``
(CasADi's automatic differentiation: the dense Jacobian, or its exact products with
vectors in GMRES for the biomechanical rider's ~100 states); no Python runs between output
times. Outputs are sampled as in the Python path: at each output time the holonomic
residual is recorded, the dependent coordinates are projected back (Newton, the Python
path's options), and the signals are evaluated on the projected state, all in one CasADi
call per block of :data:`BLOCK` output intervals. The integrator runs through a block
without a restart and restarts from the projected state at its end (``block=1`` restarts
at every output time as the Python path does; a BDF restart costs ~15 steps, which
dominated that path). Events are the Python path's: capsize, contact loss, integrator
failure and, for controlled runs, the
:class:`~motorider_pin.simulation.maneuvers.DivergenceRule` checked on the recorded steer rate and
roll error at the same output times, with the same ``status``, ``outcome`` and
``end_time``.

The set speed, the gains and the manoeuvre's numeric parameters are inputs ``p`` of the
functions, not constants of the graph, so one graph (and its C) serves every gains file,
schedule point, speed and manoeuvre value of a model and manoeuvre kind. With a C compiler
(``$CC`` or ``gcc``) the right-hand side and its derivative can run as compiled C
(:func:`jit_decision`: ``"auto"``, ``"on"``, ``"off"``), built once into a shared library
cached on disk (:func:`cache_dir`) under the hash of the serialized graph; without a
compiler the same graph runs in CasADi's virtual machine, 4-5x slower.
"""

from __future__ import annotations

import math
import os
import shutil
import sys
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import SimpleNamespace

import casadi as ca
import numpy as np

from motorider_pin.control.arms import ArmSteering, steer_actuators
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.control.loops import LOOPS, active_loops
from motorider_pin.control.neural import NeuralCommand, allocate_activations
from motorider_pin.dynamics.kkt import mechanical_energy
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.rider.groups import MuscleGroup, muscle_group
from motorider_pin.rider.muscles import ActivationDynamics
from motorider_pin.simulation.maneuvers import NotTraceableError
from motorider_pin.simulation.seat import seat_pair_map
from motorider_pin.tyres.laws import law_load, solve_dynamic_loads

__all__ = [
    "ClosedLoop",
    "build_closed_loop",
    "cache_dir",
    "compiler_available",
    "controller",
    "schur_plant",
]


class NotCompilableError(NotTraceableError):
    """The model has a massless coordinate (e.g. a radial tyre spring's travel, which the
    contact constraint alone decides): its mass matrix is singular, so the compiled plant's
    ``M = L^T D L`` reduction does not apply and the Python loop (QR on ``S^T M S``) runs."""


# ---------------------------------------------------------------------------- the plant
def _ltl(M: ca.SX) -> tuple[dict[tuple[int, int], ca.SX], list[ca.SX]]:
    """``M = L^T D L``: unit lower-triangular ``L`` (strict part, dict (i, j) -> entry) and
    the diagonal ``D``, eliminating from the last row up (no fill for a tree's mass matrix
    in depth-first order; any fill that does occur is kept, so the result is exact)."""
    n = M.shape[0]
    rr, cc = M.sparsity().get_triplet()
    H: dict[tuple[int, int], ca.SX] = {
        (i, j): x for i, j, x in zip(rr, cc, M.nonzeros(), strict=True) if j <= i
    }
    rows: list[list[int]] = [sorted(j for (r, j) in H if r == i and j < i) for i in range(n)]
    massless = [i for i in range(n) if (i, i) not in H or ca.is_equal(H[(i, i)], 0.0)]
    if massless:
        raise NotCompilableError(f"massless coordinate(s) {massless}: singular mass matrix")
    for k in range(n - 1, -1, -1):
        cols = rows[k]
        dk = H[(k, k)]
        for a, j in enumerate(cols):
            f = H[(k, j)] / dk
            for ll in cols[: a + 1]:  # l <= j, both in row k
                key = (j, ll)
                if key in H:
                    H[key] = H[key] - f * H[(k, ll)]
                else:  # fill-in
                    H[key] = -f * H[(k, ll)]
                    rows[j] = sorted([*rows[j], ll])
        for j in cols:
            H[(k, j)] = H[(k, j)] / dk
    L = {key: val for key, val in H.items() if key[0] != key[1]}
    return L, [H[(i, i)] for i in range(n)]


class _SparseLTL:
    """Sparse triangular solves with ``M = L^T D L`` (from :func:`_ltl`) on vectors held as
    ``{row: SX}`` (structural nonzeros only): ``L^-T b`` keeps the sparsity of ``b``'s
    ancestors in the tree, so a constraint row touching a hand costs the path to the root,
    not the whole tree."""

    def __init__(self, L: dict, D: list):
        self.L, self.D, n = L, D, len(D)
        self.below = [[] for _ in range(n)]  # column j: rows i > j with L[i, j]
        self.left = [[] for _ in range(n)]  # row i: columns j < i with L[i, j]
        for i, j in sorted(L):
            self.below[j].append(i)
            self.left[i].append(j)

    def lt_solve(self, b: dict) -> dict:
        """``y`` with ``L^T y = b`` (from the last row up)."""
        y: dict = {}
        for j in range(len(self.D) - 1, -1, -1):
            terms = [self.L[(i, j)] * y[i] for i in self.below[j] if i in y]
            if j in b or terms:
                y[j] = b.get(j, 0.0) - sum(terms)
        return y

    def l_solve(self, y: dict) -> dict:
        """``x`` with ``L x = y`` (from the first row down)."""
        x: dict = {}
        for i in range(len(self.D)):
            terms = [self.L[(i, j)] * x[j] for j in self.left[i] if j in x]
            if i in y or terms:
                x[i] = y.get(i, 0.0) - sum(terms)
        return x

    def scale(self, y: dict) -> dict:
        """``D^-1 y``."""
        return {i: val / self.D[i] for i, val in y.items()}


def _column(x: dict, n: int) -> ca.SX:
    out = ca.SX.zeros(n)
    for i, val in x.items():
        out[i] = val
    return out


def _spd_solve(C: list, r: ca.SX) -> ca.SX:
    """``C^-1 r`` for a symmetric positive definite ``C`` (its lower triangle, rows of SX)
    by ``C = L D L^T`` without pivoting (safe for SPD; a sixth of the operations of the QR
    that ``casadi.solve`` traces for a dense SX matrix)."""
    n = len(C)
    L = [[ca.SX(0)] * n for _ in range(n)]
    d = [ca.SX(0)] * n
    for j in range(n):
        d[j] = C[j][j] - sum((L[j][k] ** 2 * d[k] for k in range(j)), ca.SX(0))
        for i in range(j + 1, n):
            L[i][j] = (C[i][j] - sum((L[i][k] * L[j][k] * d[k] for k in range(j)),
                                     ca.SX(0))) / d[j]
    y = [ca.SX(0)] * n
    for i in range(n):
        y[i] = r[i] - sum((L[i][k] * y[k] for k in range(i)), ca.SX(0))
    x = [ca.SX(0)] * n
    for i in range(n - 1, -1, -1):
        x[i] = y[i] / d[i] - sum((L[k][i] * x[k] for k in range(i + 1, n)), ca.SX(0))
    return ca.vertcat(*x)


def schur_plant(rd: ReducedDynamics, q: ca.SX, u: ca.SX, tau: ca.SX,
                F: ca.SX) -> dict[str, ca.SX]:
    """The reduced equations of motion of ``rd`` as SX expressions, by another algorithm:
    the sparse Schur complement of the module docstring.

    It exists beside :class:`~motorider_pin.dynamics.reduced.ReducedDynamics` (QR on
    ``S^T M S``, an MX graph) for speed: the compiled loop is one SX graph, whose
    operations are its run time; the tree's ``M = L^T D L`` without fill and the small
    ``W^T D^-1 W`` system keep it sparse, where the dense QR that ``casadi.solve`` traces
    would not (:func:`_spd_solve`: a sixth of its operations). Both give the same
    accelerations and reactions (``tests/test_closed_loop.py``,
    ``tests/test_tyre_loads.py``).

    Parameters
    ----------
    rd : ReducedDynamics
        The model.
    q, u, tau, F : casadi.SX
        Coordinates [m, rad], independent speeds [m/s, rad/s], applied joint forces besides
        the passive elements [N, N m], tyre lateral forces [N] (empty for rigid rolling).

    Returns
    -------
    dict
        ``v`` (all speeds), ``udot`` (independent accelerations), ``Fdot`` (tyre lags, at
        the normal loads the Python path uses: static, or the state's reactions with
        :attr:`~motorider_pin.dynamics.reduced.ReducedDynamics.dynamic_loads`), ``reactions``
        (constraint forces in constraint-row order, as :attr:`ReducedDynamics.reactions`).
    """
    veh = rd.vehicle
    v, A = rd.traced_speeds(q, u)
    _, drift = rd.f_constraint(q, v)
    M = rd.f_mass(q)
    applied = (tau - ca.mtimes(ca.DM(veh.passive_stiffness), q - ca.DM(veh.q0))
               - ca.mtimes(ca.DM(veh.passive_damping), v) + ca.DM(veh.passive_preload))
    if rd.f_aero is not None:  # drag, lift and pitching moment of the set's aero group
        applied += rd.f_aero(q, v)
    nt = len(rd.tyres)
    laws, kin, gamma = list(rd.tyres.values()), None, []
    if nt:
        kin, maps = rd.f_tyre(q, v)
        gamma = [kin[3 * k + 2] for k in range(nt)]
        # With dynamic loads the moments are symbols first: the reactions are affine in them.
        m = (ca.SX.sym("m", nt) if rd.dynamic_loads
             else ca.vertcat(*(laws[k].moment(F[k], gamma[k]) for k in range(nt))))
        for k in range(nt):
            applied += maps[2 * k, :].T * F[k] + maps[2 * k + 1, :].T * m[k]
            if rd.slip:  # the longitudinal forces (ReducedDynamics._applied)
                applied += maps[2 * nt + k, :].T * F[nt + k]
    f = applied - rd.f_bias(q, v)
    # M^-1 = L^-1 D^-1 L^-T: with W = L^-T A^T (sparse), A M^-1 A^T = W^T D^-1 W, and the
    # accelerations are M^-1 (f + A^T lambda): one dense solve pair for the free motion, one
    # L^-1 for the constraint forces' share.
    ltl = _SparseLTL(*_ltl(M))
    n, nc = veh.nv, A.shape[0]
    rows, cols = A.sparsity().get_triplet()
    at = [{} for _ in range(nc)]  # columns of A^T
    for r, c, x in zip(rows, cols, A.nonzeros(), strict=True):
        at[r][c] = x
    W = [ltl.lt_solve(col) for col in at]
    C = [[sum((W[a][k] * W[b][k] / ltl.D[k] for k in W[a] if k in W[b]), ca.SX(0))
          for b in range(a + 1)] for a in range(nc)]  # lower triangle
    f_d = {i: f[i] for i in range(n)}
    a_free = _column(ltl.l_solve(ltl.scale(ltl.lt_solve(f_d))), n)
    lam = _spd_solve(C, -(ca.mtimes(A, a_free) + drift))
    w_lam: dict = {}
    for a in range(nc):
        for k, x in W[a].items():
            w_lam[k] = w_lam.get(k, 0.0) + x * lam[a]
    acc = a_free + _column(ltl.l_solve(ltl.scale(w_lam)), n)
    loads = rd.tyre_loads()
    if nt and rd.dynamic_loads:  # ReducedDynamics.dynamic_loads: the same loop, in SX
        normal = lam[rd.normal_rows]
        loads, moments = solve_dynamic_loads(
            ca.substitute(normal, m, ca.SX.zeros(nt)), ca.jacobian(normal, m), laws, F, gamma
        )
        lam, acc = ca.substitute([lam, acc], [m], [ca.vertcat(*moments)])
    return {"v": v, "udot": acc[rd.ind_v], "Fdot": _lags(rd, laws, kin, loads, F, gamma),
            "reactions": lam}


def _lags(rd: ReducedDynamics, laws: list, kin, loads, F, gamma) -> ca.SX:
    """The tyre force lags [N/s], as ReducedDynamics._tyre_lags: lateral, then (with
    :attr:`~ReducedDynamics.slip`) longitudinal."""
    nt = len(laws)
    lag, lag_x = [], []
    for k, tyre in enumerate(laws):
        v_lat, v_long = kin[3 * k], kin[3 * k + 1]
        load = law_load(loads[k])
        alpha = -ca.atan(v_lat / v_long)
        if rd.slip:
            Fx, steady = tyre.combined_forces(-kin[3 * nt + k] / v_long, alpha, gamma[k], load)
            lag_x.append(v_long / tyre.longitudinal_relaxation(load) * (Fx - F[nt + k]))
        else:
            steady = tyre.steady_force(alpha, gamma[k], load)
        lag.append(v_long / tyre.relaxation(load) * (steady - F[k]))
    return ca.vertcat(*lag, *lag_x)


# ----------------------------------------------------------------------- the controller
@dataclass(frozen=True)
class _Channel:
    """One actuator of a loop: a muscle group (or an ideal torque) on one coordinate, and
    where its torque acts (``direction``: generalised force per N m, shape (nv,))."""

    coordinate: str
    group: MuscleGroup | None  # None: the loop's demand as an ideal torque, no state
    direction: np.ndarray  # (nv,), or (nv, joints) for a multi-joint group


@dataclass(frozen=True)
class _Loop:
    name: str  # its row of the loop table (LOOPS): what it measures, its PID law
    coordinate: str
    channels: tuple[_Channel, ...]
    muscle: bool  # False: the groups' activations are states with zero rate (ideal mode)
    arms: ArmSteering | None = None  # steer demand -> the arm muscles (steer-equivalent)

    @property
    def group(self) -> MuscleGroup | None:
        """The loop's muscle group when it has exactly one (None otherwise)."""
        groups = [ch.group for ch in self.channels if ch.group is not None]
        return groups[0] if len(groups) == 1 else None

    @property
    def n_muscles(self) -> int:
        return sum(len(ch.group.actuators) for ch in self.channels if ch.group is not None)


def _unit(veh, coordinate: str) -> np.ndarray:
    d = np.zeros(veh.nv)
    d[veh.index(coordinate)] = 1.0
    return d


def _loops(rd: ReducedDynamics, maneuver, neural: bool) -> list[_Loop]:
    """The loops reference.py builds, from the loop table (:data:`~.control.loops.LOOPS`),
    with the same actuators: with ``neural`` and hands on the grips, the steer loop's arm
    muscles on the elbows and shoulders, one channel (:class:`~.control.arms.ArmSteering`);
    with ``neural`` and massless arms, the steer group acting along the arms' spring
    direction (:func:`~.control.arms.arm_element`); otherwise each loop's group (or ideal
    torque) on its coordinate. The actuators do not depend on the gains, which the
    controller reads as the graph's symbols."""
    veh = rd.vehicle
    arms, arm_dir = steer_actuators(rd, neural)
    out = []
    for loop, coord in active_loops(veh.q_names):
        channels: tuple[_Channel, ...]
        steer_arms = None
        if loop.muscle_group is None or not maneuver.controlled:
            channels = (_Channel(coord, None, _unit(veh, coord)),)
        elif loop.name == "steer" and arms is not None:  # one channel: both arms' muscles
            steer_arms = arms
            channels = (_Channel("arms", arms.group, arms.C.T),)
        else:
            direction = (arm_dir if loop.name == "steer" and arm_dir is not None
                         else _unit(veh, coord))
            channels = (_Channel(coord, muscle_group(loop.muscle_group, coordinate=coord),
                                 direction),)
        out.append(_Loop(loop.name, coord, channels, neural, steer_arms))
    return out


def controller(rd, loops: list[_Loop], maneuver, gains, speed, t, q, v, I, m):
    """The rider's controllers, neural command and speed controller as SX expressions, on
    the laws the Python loop evaluates numerically: what each loop measures and its PID
    (:meth:`~motorider_pin.control.loops.Loop.measure`, :meth:`~.control.loops.Loop.demand`),
    the arms' joint state and steer map (:class:`~motorider_pin.control.arms.ArmSteering`),
    the speed loop (:meth:`~motorider_pin.control.longitudinal.SpeedController.speed_loop`);
    the muscles in SX (:func:`_muscle_channel`).

    Returns ``(torques, longitudinal, dI, m_dot, signals)``: one torque per actuator channel
    of the loops, in loop order [N m or N] (one per loop, except the steer loop through the
    arms: one per arm joint, ``x`` of :class:`ArmSteering`), acting through
    :func:`force_map`; the drive and brake torques on the wheel joints (nv,) [N m]; integral
    rates; muscle state rates [1/s]; and the recorded signals (name -> SX scalar, the names
    of the Python path).
    """
    veh = rd.vehicle
    idx = {c: i for i, c in enumerate(veh.q_names)}
    phi, dphi = q[idx["roll"]], v[idx["roll"]]
    ref, dref = maneuver.roll_reference(t)
    signal_names = list(dict.fromkeys(LOOPS[lp.name].signal for lp in loops))
    dI = [None] * (len(signal_names) + 1)
    sig: dict[str, ca.SX] = {"roll_reference": ref, "roll_reference_rate": dref}
    torques, m_dots, off = [], [], 0
    for lp in loops:
        law = LOOPS[lp.name]
        j = signal_names.index(law.signal)
        measured = law.measure(ref, phi, dphi, q[idx[lp.coordinate]], v[idx[lp.coordinate]])
        demand, dI[j] = law.demand(gains, I[j], *measured)
        if not maneuver.controlled:
            demand = 0.0 * dI[j]
        sig[f"{lp.name}_demand"] = demand
        if lp.channels[0].group is None:  # an ideal torque (or force) on the coordinate
            sig[f"{lp.name}_delivered"] = demand
            torques.append(demand)
            continue
        delivered, acts, excs = 0.0, [], []
        for ch in lp.channels:
            nm = len(ch.group.actuators)
            torque, joint, a, u_ex, rates = _muscle_channel(lp, ch, demand, q, v, idx,
                                                            m[off : off + nm])
            off += nm
            m_dots += rates
            if lp.arms is not None:  # generalised forces on every joint crossed
                torques += joint
                sig.update(lp.arms.signals(joint, a))
            else:
                torques.append(torque)
            delivered = delivered + torque
            acts += a
            excs += u_ex
            for mu, a_i, u_i in zip(ch.group.muscle_names, a, u_ex, strict=True):
                sig[f"activation_{mu}"], sig[f"excitation_{mu}"] = a_i, u_i
        sig[f"{lp.name}_activation_mean"] = sum(acts) / len(acts)
        sig[f"{lp.name}_excitation_max"] = _max(excs)
        sig[f"{lp.name}_delivered"] = delivered
    longitudinal, dI[-1], speed_signals = SpeedController.of(rd, gains).speed_loop(
        veh, speed, maneuver.speed_reference(t), v, I[-1], maneuver.controlled)
    sig.update(speed_signals)
    return (ca.vertcat(*torques), longitudinal, ca.vertcat(*dI),
            ca.vertcat(*m_dots) if m_dots else ca.SX(0, 1), sig)


def _muscle_channel(lp: _Loop, ch: _Channel, demand, q, v, idx: dict, x):
    """One muscle channel of a loop in SX: the delivered (steer-equivalent) torque [N m or
    N], the joint torques (through the arms, else None), activations, excitations and the
    activation rates [1/s]; ideal mode (``lp.muscle`` False) delivers the demand, its
    activations held (zero rates)."""
    nm = len(ch.group.actuators)
    if lp.arms is not None:  # the arm joints' coordinates and the steer map
        qx, vx = lp.arms.joint_state(q, v)
        s = lp.arms.joint_gains(q)
        nj = qx.numel()
        qe, ve, w = ([y[j] for j in range(nj)] for y in (qx, vx, s))
    else:
        qe, ve, w = q[idx[ch.coordinate]], v[idx[ch.coordinate]], None
    ad = ActivationDynamics()
    amin = ad.minimum_activation
    a = [ca.fmin(ca.fmax(x[i], amin), 1.0) for i in range(nm)]
    if not lp.muscle:
        return demand, None, a, a, [0.0 * x[i] for i in range(nm)]
    G, P, Ft, r, _, rj = NeuralCommand(ch.group).muscle_terms(a, None, qe, ve, w)
    u_ex = ca.vertsplit(allocate_activations(G, demand - P, amin))
    rates = [ad.derivative(a[i], u_ex[i]) for i in range(nm)]
    torque = sum(r[i] * Ft[i] for i in range(nm))
    joint = ([sum(rj[i][j] * Ft[i] for i in range(nm)) for j in range(nj)]
             if lp.arms is not None else None)
    return torque, joint, a, u_ex, rates


def _max(xs):
    out = xs[0]
    for x in xs[1:]:
        out = ca.fmax(out, x)
    return out


def force_map(rd: ReducedDynamics, loops: list[_Loop]) -> np.ndarray:
    """Where each actuator channel's torque acts (the columns follow :func:`controller`'s
    torques): a unit vector on its coordinate, ``C^T`` of :class:`ArmSteering` for the
    steer loop through the arms (elbows and shoulder elevations,
    :meth:`ArmSteering.joint_forces`), or the massless arms' spring direction for their
    steer torque; shape (nv, channels). Constant: the state-dependent steer map is in the
    controller."""
    return np.column_stack([ch.direction for lp in loops for ch in lp.channels])


# ---------------------------------------------------------------------- the closed loop
@dataclass(eq=False)
class ClosedLoop:
    """The compiled closed loop of one model, manoeuvre kind and ``neural``, with the case
    (set speed, gains, manoeuvre parameters) as an input.

    Attributes
    ----------
    rhs : casadi.Function
        ``(t, z, p) -> dz/dt`` (SX), the state of
        :func:`motorider_pin.simulation.reference.simulate`.
    outputs : casadi.Function
        ``(t, z, p) -> (v, tau, signals, reactions, energy)`` at an output time.
    signal_names : tuple of str
        Rows of ``signals``.
    z0 : ndarray
        Initial state of the case, as the Python path builds it.
    sizes : dict
        ``n, nu, nt, n_int, n_muscle``.
    jit : bool
        Whether the right-hand side and its Jacobian are compiled C.
    newton : str
        ``"direct"`` (dense exact Jacobian) or ``"gmres"`` (exact Jacobian-vector products).
    parameter_names : tuple of str
        Rows of ``p``: ``speed`` [m/s], the gains (``ControlGains.gain_names``, SI), the
        manoeuvre's parameters (:attr:`~motorider_pin.simulation.maneuvers.Maneuver.parameters`,
        SI).
    p : ndarray
        The case's values of the parameters.
    """

    rd: ReducedDynamics
    rhs: ca.Function
    outputs: ca.Function
    signal_names: tuple[str, ...]
    z0: np.ndarray
    sizes: dict
    jit: bool
    _z: ca.SX
    _t: ca.SX
    _zdot: ca.SX

    newton: str
    parameter_names: tuple[str, ...]
    p: np.ndarray
    _maneuver: object  # the manoeuvre it was built for (its kind: factory, controlled)
    _p: ca.SX
    _integrators: dict = field(default_factory=dict)  # built integrators and records

    def for_case(self, maneuver, speed: float, gains) -> ClosedLoop:
        """The same graph (functions, compiled code, integrators shared) for another set
        speed [m/s], gains (a schedule evaluated at ``speed``) and values of the
        manoeuvre's parameters; the manoeuvre must be of the kind it was built for (the
        same registry factory, or the same object)."""
        built = self._maneuver
        if not (maneuver is built or (maneuver.factory is not None
                                      and maneuver.factory is built.factory
                                      and tuple(maneuver.parameters) == tuple(built.parameters)
                                      and maneuver.controlled == built.controlled)):
            raise ValueError(f"closed loop built for manoeuvre '{built.name}', not "
                             f"'{maneuver.name}' (another kind: build its own)")
        gains = gains.at(speed)
        values = {"speed": speed, **{g: getattr(gains, g) for g in type(gains).gain_names()},
                  **maneuver.parameters}
        p = np.array([float(values[k]) for k in self.parameter_names])
        z0 = initial_state(self.rd, maneuver, speed, self.sizes["n_int"],
                           self.sizes["n_muscle"], gains)
        return replace(self, z0=z0, p=p, _maneuver=maneuver)

    def record(self) -> ca.Function:
        """``(t, z, p) -> (projected z, residual, v, tau, signals, reactions, energy)`` at
        an output time (built once; compiled with :attr:`jit`)."""
        if "record" not in self._integrators:
            self._integrators["record"] = _record_function(self)
        return self._integrators["record"]

    def integrator(self, rtol: float, atol: float, outputs: int = 1) -> ca.Function:
        """CVODES (BDF) from ``t_k`` over ``outputs`` output intervals of length ``h``:
        ``(x0 = z(t_k), p = (t_k, h, *ClosedLoop.p)) -> xf = [z(t_k + h), ..., z(t_k +
        outputs h)]``.

        Time is scaled (``t = t_k + h s``, ``s`` in ``[0, outputs]``) so that one integrator
        serves every block of the run. Newton's method uses the exact derivatives of the
        right-hand side by CasADi's automatic differentiation of the SX graph: the dense
        Jacobian (:attr:`newton` ``"direct"``), or, for large states, its exact products
        with vectors in GMRES (``"gmres"``: the biomechanical rider's Jacobian costs ~50
        right-hand sides, a product ~3). With :attr:`jit` the right-hand side and its
        Jacobian (or forward derivative) are compiled C.
        """
        key = (rtol, atol, outputs)
        if key not in self._integrators:
            self._integrators[key] = self._integrator(rtol, atol, outputs)
        return self._integrators[key]

    def _integrator(self, rtol: float, atol: float, outputs: int) -> ca.Function:
        np_ = len(self.parameter_names)
        opts = {"abstol": atol, "reltol": rtol, "max_num_steps": MAX_STEPS,
                "disable_internal_warnings": True, "show_eval_warnings": False,
                "nonlin_conv_coeff": NEWTON_TEST}
        if self.newton == "gmres":
            opts.update({"newton_scheme": "gmres", "use_preconditioner": False})
        grid = np.arange(1.0, outputs + 0.5)
        f = (_compiled_or_none(self.rhs, "jacobian" if self.newton == "direct" else "forward")
             if self.jit else None)
        if f is not None:
            s, p, z = ca.MX.sym("s"), ca.MX.sym("p", 2 + np_), ca.MX.sym("z", self.z0.size)
            dae = {"x": z, "p": p, "t": s, "ode": p[1] * f(p[0] + p[1] * s, z, p[2:])}
        else:
            s, p, z = ca.SX.sym("s"), ca.SX.sym("p", 2 + np_), self._z
            ode = ca.substitute([self._zdot], [self._t, self._p], [p[0] + p[1] * s, p[2:]])[0]
            dae = {"x": z, "p": p, "t": s, "ode": p[1] * ode}
        return ca.integrator("closed_loop", "cvodes", dae, 0.0, grid, opts)


#: Environment variable naming the folder of compiled libraries (default: :func:`cache_dir`).
CACHE_ENV = "MOTORIDER_JIT_CACHE"

#: The C compiler's flags (part of a library's cache key): -O1 compiles the biomechanical
#: graph in a third of -O2's time and runs as fast (README, Performance).
CFLAGS = ("-O1", "-fPIC", "-shared")

#: ``jit="auto"`` compiles an uncached graph when the run's simulated time [s] times its
#: right-hand side's operations reaches this: about where gcc's one-off cost (12-31 s CPU)
#: equals what C saves on the run over the virtual machine (README, Performance: a corner
#: breaks even at ~65 s simulated for the biomechanical rider, 42 k operations, 2.7e6;
#: rigid rider 100 s with linear tyres, 0.9e6, 470 s rolling, 4.4e6); the library then
#: serves every later run of the graph.
JIT_PAYS_OFF = 3.0e6

_noted: set[str] = set()  # notes said once per process


class NoCompilerError(RuntimeError):
    """``jit="on"`` on a machine without a C compiler."""


def compiler() -> str | None:
    """The C compiler for the compiled closed loop: ``$CC`` if set, else ``gcc``, as found
    on the path (None: none)."""
    return shutil.which(os.environ.get("CC") or "gcc")


def compiler_available() -> bool:
    """Whether a C compiler (:func:`compiler`) is on the path."""
    return compiler() is not None


def _note_once(text: str) -> None:
    if text not in _noted:
        _noted.add(text)
        print(f"note: {text}", file=sys.stderr, flush=True)


def cache_dir() -> Path:
    """The folder of compiled libraries: ``$MOTORIDER_JIT_CACHE``, else
    ``$XDG_CACHE_HOME/motorider_pin/jit`` (``~/.cache/motorider_pin/jit``)."""
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "motorider_pin" / "jit"


def _library(f: ca.Function, derivative: str | None) -> Path:
    """Where the library of ``f`` (with its derivative) is cached: keyed by the hash of the
    serialized graph, the derivative, the compiler, its flags and CasADi's version."""
    import hashlib

    key = hashlib.sha256(f.serialize().encode())
    key.update(repr((derivative, compiler(), CFLAGS, ca.__version__)).encode())
    return cache_dir() / f"{f.name()}_{key.hexdigest()[:24]}.so"


def is_cached(f: ca.Function, derivative: str | None) -> bool:
    """Whether the compiled library of ``f`` is in the cache."""
    return _library(f, derivative).is_file()


def jit_decision(jit: bool | str, rhs: ca.Function, duration: float,
                 derivative: str = "forward") -> bool:
    """Whether to run the closed loop as compiled C: ``"off"`` (or False) never; ``"on"``
    (or True) always, :class:`NoCompilerError` without a compiler; ``"auto"`` when a
    compiler is present and the library is cached or the run pays for compiling it
    (``duration * rhs operations >= JIT_PAYS_OFF``); a run that would pay, without a
    compiler, says once per process (one line on stderr) that it takes the slower path."""
    mode = {True: "on", False: "off"}.get(jit, jit)
    if mode not in ("auto", "on", "off"):
        raise ValueError(f"jit must be 'auto', 'on' or 'off', not {jit!r}")
    if mode == "off":
        return False
    pays = duration * rhs.n_instructions() >= JIT_PAYS_OFF
    if not compiler_available():
        cc = os.environ.get("CC") or "gcc"
        if mode == "on":
            raise NoCompilerError(f"--jit on: no C compiler ('{cc}', from $CC or gcc) on the "
                                  "path; use --jit auto or off (CasADi's virtual machine)")
        if pays:
            _note_once(f"no C compiler ('{cc}') on the path: the closed loop runs in "
                       "CasADi's virtual machine (same results, 4-5x slower; see --jit)")
        return False
    return mode == "on" or pays or is_cached(rhs, derivative)


def _compiled(f: ca.Function, derivative: str | None) -> ca.Function:
    """``f`` and its ``"jacobian"`` or ``"forward"`` derivative (or none) as C, compiled once
    (:data:`CFLAGS`) into a shared library in :func:`cache_dir` (:func:`_library`'s key),
    written atomically; a library that does not load (a corrupt entry) is rebuilt, with a
    note. CasADi finds the derivative in the library by its name."""
    import subprocess
    import tempfile

    lib = _library(f, derivative)
    if lib.is_file():
        try:
            return ca.external(f.name(), str(lib))
        except RuntimeError:
            _note_once(f"corrupt cached library {lib}: rebuilt")
            lib.unlink(missing_ok=True)
    name = f.name()
    with tempfile.TemporaryDirectory() as tmp:
        cg = ca.CodeGenerator(f"{name}.c")
        cg.add(f)
        if derivative is not None:
            cg.add(f.jacobian() if derivative == "jacobian" else f.forward(1))
        cg.generate(tmp + os.sep)
        lib.parent.mkdir(parents=True, exist_ok=True)
        part = lib.with_suffix(f".{os.getpid()}.part")
        subprocess.run([compiler(), *CFLAGS, str(Path(tmp) / f"{name}.c"), "-o", str(part),
                        "-lm"], check=True, capture_output=True)
        os.replace(part, lib)  # atomic: concurrent builds never see half a library
    return ca.external(name, str(lib))


def _compiled_or_none(f: ca.Function, derivative: str | None) -> ca.Function | None:
    """:func:`_compiled`, or None with a note (once) if the compiler fails: the virtual
    machine runs that function instead."""
    import subprocess

    try:
        return _compiled(f, derivative)
    except subprocess.CalledProcessError as exc:
        lines = (exc.stderr or b"").decode(errors="replace").strip().splitlines()
        why = lines[-1] if lines else f"exit status {exc.returncode}"
    except OSError as exc:
        why = str(exc)
    _note_once(f"C compiler '{compiler()}' failed ({why}): the closed loop runs in CasADi's "
               "virtual machine")
    return None


#: CVODES steps allowed per integrator call (a block needs hundreds; a run that needs more
#: has failed, and says so quickly).
MAX_STEPS = 10000

#: CVODES's Newton convergence test coefficient (its default 0.1): the corrector stops at
#: this fraction of the local error test's tolerance; 0.3 takes 16 % fewer Newton
#: iterations and 10 % fewer Jacobian-vector products for the biomechanical corner, for
#: 5 % more steps.
NEWTON_TEST = 0.3

#: State size above which CVODES uses GMRES with exact Jacobian-vector products.
GMRES_ABOVE = 60


def build_closed_loop(rd: ReducedDynamics, maneuver, speed: float, gains, neural: bool = True,
                      jit: bool | str = False, newton: str | None = None,
                      duration: float = 0.0) -> ClosedLoop:
    """Build the closed loop's CasADi graph.

    The set speed, the gains (at that speed) and the manoeuvre's numeric parameters
    (:attr:`~motorider_pin.simulation.maneuvers.Maneuver.parameters`) are inputs ``p`` of the graph
    (:attr:`ClosedLoop.parameter_names`), not constants: the functions, their compiled C and
    the integrators serve every gains file, speed and parameter value of the model, rider,
    manoeuvre kind and ``neural`` (:meth:`ClosedLoop.for_case`). The graph is built once
    per ``rd`` and kept in its cache
    (:attr:`~motorider_pin.dynamics.reduced.PointCache.closed_loops`,
    with its integrators): a second call for another case of the same kind only moves it.

    Parameters
    ----------
    rd : ReducedDynamics
    maneuver : motorider_pin.simulation.maneuvers.Maneuver
        Its ``roll_reference`` and ``disturbance`` are called with a symbolic time (and
        symbolic parameters, :meth:`~motorider_pin.simulation.maneuvers.Maneuver.traced`); a
        manoeuvre whose functions cannot take one raises ``TypeError``.
    speed : float
        Forward speed [m/s] held by the throttle.
    gains : motorider_pin.control.gains.ControlGains
        A schedule in speed is evaluated at ``speed`` (``ControlGains.at``), as ``simulate``
        does.
    neural : bool
        Through the muscles (True) or ideal torques (False), as in ``simulate``.
    jit : bool or {"auto", "on", "off"}
        Compile the right-hand side and its derivative to C (:func:`jit_decision`: True is
        "on", False "off"); cached on disk (:func:`cache_dir`) by the hash of the graph, so
        the first build of a model's graph takes tens of seconds of gcc and later ones (any
        process, any gains, speed or parameter value) load the library. "on" without a
        compiler raises :class:`NoCompilerError`.
    newton : {"direct", "gmres"}, optional
        Newton's linear algebra in CVODES (see :meth:`ClosedLoop.integrator`); default
        ``"gmres"`` with ``jit`` or above :data:`GMRES_ABOVE` states, else ``"direct"``.
    duration : float
        The run's simulated time [s], for ``jit="auto"``'s rule.

    Raises
    ------
    NotTraceableError
        If the manoeuvre's functions do not accept a symbolic time.
    """
    # The graph depends on the model (rd), the manoeuvre's kind, the gains' names and
    # ``neural``, not on the case: built once per rd (its PointCache), as the C library is.
    kind = ((maneuver.factory, tuple(maneuver.parameters), maneuver.controlled)
            if maneuver.factory is not None else id(maneuver))
    built = rd.cache.closed_loops
    key = (kind, type(gains).gain_names(), bool(neural))
    if key not in built:
        built[key] = _build_graph(rd, maneuver, gains, neural)
    graph = built[key]
    use_c = jit_decision(jit, graph.rhs, duration, "jacobian" if newton == "direct" else "forward")
    if newton is None:  # compiled C: GMRES needs only the forward derivative, a third of the
        # dense Jacobian's code (gcc's time), at the same run time
        newton = "gmres" if use_c or graph.z0.size > GMRES_ABOVE else "direct"
    if newton not in ("direct", "gmres"):
        raise ValueError(f"newton must be 'direct' or 'gmres', not '{newton}'")
    if (key, use_c, newton) not in built:  # its own integrators (C or not, Newton's scheme)
        built[key, use_c, newton] = replace(graph, jit=use_c, newton=newton, _integrators={})
    return built[key, use_c, newton].for_case(maneuver, speed, gains)


def _build_graph(rd: ReducedDynamics, maneuver, gains, neural: bool) -> ClosedLoop:
    """The closed loop's graph (:func:`build_closed_loop`), before the choice of C and of
    Newton's scheme and without a case (zero parameters and initial state)."""
    veh = rd.vehicle
    n, nu, nt = veh.nv, len(rd.ind_v), rd.n_forces
    gain_names = type(gains).gain_names()
    names = ("speed", *gain_names, *maneuver.parameters)
    p = ca.SX.sym("p", len(names))
    sym = dict(zip(names, ca.vertsplit(p), strict=True))
    speed_s, gains_s = sym["speed"], SimpleNamespace(**{g: sym[g] for g in gain_names})
    loops = _loops(rd, maneuver, neural)
    n_int = len(dict.fromkeys(LOOPS[lp.name].signal for lp in loops)) + 1
    n_m = sum(lp.n_muscles for lp in loops)
    z = ca.SX.sym("z", n + nu + nt + n_int + n_m)
    t = ca.SX.sym("t")
    q, u = z[:n], z[n : n + nu]
    F = z[n + nu : n + nu + nt]
    I = z[n + nu + nt : n + nu + nt + n_int]
    m = z[n + nu + nt + n_int :]
    try:
        traced = maneuver.traced({k: sym[k] for k in maneuver.parameters})
        ref = traced.roll_reference(t), traced.speed_reference(t)
        seat_pair = seat_pair_map(rd) if traced.seat_force is not None else None
        dist, dist_sig = traced.forces(veh, t, q, seat_pair)
        del ref
    except Exception as exc:  # Python control flow on the time: not traceable
        raise NotTraceableError(f"manoeuvre '{maneuver.name}' cannot be traced symbolically: "
                        f"{exc}".splitlines()[0]) from None
    # Speeds first (they do not depend on the forces), then the controller, then the plant.
    v = rd.traced_speeds(q, u)[0]
    torques, longitudinal, dI, m_dot, sig = controller(rd, loops, traced, gains_s, speed_s,
                                                       t, q, v, I, m)
    tau = ca.mtimes(ca.DM(force_map(rd, loops)), torques) + dist + longitudinal
    sig.update(dist_sig)
    pl = schur_plant(rd, q, u, tau, F)
    # The handlebar torque the Python path records: through the grips' closure reactions
    # with hands on the grips, else the steer loop's delivered torque.
    arms = next((lp.arms for lp in loops if lp.arms is not None), None)
    handlebar = (arms.handlebar_torque(q, pl["reactions"]) if arms is not None
                 else sig.get("steer_delivered"))
    if handlebar is not None:
        sig["handlebar_torque"] = handlebar
    # One graph for repeated subexpressions: the speeds, constraint matrix and its solve are
    # traced by the controller, the plant and the arms' steer map (~25% fewer operations);
    # one pass for the right-hand side and the recorded outputs (a second costs ~0.5 s).
    signal_names = list(sig)
    zdot, *recorded = ca.cse([
        ca.vertcat(pl["v"], pl["udot"], pl["Fdot"], dI, m_dot),
        pl["v"], tau, ca.vertcat(*[ca.SX(sig[k]) for k in signal_names]), pl["reactions"],
        mechanical_energy(veh, q, pl["v"], rd)])
    rhs = ca.Function("closed_loop_rhs", [t, z, p], [zdot], ["t", "z", "p"], ["zdot"])
    outputs = ca.Function("closed_loop_outputs", [t, z, p], recorded, ["t", "z", "p"],
                          ["v", "tau", "signals", "reactions", "energy"])
    return ClosedLoop(rd, rhs, outputs, tuple(signal_names), np.zeros(z.numel()),
                      {"n": n, "nu": nu, "nt": nt, "n_int": n_int, "n_muscle": n_m},
                      False, z, t, zdot, "", names, np.zeros(len(names)), maneuver, p)


def initial_state(rd, maneuver, speed, n_int, n_muscle, gains) -> np.ndarray:
    """Straight running at ``speed`` on the equilibrium, as reference.py starts."""
    veh = rd.vehicle
    x0 = rd.equilibrium(speed)
    nl = len(rd.lin_q)
    q0 = veh.q0.copy()
    q0[rd.lin_q] = x0[:nl]
    q0[rd.dep_q] = np.asarray(rd.dependent(q0[rd.dep_q], q0)).ravel()
    u0 = rd.configuration(x0, speed)[1].copy()  # rolling at the speed (wheel spins)
    u0[list(veh.independent_speeds).index("roll")] = maneuver.initial_roll_rate
    muscles = np.full(n_muscle, ActivationDynamics().minimum_activation)
    I0 = np.zeros(n_int)  # the speed integral starts at the torque that holds the speed
    I0[-1] = SpeedController.of(rd, gains).initial_integral(rd.drive_torque(speed))
    return np.concatenate([q0, u0, np.zeros(rd.n_forces), I0, muscles])


# ------------------------------------------------------------------------------ the run
#: Output intervals integrated without a restart: every output is projected onto the
#: constraints for the record (residual recorded first), and the integrator restarts
#: from the projected state at the end of each block. 1 restarts at every output time,
#: as the Python path does.
BLOCK = 100


def run(rd: ReducedDynamics, maneuver, speed: float, duration: float, gains, neural: bool,
        output_step: float, roll_limit: float, rtol: float, atol: float,
        jit: bool | str = False, loop: ClosedLoop | None = None, block: int = BLOCK,
        stats: dict | None = None, divergence=None):
    """:func:`motorider_pin.simulation.reference.simulate` on the compiled closed loop.

    Same arguments, output and events (capsize, contact loss, failures, and with
    ``divergence``, a :class:`~motorider_pin.simulation.maneuvers.DivergenceRule`, a diverging
    controlled run, checked at the same output times on the same signals) as the Python
    path, with its ``status``, ``outcome`` and ``end_time``; ``jit`` is
    :func:`build_closed_loop`'s; ``loop`` reuses a built :class:`ClosedLoop` (of this case:
    :meth:`ClosedLoop.for_case`); ``block`` is :data:`BLOCK`. The
    right-hand-side evaluations of the run are in the result's
    ``signals["rhs_evaluations"]`` (cumulative at each output time); ``stats``, if given,
    receives CVODES's totals (steps, error-test and convergence failures, Newton
    iterations, Jacobian or Jacobian-product calls, their wall and CPU times [s]).
    """
    from tqdm import tqdm

    maneuver.check_speed(speed)
    duration, _ = maneuver.stop(speed, duration)
    veh = rd.vehicle
    cl = loop or build_closed_loop(rd, maneuver, speed, gains, neural, jit=jit,
                                  duration=duration)
    times = np.arange(0.0, duration + 0.5 * output_step, output_step)
    record = cl.record()
    first = [np.asarray(x) for x in record(0.0, cl.z0, cl.p)]
    first[0] = cl.z0[:, None]  # the initial state is recorded as given, like the Python path
    cols: list[list[np.ndarray]] = [[x] for x in first]
    evals = [0]
    status, completed, outcome = "completed", True, "completed"
    # Divergence watch (controlled runs only), on the Python path's signals and times.
    watch = divergence if maneuver.controlled else None
    per_window = max(1, round(watch.window / output_step)) if watch else 0
    picks = (veh.index("steer"), veh.index("roll"), cl.signal_names.index("roll_reference"),
             cl.signal_names.index("roll_reference_rate"))
    watched = [[x] for x in _watched_samples(first, *picks)]
    bar = tqdm(total=len(times) - 1, desc=f"simulate {maneuver.name}", unit="step",
               disable=None, leave=False)
    z = cl.z0.copy()
    k = 1
    blocks: dict[int, tuple[ca.Function, ca.Function]] = {}  # integrator, records
    # Restart at the manoeuvre's breakpoints (the output times at or after them).
    stops = sorted({math.ceil(b / output_step - 1e-9) for b in maneuver.breakpoints})
    while k < len(times):
        K = min(max(1, block), len(times) - k)
        K = min([K] + [s - k + 1 for s in stops if s >= k])
        # The status is "completed" here: a block that ends otherwise ends the run.
        outs, status, n_eval = _integrate_block(cl, record, blocks, rtol, atol, z,
                                                times[k - 1], output_step, K, stats)
        completed = status == "completed"
        outcome = "completed" if completed else "integrator_failure"
        zs = outs[0]
        m_ok = zs.shape[1]
        if watch:
            for buf, x in zip(watched, _watched_samples(outs, *picks), strict=True):
                buf.append(x)
        event = _block_event(veh, rd.normal_rows, times, k, zs, outs[5], m_ok, picks[1],
                             roll_limit, watch, per_window, watched)
        if event is not None:
            status, outcome, m_ok = event
            completed = False
        for buf, arr in zip(cols, outs, strict=True):
            buf.append(arr[:, :m_ok])
        evals += [evals[-1]] * (m_ok - 1) + [evals[-1] + n_eval] if m_ok else []
        bar.update(m_ok)
        if not completed:
            break
        z = zs[:, -1].copy()
        k += K
    bar.close()
    return _run_result(rd, cl, times, cols, evals, completed, status, outcome)


def _watched_samples(outs: list, steer: int, roll: int, i_ref: int, i_dref: int) -> tuple:
    """The divergence watch's samples of a block of records: steer angle [rad], roll
    reference minus roll [rad], roll-reference rate [rad/s]."""
    return outs[2][steer], outs[4][i_ref] - outs[0][roll], outs[4][i_dref]


def _integrate_block(cl: ClosedLoop, record, blocks: dict, rtol: float, atol: float,
                     z: np.ndarray, t0: float, h: float, K: int, stats: dict | None):
    """Integrate ``K`` output intervals of ``h`` [s] from ``z`` at ``t0`` [s] (the integrator
    and record map of ``K`` built once into ``blocks``): ``(records, status,
    right-hand-side evaluations)``; on a failure the intervals one by one, up to the
    failing one, with what failed as the status."""
    if K not in blocks:
        blocks[K] = (cl.integrator(rtol, atol, K), record.map(K))
    integ, rec = blocks[K]
    try:
        xf = integ(x0=z, p=[t0, h, *cl.p])["xf"]
        st = integ.stats()
        n_eval = int(st["nfevals"])
        if stats is not None:
            for key in _STATS:
                stats[key] = stats.get(key, 0) + st.get(key, 0)
        outs = [np.asarray(x) for x in rec(t0 + h * np.arange(1.0, K + 0.5), xf, cl.p)]
    except RuntimeError:  # find the failing interval and say what failed
        outs, status, n_eval = _single_steps(cl, record, blocks, rtol, atol, z, t0, h, K)
        return outs, status, n_eval
    return outs, "completed", n_eval


def _block_event(veh, normal_idx, times: np.ndarray, k: int, zs: np.ndarray,
                 lams: np.ndarray, m_ok: int, roll: int, roll_limit: float, watch,
                 per_window: int, watched: list):
    """The first event among a block's ``m_ok`` outputs (from output ``k``), in the Python
    path's order (before a later failure): ``(status, outcome, outputs kept)``, or None.
    Capsize is ``|roll| > roll_limit`` [rad], contact loss a normal load <= 0 [N]."""
    for j in range(m_ok):
        t1 = times[k + j]
        lost = [wc.name for wc, i in zip(veh.contacts, normal_idx, strict=True)
                if lams[i, j] <= 0.0]
        if abs(zs[roll, j]) > roll_limit:
            status = f"capsize at t = {t1:.3f} s (|roll| > {roll_limit} rad)"
            outcome = "capsize"
        elif lost:
            status = f"contact loss ({', '.join(lost)} wheel) at t = {t1:.3f} s"
            outcome = "contact_loss"
        elif watch and (k + j) % per_window == 0:
            cut = k + j + 1  # samples 0 .. k + j
            found = watch.check(per_window,
                                *(np.concatenate(w)[:cut] for w in watched[:2]),
                                np.concatenate(watched[2])[:cut] == 0.0)
            if not found:
                continue
            status, outcome = f"diverged at t = {t1:.3f} s: {found}", "diverged"
        else:
            continue
        return status, outcome, j + 1
    return None


def _run_result(rd: ReducedDynamics, cl: ClosedLoop, times: np.ndarray, cols: list,
                evals: list, completed: bool, status: str, outcome: str):
    """The :class:`~motorider_pin.simulation.result.SimulationResult` of the recorded
    blocks: states, speeds, torques [N m], energy [J], constraint residual, and the signals
    (normal loads and tyre forces [N], contact points [m], forward speed [m/s],
    right-hand-side evaluations)."""
    from motorider_pin.simulation.result import SimulationResult

    veh = rd.vehicle
    n, nu = cl.sizes["n"], cl.sizes["nu"]
    wheel = veh.index(veh.forward_speed_joint)
    normal_idx = rd.normal_rows
    Z, R, V, TAU, SIG, LAM, E = (np.hstack(b).T for b in cols)
    m = Z.shape[0]
    signals = {name: SIG[:, i] for i, name in enumerate(cl.signal_names)}
    for wc, i in zip(veh.contacts, normal_idx, strict=True):
        signals[f"{wc.name}_normal_load"] = LAM[:, i]
    for j, end in enumerate(rd.tyres):
        signals[f"{end}_lateral_force"] = Z[:, n + nu + j]
    forces = slice(n + nu, n + nu + rd.n_forces)
    # Contact points and forces, as the Python path records them (one call for all samples).
    signals.update(rd.contact_signals(Z[:, :n], LAM, Z[:, forces]))
    signals["forward_speed"] = V[:, wheel] / veh.forward_speed_scale
    signals["rhs_evaluations"] = np.asarray(evals[:m], dtype=float)
    return SimulationResult(
        t=times[:m], q=Z[:, :n].copy(), v=V, q_names=veh.q_names, tau=TAU, energy=E[:, 0].copy(),
        constraint_residual=R[:, 0].copy(), signals=signals, urdf=veh.urdf,
        road=veh.road.to_yaml() if veh.road else "",
        completed=completed, status=status, outcome=outcome, end_time=float(times[m - 1]),
    )


_STATS = ("nsteps", "nfevals", "netfails", "nncfails", "nniters", "nlinsetups", "n_call_jacF",
          "n_call_jtimesF", "t_wall_daeF", "t_wall_jacF", "t_wall_jtimesF", "t_proc_daeF",
          "t_proc_jacF", "t_proc_jtimesF")


def _record_function(cl: ClosedLoop) -> ca.Function:
    """At an output time ``(t, z, p)``: the residual, the projected state (the Python
    path's projection: Newton on the holonomic constraints for the dependent coordinates,
    with the options of :attr:`ReducedDynamics.dependent`, on an SX graph) and the recorded
    quantities."""
    rd, n = cl.rd, cl.sizes["n"]
    P = np.zeros((n, len(rd.dep_q)))
    P[rd.dep_q, range(len(rd.dep_q))] = 1.0
    qd_s, q_s = ca.SX.sym("qd", len(rd.dep_q)), ca.SX.sym("q", n)
    G = ca.Function("G", [qd_s, q_s],
                    [rd.f_holonomic(q_s - ca.mtimes(P, q_s[rd.dep_q]) + ca.mtimes(P, qd_s))])
    dependent = ca.rootfinder("dependent", "newton", G, {"abstol": 1e-14, "max_iter": 50})
    t, z, p = ca.MX.sym("t"), ca.MX.sym("z", cl.z0.size), ca.MX.sym("p", cl.p.size)
    q = z[:n]
    residual = ca.mmax(ca.fabs(rd.f_holonomic(q)))
    qp = q - ca.mtimes(P, q[rd.dep_q]) + ca.mtimes(P, dependent(q[rd.dep_q], q))
    zp = ca.vertcat(qp, z[n:])
    outputs = (_compiled_or_none(cl.outputs, None) if cl.jit else None) or cl.outputs
    v, tau, sig, lam, energy = outputs(t, zp, p)
    return ca.Function("record", [t, z, p], [zp, residual, v, tau, sig, lam, energy],
                       ["t", "z", "p"],
                       ["z_projected", "residual", "v", "tau", "signals", "reactions", "energy"])


def _reason(exc: Exception) -> str:
    """The informative last line of a CasADi error (e.g. CVode's return flag)."""
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    last = lines[-1] if lines else type(exc).__name__
    return last.split(": ", 1)[-1] if last.startswith(".../") else last


def _single_steps(cl, record, blocks, rtol, atol, z, t0, h, K):
    """Interval by interval up to the first failure: the records so far, status, rhs calls."""
    if 1 not in blocks:
        blocks[1] = (cl.integrator(rtol, atol, 1), record)
    integ = blocks[1][0]
    cols: list[list[np.ndarray]] = [[] for _ in range(7)]
    status, evals = "completed", 0
    for j in range(K):
        t = t0 + j * h
        try:
            zf = np.asarray(integ(x0=z, p=[t, h, *cl.p])["xf"]).ravel()
            evals += int(integ.stats()["nfevals"])
        except RuntimeError as exc:
            status = f"failed at t = {t:.4f} s: {_reason(exc)}"
            break
        try:
            outs = [np.asarray(x) for x in record(t + h, zf, cl.p)]
        except RuntimeError as exc:
            status = f"failed at t = {t + h:.4f} s: constraint projection: {_reason(exc)}"
            break
        z = outs[0].ravel()
        for buf, x in zip(cols, outs, strict=True):
            buf.append(x)
    arrays = [np.hstack(c) if c else np.zeros((record.size1_out(i), 0))
              for i, c in enumerate(cols)]
    return arrays, status, evals
