"""The rider's neural command: a torque demand on a coordinate becomes muscle excitations.

Seed paper, section 4.1 and Fig. 5-6: the controllers (Eq. 9-12) ask for a torque on a
rider coordinate; the rider produces it with muscles, so what is delivered lags the demand
(activation dynamics) and is bounded by what the muscles can do (force-length-velocity,
moment arms). :class:`NeuralCommand` models that for one
:class:`~motorider_pin.rider.groups.MuscleGroup`:

1. **allocation** (static optimisation, chosen over the "agonist only" ratio
   ``demand / (r F0 f_L f_V)`` because it shares the load among all agonists and handles
   antagonists at minimum activation and passive forces consistently): the target
   activations minimise ``sum a_i^2`` subject to ``sum_i G_i a_i + P = demand`` and
   ``a_min <= a_i <= 1``, with ``G_i = r_i F0_i f_L f_V cos(alpha_i)`` the active torque per
   unit activation and ``P`` the passive torque at the current state. The KKT conditions
   give ``a_i = clip(lambda G_i, a_min, 1)``; the torque is piecewise linear and monotone
   in ``lambda``, so ``lambda`` is found exactly between breakpoints. Beyond the muscles'
   capacity all agonists saturate at 1 (antagonists at ``a_min``).
2. the target activations are sent as **excitations**; activation dynamics lag them;
3. the **delivered torque** is ``sum_i r_i F_T,i`` from the current activations (and, for
   an elastic tendon, the current fibre lengths).

The state is ``x = [a_1..a_n]`` (rigid tendon) or ``[a_1..a_n, l_M,1..l_M,n]`` [-, m]
(elastic tendon). :meth:`NeuralCommand.derivative` is a pure function of
``(x, demand, q, qdot)`` returning ``dx/dt`` and the delivered torque, to be placed in a
larger ODE. ``mode="ideal_torque"`` delivers the demand exactly (no dynamics), for
comparison.

The laws of the rigid-tendon chain (:meth:`NeuralCommand.muscle_terms`,
:func:`allocate_activations`, and the activation dynamics and muscle curves they call) take
floats or CasADi symbols alike: the compiled closed loop
(:mod:`motorider_pin.simulation.closed_loop`) traces these same functions into its graph.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import casadi as ca
import numpy as np

from motorider_pin.rider.groups import MuscleGroup
from motorider_pin.rider.muscles import (
    ActivationDynamics,
    elastic_fiber_velocity,
    rigid_tendon_state,
)
from motorider_pin.rider.symbolic import is_symbolic, ops

__all__ = ["NeuralCommand", "NeuralOutput", "allocate_activations"]


def allocate_activations(
    gains: np.ndarray, target: float, minimum_activation: float
) -> np.ndarray:
    """Activations minimising ``sum a^2`` with ``gains @ a = target``, ``a_min <= a <= 1``.

    Parameters
    ----------
    gains : ndarray or sequence of CasADi symbols
        ``G_i``, torque per unit activation [N m], shape (n,).
    target : float or CasADi symbol
        Required active torque [N m].
    minimum_activation : float
        ``a_min`` [-].

    Returns
    -------
    ndarray or CasADi column
        ``a = clip(lambda G, a_min, 1)``, shape (n,); when ``target`` is out of reach, the
        bound-saturated activations closest to it (all agonists 1, antagonists ``a_min``).

    Notes
    -----
    The torque ``h(lambda) = G . a(lambda)`` is piecewise linear and nondecreasing, with
    kinks at the breakpoints ``a_min / G_i`` and ``1 / G_i``: ``lambda`` interpolates between
    the largest breakpoint with ``h <= target`` and the smallest with ``h > target``, or
    saturates at ``+-span`` beyond them. Masks instead of a sorted search, so that the same
    lines are a CasADi expression of symbolic gains and target (``G_i = 0`` gives
    breakpoints at 0, where ``h`` is flat: harmless).
    """
    symbolic = is_symbolic(target, *gains)
    G = ca.vertcat(*gains) if symbolic else np.asarray(gains, dtype=float)
    xp = ops(G)
    amin = float(minimum_activation)

    def clip(x):
        return xp.clip(x, amin, 1.0)

    # the branches not taken divide by zero (G_i = 0; h flat beyond the breakpoints)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = xp.where(G != 0.0, 1.0 / G, 0.0)
        breaks = xp.concatenate([amin * inv, inv])
        span = xp.max(xp.abs(breaks)) + 1.0
        lams = xp.concatenate([[-span], breaks, [span]])
        h = clip(xp.outer(lams, G)) @ G  # h(lambda_k), one row per breakpoint
        lo = xp.max(xp.where(h <= target, lams, -span))
        hi = xp.min(xp.where(h > target, lams, span))
        h_lo, h_hi = xp.dot(G, clip(lo * G)), xp.dot(G, clip(hi * G))
        lam = lo + (target - h_lo) * (hi - lo) / (h_hi - h_lo)
        lam = xp.where(target >= h[-1], span, xp.where(target <= h[0], -span, lam))
    return clip(lam * G)


@dataclass(frozen=True, eq=False)
class NeuralOutput:
    """One evaluation of the neural command.

    Attributes
    ----------
    state_derivative : ndarray
        ``dx/dt``, shape (state_size,) [1/s for activations, m/s for fibre lengths].
    delivered_torque : float
        Torque the muscles apply to the coordinate now [N m].
    demand : float
        The torque asked for [N m].
    excitation : ndarray
        Excitations sent, shape (n_muscles,).
    activation : ndarray
        Current activations (clamped to ``[a_min, 1]``), shape (n_muscles,).
    tendon_force : ndarray
        Tendon forces [N], shape (n_muscles,).
    capacity : tuple of float
        ``(min, max)`` torque the group could deliver at full/minimum activations now [N m].
    joint_torques : ndarray or None
        ``tau_j = sum_i r_ij F_T,i`` on the group's joints [N m], shape (joints,) (one
        joint: ``[delivered_torque]``); None in ``ideal_torque`` mode.
    """

    state_derivative: np.ndarray
    delivered_torque: float
    demand: float
    excitation: np.ndarray
    activation: np.ndarray
    tendon_force: np.ndarray
    capacity: tuple[float, float]
    joint_torques: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class NeuralCommand:
    """Torque demand -> excitations -> activations -> tendon forces -> delivered torque.

    Attributes
    ----------
    group : MuscleGroup
        The muscles and the coordinate they act on.
    tendon : {"rigid", "elastic"}
        Tendon model; elastic adds the fibre lengths to the state.
    mode : {"muscle", "ideal_torque"}
        ``"ideal_torque"`` delivers the demand exactly (state derivative zero), for
        comparison.
    activation_dynamics : ActivationDynamics
        Time constants and minimum activation (default OpenSim's 10 ms / 40 ms / 0.01).
    """

    group: MuscleGroup
    tendon: Literal["rigid", "elastic"] = "rigid"
    mode: Literal["muscle", "ideal_torque"] = "muscle"
    activation_dynamics: ActivationDynamics = field(default_factory=ActivationDynamics)

    def __post_init__(self) -> None:
        if self.tendon not in ("rigid", "elastic"):
            raise ValueError(f"tendon must be 'rigid' or 'elastic', not '{self.tendon}'")
        if self.mode not in ("muscle", "ideal_torque"):
            raise ValueError(f"mode must be 'muscle' or 'ideal_torque', not '{self.mode}'")

    @property
    def n_muscles(self) -> int:
        """Number of muscles."""
        return len(self.group.actuators)

    @property
    def state_size(self) -> int:
        """Length of the state vector: ``n`` (rigid) or ``2 n`` (elastic)."""
        return self.n_muscles * (2 if self.tendon == "elastic" else 1)

    def initial_state(self, q: float, activation: float | np.ndarray | None = None) -> np.ndarray:
        """A resting state at ``q``: activations (default ``a_min``), fibres in equilibrium.

        Parameters
        ----------
        q : float
            Coordinate value.
        activation : float or ndarray, optional
            Initial activations (clamped to ``[a_min, 1]``).

        Returns
        -------
        ndarray
            Shape (state_size,); the elastic fibre lengths solve the isometric equilibrium.
        """
        a = self.activation_dynamics.clamp(
            self.activation_dynamics.minimum_activation if activation is None else activation
        ) * np.ones(self.n_muscles)
        if self.tendon == "rigid":
            return a
        lm = [act.equilibrium_fiber_length(float(ai), q)
              for act, ai in zip(self.group.actuators, a, strict=True)]
        return np.concatenate([a, lm])

    def _split(self, state: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        x = np.asarray(state, dtype=float)
        if x.shape != (self.state_size,):
            raise ValueError(f"state must have shape ({self.state_size},), got {x.shape}")
        n = self.n_muscles
        a = self.activation_dynamics.clamp(x[:n])
        return a, (x[n:] if self.tendon == "elastic" else None)

    def muscle_terms(self, a, lm, q, qdot, weights=None) -> tuple:
        """Active gains ``G`` [N m], passive torque ``P`` [N m], tendon forces [N], the moment
        arms ``R_i = r_i . w`` on the demand's coordinate [m] (``r_i`` on the group's joints
        ``q`` for a multi-joint group, weighted by ``weights`` = ``dq/d(coordinate)``),
        ``dl_M/dt`` [m/s], and the per-joint moment arms ``r`` (n, joints) [m].

        Rigid tendon (``lm`` None): the activations ``a``, ``q``, ``qdot`` and ``weights`` may
        be CasADi symbols (a multi-joint group's as lists over its joints); the terms are then
        lists of expressions (``r`` a list of per-joint lists) and ``P`` an expression.
        """
        qd = (list(qdot) if isinstance(qdot, list | tuple) else
              [qdot] if is_symbolic(qdot) else list(np.atleast_1d(np.asarray(qdot, dtype=float))))
        w = [1.0] * len(qd) if weights is None else list(weights)
        qs = list(q) if isinstance(q, list | tuple) else [q]
        symbolic = is_symbolic(*a, *qs, *qd, *w)
        G, P, F, R, r = [], 0.0, [], [], []
        vel = np.zeros(self.n_muscles)
        for k, act in enumerate(self.group.actuators):
            length, rk = act.path.length_and_moment_arm(q)
            rk = list(rk) if isinstance(rk, list | np.ndarray) else [rk]
            R.append(sum(x * y for x, y in zip(rk, w, strict=True)))
            F0 = act.muscle.max_isometric_force
            if lm is None:
                lengthening = -sum(x * y for x, y in zip(rk, qd, strict=True))
                st = rigid_tendon_state(act.muscle, a[k] if symbolic else float(a[k]), length,
                                        lengthening, act.curves)
                fv = st.force_velocity
            else:
                vel[k], st = elastic_fiber_velocity(act.muscle, float(a[k]), float(lm[k]),
                                                    length, act.curves)
                fv = 1.0  # quasi-static allocation gain (exact in steady state)
            G.append(R[k] * F0 * st.active_force_length * fv * st.cos_pennation)
            P = P + R[k] * F0 * st.passive_force_length * st.cos_pennation
            F.append(st.tendon_force)
            r.append(rk)
        if symbolic:
            return G, P, F, R, [0.0] * len(G), r
        return np.array(G), float(P), np.array(F), np.array(R), vel, np.array(r)

    def derivative(self, state: np.ndarray, demand: float, q, qdot,
                   weights=None) -> NeuralOutput:
        """State derivative and delivered torque for a torque ``demand`` [N m] at ``(q, qdot)``.

        Parameters
        ----------
        state : ndarray
            ``[a_1..a_n]`` or ``[a_1..a_n, l_M,1..l_M,n]`` (see :attr:`state_size`).
        demand : float
            Torque asked for on the group's coordinate [N m].
        q, qdot : float or ndarray
            Coordinate [rad] and its rate [rad/s]; for a multi-joint group
            (:attr:`MuscleGroup.joints`), the joint coordinates and rates, shape (joints,).
        weights : ndarray, optional
            Multi-joint group: ``dq_j / d(coordinate)`` [rad/rad], shape (joints,), so that
            the demand is on ``coordinate`` through the muscles' moment arms
            ``R_i = sum_j r_ij w_j`` (default: all 1).

        Returns
        -------
        NeuralOutput
        """
        a, lm = self._split(state)
        G, P, F, R, vel, r = self.muscle_terms(a, lm, q, qdot, weights)
        amin = self.activation_dynamics.minimum_activation
        capacity = (float(G @ np.where(G < 0, 1.0, amin)) + P,
                    float(G @ np.where(G > 0, 1.0, amin)) + P)
        if self.mode == "ideal_torque":
            return NeuralOutput(np.zeros(self.state_size), float(demand), float(demand),
                                a.copy(), a, F, capacity, None)
        u = allocate_activations(G, float(demand) - P, amin)
        dadt = self.activation_dynamics.derivative(a, u)
        dxdt = dadt if lm is None else np.concatenate([dadt, vel])
        return NeuralOutput(dxdt, float(R @ F), float(demand), u, a, F, capacity, r.T @ F)

    def delivered_torque(self, state: np.ndarray, q, qdot, weights=None) -> float:
        """Torque the muscles deliver at ``state`` and ``(q, qdot)`` [N m] (arguments as
        :meth:`derivative`)."""
        a, lm = self._split(state)
        _, _, F, R, _, _ = self.muscle_terms(a, lm, q, qdot, weights)
        return float(R @ F)
