"""Minimal-coordinate dynamics and exact linearisation, canonical matrices.

The reduced equations (Kane's form) are built on the CasADi twin of the vehicle's
``pinocchio.Model``:

* speeds ``v = S(q) u`` with ``u`` the independent speeds and ``S`` spanning the null space
  of the rolling constraints ``A(q) v = 0`` (dependent speeds ``v_d = -A_d^{-1} A_i u``);
* accelerations ``dv/dt = S du/dt + w`` with ``w_d = -A_d^{-1} (dA/dt) v``;
* ``(S^T M S) du/dt = S^T (tau - h(q, v) - M w)``;
* dependent coordinates (height, pitch) from the holonomic constraints by a CasADi
  ``rootfinder``, whose derivatives come from the implicit function theorem, so the
  Jacobians stay exact.

Linearising about straight upright running at speed ``V`` gives ``dx/dt = A x + B f``
with only the physical states (e.g. roll, steer and their rates for a bicycle): cyclic
coordinates (ground position, yaw, wheel angles) do not enter the dynamics, and the forward
speed decouples at linear order by mirror symmetry.
"""

from __future__ import annotations

import contextlib
import copy
import io
from dataclasses import dataclass, field
from types import SimpleNamespace

import casadi as ca
import numpy as np

from motorider_pin.errors import EquilibriumError
from motorider_pin.model.contact import (
    contact_height,
    contact_offset,
    deflected,
    radial_direction,
    surface_contact,
)
from motorider_pin.model.parametric import ParametricModel
from motorider_pin.model.twin import CasadiTwin
from motorider_pin.model.vehicle import Vehicle, passive_forces
from motorider_pin.params.schema import AERO_KEYS
from motorider_pin.params.sets import ParameterSet
from motorider_pin.params.validate import vehicle_parameters
from motorider_pin.tyres.laws import law_load, solve_dynamic_loads, tyre_models

__all__ = [
    "CanonicalMatrices",
    "IndexSets",
    "LinearModel",
    "PointCache",
    "ReducedDynamics",
]


def _selection(n: int, idx: list[int]) -> np.ndarray:
    """Columns of the n x n identity picked by ``idx``: maps a sub-vector into the full one."""
    P = np.zeros((n, len(idx)))
    P[idx, range(len(idx))] = 1.0
    return P


@dataclass(frozen=True)
class LinearModel:
    """Linear state space ``dx/dt = A x + B f`` about straight running at ``speed``.

    Attributes
    ----------
    A : numpy.ndarray, shape (n, n)
        State matrix [1/s and SI per state].
    B : numpy.ndarray, shape (n, m)
        Input matrix.
    states : tuple of str
        State names: coordinates [rad or m] then their rates (``<name>_rate``).
    inputs : tuple of str
        Input names (e.g. ``roll_torque``, ``steer_torque`` [N m]).
    speed : float
        Forward speed [m/s].
    """

    A: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    speed: float


@dataclass(frozen=True)
class CanonicalMatrices:
    """Second-order form ``M q'' + (C0 + V C1) q' + (g K0 + V K1 + V^2 K2) q = f``.

    For rolling-contact bicycles ``C0 = K1 = 0`` and these are Meijaard et al. (2007)'s
    ``M, C1, K0, K2`` (Eq. 5.3), here identified from the nonlinear model.

    Attributes
    ----------
    M : numpy.ndarray, shape (k, k)
        Mass matrix [kg m^2 for angles].
    C0, C1 : numpy.ndarray, shape (k, k)
        Speed-independent damping and damping per unit speed [N m s/rad, N m s^2/(rad m)].
    K0, K1, K2 : numpy.ndarray, shape (k, k)
        Stiffness per unit gravity, per unit speed, per unit speed squared.
    gravity : float
        g [m/s^2] (K0 is the speed-independent stiffness divided by g; g = 0 keeps it undivided).
    coordinates : tuple of str
        The coordinates q.
    """

    M: np.ndarray
    C0: np.ndarray
    C1: np.ndarray
    K0: np.ndarray
    K1: np.ndarray
    K2: np.ndarray
    gravity: float
    coordinates: tuple[str, ...]

    def state_matrices(self, speeds: np.ndarray) -> np.ndarray:
        """State matrices at each speed, shape (n_speeds, 2k, 2k)."""
        V = np.asarray(speeds, dtype=float).reshape(-1, 1, 1)
        g = self.gravity if self.gravity > 0 else 1.0
        Minv = np.linalg.inv(self.M)
        K = g * self.K0 + V * self.K1 + V**2 * self.K2
        C = self.C0 + V * self.C1
        k = self.M.shape[0]
        out = np.zeros((V.shape[0], 2 * k, 2 * k))
        out[:, :k, k:] = np.eye(k)
        out[:, k:, :k] = -Minv @ K
        out[:, k:, k:] = -Minv @ C
        return out


@dataclass(frozen=True)
class IndexSets:
    """Where the reduction's pieces sit in a vehicle's vectors (:attr:`ReducedDynamics.indices`).

    Attributes
    ----------
    dep_q : list of int
        Dependent coordinates (height, pitch, closures' joints), positions in ``q``.
    ind_v : list of int
        Independent speeds ``u``, positions in ``v``.
    dep_v : list of int
        The other speeds, positions in ``v``.
    lin_q : list of int
        The linear model's coordinates (:attr:`ReducedDynamics.coordinates`), in ``q``.
    lin_u : list of int
        The rate states: the linear coordinates' speeds, then free speeds of cyclic
        coordinates (lateral velocity and yaw rate with tyre forces), positions in ``u``.
    fwd_u : int
        The forward-speed joint's position in ``u`` (its speed is ``V`` times
        :attr:`Vehicle.forward_speed_scale`).
    inputs : list of int
        The joints of :attr:`Vehicle.inputs`, positions in ``v``.
    """

    dep_q: list[int]
    ind_v: list[int]
    dep_v: list[int]
    lin_q: list[int]
    lin_u: list[int]
    fwd_u: int
    inputs: list[int]

    @classmethod
    def of(cls, veh: Vehicle) -> IndexSets:
        """The index sets of a vehicle's coordinate roles.

        Raises
        ------
        ValueError
            If a coordinate is neither dependent, cyclic nor independent.
        """
        n = veh.nv
        ind_v = veh.indices(veh.independent_speeds)
        lin_q = [
            i
            for i in range(n)
            if veh.q_names[i] not in veh.dependent_coordinates + veh.cyclic_coordinates
        ]
        missing = [veh.q_names[i] for i in lin_q if i not in ind_v]
        if missing:
            raise ValueError(f"coordinates {missing} are neither dependent, cyclic nor independent")
        fwd_u = veh.independent_speeds.index(veh.forward_speed_joint)
        lin_u = [veh.independent_speeds.index(veh.q_names[i]) for i in lin_q]
        lin_u += [
            k for k in range(len(veh.independent_speeds)) if k not in lin_u and k != fwd_u
        ]
        return cls(
            dep_q=veh.indices(veh.dependent_coordinates),
            ind_v=ind_v,
            dep_v=[i for i in range(n) if i not in ind_v],
            lin_q=lin_q,
            lin_u=lin_u,
            fwd_u=fwd_u,
            inputs=veh.indices(list(veh.inputs.values())),
        )


@dataclass
class PointCache:
    """What a :class:`ReducedDynamics` computes once from its parameter values (one place;
    :meth:`ReducedDynamics.at` gives each point a fresh one, so nothing leaks between points).

    Attributes
    ----------
    equilibria : dict of float to numpy.ndarray
        Straight-running equilibrium states by speed.
    equilibrium_inputs : dict of float to numpy.ndarray
        The inputs held there (the steer torque on a banked road), by speed.
    at_equilibrium : dict of float to tuple
        ``(A, B)`` of the linear graph at each equilibrium (for :meth:`linearise`).
    equilibrium_guess : numpy.ndarray or None
        Newton's start (``at()``: the template's equilibrium).
    quadratic_checked : bool
        Whether the speed polynomial is known to hold (``at()``: checked on the template).
    speed_polynomial, canonical : tuple, CanonicalMatrices or None
        The results of :meth:`speed_polynomial` and :meth:`canonical`.
    speed_polynomial_error, canonical_error : str or None
        Why they do not exist (raised again as ``ValueError``).
    normal_loads : numpy.ndarray or None
        Static tyre normal loads [N].
    computing_loads : bool
        True while the normal loads are being computed.
    mode_labelling : dict
        Tracked branches, names and energy basis on the labelling grid, by grid.
    turn_equations : dict
        Steady-turn equations by kind (their graphs bind the point's numbers).
    bound : dict of str to casadi.Function
        The public graphs with the point's parameter values bound.
    closed_loops : dict
        The simulation's compiled closed loops (:func:`motorider_pin.simulation.closed_loop.
        build_closed_loop`), by manoeuvre kind, gains names and ``neural`` (and C, Newton).
    """

    equilibria: dict = field(default_factory=dict)
    equilibrium_inputs: dict = field(default_factory=dict)
    at_equilibrium: dict = field(default_factory=dict)
    equilibrium_guess: np.ndarray | None = None
    quadratic_checked: bool = False
    speed_polynomial: tuple | None = None
    speed_polynomial_error: str | None = None
    canonical: CanonicalMatrices | None = None
    canonical_error: str | None = None
    normal_loads: np.ndarray | None = None
    computing_loads: bool = False
    mode_labelling: dict = field(default_factory=dict)
    turn_equations: dict = field(default_factory=dict)
    bound: dict = field(default_factory=dict)
    closed_loops: dict = field(default_factory=dict)


@dataclass(eq=False)
class ReducedDynamics:
    """CasADi functions of a vehicle's minimal-coordinate dynamics.

    Parameters
    ----------
    vehicle : Vehicle
        The built vehicle; its coordinate roles define the reduction.
    parameters : ParametricModel, optional
        Build every graph once with the vehicle's parameter-dependent numbers (placements,
        inertias, axes, gravity, contact radii, passive elements, hand closures, tyre laws)
        as an input; :meth:`at` then gives the reduced dynamics at any parameter set of the
        same structure without building a model or a graph. The public functions
        (``udot``, ``f_constraint``...) keep their inputs: they are bound to this instance's
        parameter values.

    Notes
    -----
    The linear model holds the forward speed constant: a drive torque on the rear wheel
    (the throttle) does whatever keeps the wheel's spin rate at ``V / r_R``, which is the
    usual assumption of two-wheeler stability analyses. For the benchmark it is zero at
    linear order (the forward speed decouples); with suspension it is not.
    """

    vehicle: Vehicle
    parameters: ParametricModel | None = None
    twin: CasadiTwin = field(init=False)

    # The index sets under their short names (IndexSets).
    dep_q = property(lambda self: self.indices.dep_q, doc="IndexSets.dep_q")
    ind_v = property(lambda self: self.indices.ind_v, doc="IndexSets.ind_v")
    dep_v = property(lambda self: self.indices.dep_v, doc="IndexSets.dep_v")
    lin_q = property(lambda self: self.indices.lin_q, doc="IndexSets.lin_q")
    lin_u = property(lambda self: self.indices.lin_u, doc="IndexSets.lin_u")
    fwd_u = property(lambda self: self.indices.fwd_u, doc="IndexSets.fwd_u")
    input_idx = property(lambda self: self.indices.inputs, doc="IndexSets.inputs")

    def __post_init__(self) -> None:
        veh = self.vehicle
        par = self.parameters
        self._np = 0 if par is None else len(par.names)
        #: Numeric parameter vector of this instance (empty without parameters).
        self._p = np.zeros(0) if par is None else par.values(veh.parameters, veh.vp)
        self._graphs: dict[str, ca.Function] = {}  # built once, shared by at()
        self.twin = CasadiTwin(veh.model, None if par is None else par.twin_parameters())
        #: Where the reduction's pieces sit in q, v and u.
        self.indices = IndexSets.of(veh)
        #: Per-point results, computed once.
        self.cache = PointCache()
        #: Longitudinal slip and force (option ``tyre_slip: combined``; :attr:`slip`).
        self.slip = veh.tyre != "rigid" and veh.tyre_slip == "combined"
        self.tyres = self._laws(veh) if veh.tyre != "rigid" else {}
        self._build_graphs()

    def _laws(self, veh: Vehicle, P: list | None = None) -> dict:
        """The vehicle's tyre laws, or with coefficients from the parameter input ``P``."""
        vp, par = veh.vp, self.parameters
        values = par.tyre_values(P[0]) if P else vp.tyres
        longitudinal = par.longitudinal_values(P[0]) if P else vp.tyres_longitudinal
        return tyre_models(veh.tyre, values, tir=vp.tyre_files,
                           longitudinal=longitudinal if self.slip else None)

    @property
    def n_forces(self) -> int:
        """Tyre force states: the lateral forces, then with :attr:`slip` the longitudinal."""
        return len(self.tyres) * (2 if self.slip else 1)

    @property
    def normal_rows(self) -> list[int]:
        """Each wheel's normal (world z) row among the constraint rows (rolling: x, y, z per
        wheel; lateral tyre forces: normal, longitudinal; with :attr:`slip`: normal)."""
        per, at = (3, 2) if not self.tyres else ((1, 0) if self.slip else (2, 0))
        return [per * k + at for k in range(len(self.vehicle.contacts))]

    # ------------------------------------------------------------------ symbolic pieces
    def _build_graphs(self) -> None:
        """The symbolic (SX) graphs of the model: the contact and closure constraint rows,
        the contact frames, the tyre kinematics, mass matrix, bias and aerodynamic forces,
        into :attr:`_graphs` (lengths [m], velocities [m/s], angles [rad])."""
        veh, twin, n, par = self.vehicle, self.twin, self.vehicle.nv, self.parameters
        q, v = ca.SX.sym("q", n), ca.SX.sym("v", n)
        P, pn = ([twin.parameters], ["p"]) if self._np else ([], [])
        placements = twin.joint_placements(q)
        velocities = twin.joint_velocities(q, v)
        vel_rows, holonomic, kinematics, force_maps = [], [], [], []
        slip_kin, slip_maps = [], []  # with longitudinal slip: the tangential rows' place
        frames = []  # per wheel: contact point [m] and rolling (heading) direction, world axes
        at_q0 = twin.joint_placements(veh.q0) if par is not None else None
        road = veh.road
        surface = road.surface if road is not None and road.has_surface else None
        for wc in veh.contacts if par is None else par.contacts():
            jid = veh.joint_id(wc.joint)
            R, p = placements[jid]
            lin, ang = velocities[jid]
            omega = R @ ang
            rows = (holonomic, vel_rows, kinematics, force_maps, slip_kin, slip_maps)
            if surface is not None:  # on the road's surface (contact.surface_contact)
                frames += self._surface_rows(q, v, R, p, R @ lin, omega, wc, surface, *rows)
            else:
                frames += self._flat_rows(q, v, R, p, lin, omega, wc, *rows)
        kinematics += slip_kin
        force_maps += slip_maps
        self._closure_rows(q, v, placements, at_q0, holonomic, vel_rows)
        self._constraint_graphs(q, v, P, pn, vel_rows, holonomic, frames)
        g = self._graphs
        if self.tyres:
            # Per wheel: lateral sliding velocity [m/s], forward speed [m/s], camber [rad];
            # and the maps of a lateral force and a normal moment to generalised forces;
            # with slip, then per wheel the longitudinal sliding velocity and its force's map.
            g["f_tyre"] = ca.Function(
                "tyre_kinematics",
                [q, v, *P],
                [ca.vertcat(*kinematics), ca.vertcat(*force_maps)],
                ["q", "v", *pn],
                ["kinematics", "maps"],
            )
        g["f_mass"] = ca.Function("M", [q, *P], [twin.crba(q)], ["q", *pn], ["M"])
        g["f_bias"] = ca.Function(
            "h", [q, v, *P], [twin.nonlinear_effects(q, v)], ["q", "v", *pn], ["h"]
        )
        if veh.vp.aero:
            aero = self._aero_forces(q, v, P[0] if P else None)
            g["f_aero"] = ca.Function("aero", [q, v, *P], [aero], ["q", "v", *pn], ["tau"])

    def _flat_rows(self, q, v, R, p, lin, omega, wc, holonomic, vel_rows, kinematics,
                   force_maps, slip_kin, slip_maps) -> list:
        """One wheel's rows on flat ground (SX), appended to the lists: the holonomic
        contact height [m], the contact point's velocity rows [m/s] (with tyres: normal,
        then heading unless slip makes it a slip velocity), and with tyres the lateral
        sliding velocity [m/s], forward speed [m/s], camber [rad] and their force maps.
        Returns the contact point [m] and the heading ``t`` (world axes)."""
        ez = ca.DM([0.0, 0.0, 1.0])
        off = ca.vertcat(*contact_offset(R, wc))
        a = R[:, 1]  # contact frame: heading t = normalised a x e_z, lateral e_z x t (left)
        norm = ca.sqrt(a[0] ** 2 + a[1] ** 2)
        t = ca.vertcat(a[1] / norm, -a[0] / norm, 0.0)
        frames = [p + off, t]
        vp = R @ lin + ca.cross(omega, off)
        if wc.tread is not None:  # radial tyre spring (contact.WheelContact.tread)
            it = self.vehicle.index(wc.tread)
            d = ca.vertcat(*radial_direction(R))
            vp = vp - ez * (q[it] * ca.cross(omega, d)[2] + v[it] * d[2])
            wc = deflected(wc, q[it])
            frames[0] = p + ca.vertcat(*contact_offset(R, wc))  # the deflected contact
        holonomic.append(contact_height(R, p[2], wc))
        if not self.tyres:
            vel_rows.append(vp)
            return frames
        lat = ca.vertcat(-t[1], t[0], 0.0)
        if self.slip:  # the tangential row becomes a slip velocity and its force's map
            vel_rows.append(vp[2])
            slip_kin.append(ca.dot(vp, t))
            slip_maps.append(ca.jacobian(ca.dot(vp, t), v))
        else:
            vel_rows.append(ca.vertcat(vp[2], ca.dot(vp, t)))
        kinematics += [ca.dot(vp, lat), ca.dot(R @ lin, t), -ca.asin(a[2])]
        force_maps += [ca.jacobian(ca.dot(vp, lat), v), ca.jacobian(ca.dot(omega, ez), v)]
        return frames

    def _closure_rows(self, q, v, placements, at_q0, holonomic, vel_rows) -> None:
        """The loop closures' rows (SX), appended to the lists: the points' gap [m] (and for
        a revolute closure the axis' two perpendicularity residuals) and its rate [m/s]."""
        veh, par = self.vehicle, self.parameters
        for cl in veh.closures:
            ja, jb = veh.joint_id(cl.joint_a), veh.joint_id(cl.joint_b)
            Ra, pa = placements[ja]
            Rb, pb = placements[jb]
            point_a, axis_a, point_b, perp_b = cl.point_a, cl.axis_a, cl.point_b, cl.perp_b
            if par is not None:  # the closure's local points from the parametric placements
                G, grip = par.closure(cl.name)
                (Ra0, pa0), (Rb0, pb0) = at_q0[ja], at_q0[jb]
                point_a, axis_a = Ra0.T @ (G - pa0), Ra0.T @ grip
                point_b = Rb0.T @ (G - pb0)
                perp_b = [Rb0.T @ ca.DM(row) for row in ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])]
            g = [(pa + Ra @ point_a) - (pb + Rb @ point_b)]
            if cl.kind == "revolute":
                axis = Ra @ axis_a
                g += [ca.dot(axis, Rb @ perp_b[k]) for k in range(2)]
            g = ca.vertcat(*g)
            holonomic.append(g)
            vel_rows.append(ca.jtimes(g, q, v))

    def _constraint_graphs(self, q, v, P, pn, vel_rows, holonomic, frames) -> None:
        """The constraint Jacobian and drift [m/s^2], the holonomic residual [m] and the
        contact frames (points [m], headings) as functions, into :attr:`_graphs`."""
        vp = ca.vertcat(*vel_rows)
        g = self._graphs
        g["f_constraint"] = ca.Function(
            "constraint",
            [q, v, *P],
            [ca.jacobian(vp, v), ca.jtimes(vp, q, v)],
            ["q", "v", *pn],
            ["A", "drift"],
        )
        g["f_holonomic"] = ca.Function(
            "holonomic", [q, *P], [ca.vertcat(*holonomic)], ["q", *pn], ["g"]
        )
        g["f_contact_frames"] = ca.Function(
            "contact_frames", [q, *P], [ca.horzcat(*frames[0::2]), ca.horzcat(*frames[1::2])],
            ["q", *pn], ["points", "headings"]
        )

    def _surface_rows(self, q, v, R, centre, v_centre, omega, wc, surface, holonomic,
                      vel_rows, kinematics, force_maps, slip_kin, slip_maps) -> list:
        """One wheel's rows on the road surface (SX), ordered like the flat ones: the
        holonomic gap along the surface normal; the normal row its exact rate (so the rows
        and the residual agree whatever the tyre's radial travel); the tangential rows the
        contact material point's velocity along the rolling direction ``t = a x n / |a x n|``
        and ``l = n x t`` in the tangent plane (the tyre's heading and lateral axes; with
        longitudinal slip the heading row becomes the slip velocity); camber
        ``-asin(a . n)``. Returns the contact point [m] and ``t`` (world axes)."""
        k, rho = wc.radius - wc.crown_radius, wc.crown_radius
        if wc.tread is None:
            off, gap, n = surface_contact(R, centre, k, rho, surface)
            point = centre + off
        else:  # deflected radially (contact.WheelContact.tread): the contact of the deflected
            # wheel; the tread rolls on the undeflected radius along the same direction d.
            delta = q[self.vehicle.index(wc.tread)]
            off, gap, n = surface_contact(R, centre, k - delta, rho, surface)
            point = centre + off
            off = off + delta * (off + rho * n) / (k - delta)
        holonomic.append(gap)
        a = R[:, 1]
        t = ca.cross(a, n)
        t = t / ca.norm_2(t)
        lat = ca.cross(n, t)
        vp = v_centre + ca.cross(omega, off)
        normal = ca.jtimes(gap, q, v)
        if not self.tyres:  # the flat rows' order: the normal row last (x, y, z there)
            vel_rows.append(ca.vertcat(ca.dot(vp, t), ca.dot(vp, lat), normal))
            return [point, t]
        if self.slip:
            vel_rows.append(normal)
            slip_kin.append(ca.dot(vp, t))
            slip_maps.append(ca.jacobian(ca.dot(vp, t), v))
        else:
            vel_rows.append(ca.vertcat(normal, ca.dot(vp, t)))
        kinematics += [ca.dot(vp, lat), ca.dot(v_centre, t), -ca.asin(ca.dot(a, n))]
        force_maps += [ca.jacobian(ca.dot(vp, lat), v), ca.jacobian(ca.dot(omega, n), v)]
        return [point, t]

    # ------------------------------------------------------------------ graphs and binding
    def _graph(self, name: str) -> ca.Function:
        """A graph (with the parameter vector as its last input when parametric), built once
        and shared by every :meth:`at` of this instance."""
        fun = self._graphs.get(name)
        if fun is None:
            fun = self._graphs[name] = getattr(self, f"_build_{name}")()
        return fun

    def _public(self, name: str) -> ca.Function:
        """A graph with this instance's parameter values bound (the graph itself without)."""
        if not self._np:
            return self._graph(name)
        fun = self.cache.bound.get(name)
        if fun is None:
            g = self._graph(name)
            ins = [ca.MX.sym(g.name_in(i), g.sparsity_in(i)) for i in range(g.n_in() - 1)]
            out = g.call([*ins, ca.DM(self._p)])
            fun = self.cache.bound[name] = ca.Function(
                g.name(), ins, out, g.name_in()[:-1], g.name_out()
            )
        return fun

    def _sym_p(self) -> list:
        """The parameter input of an MX graph under construction ([] without parameters)."""
        return [ca.MX.sym("p", self._np)] if self._np else []

    def _tyre_laws(self, P: list) -> dict:
        """Tyre laws: the vehicle's, or with coefficients from the parameter input."""
        if not P or not self.tyres:
            return self.tyres
        return self._laws(self.vehicle, P)

    def _passive(self, q, vfull, P: list):
        """Passive spring-damper forces ``-K (q - q0) - C v + preload`` [N m, N]
        (:func:`~motorider_pin.model.vehicle.passive_forces`)."""
        veh = self.vehicle
        if not P:
            return veh.passive_forces(q, vfull)
        K, C = self.parameters.passive(P[0])
        preload = 0.0
        rider = veh.vp.rider.coordinates if veh.vp.rider is not None else ()
        if rider:  # the rider joints' gravity load in the design posture, held
            mask = np.zeros(veh.nv)
            mask[veh.indices(list(rider))] = 1.0
            preload = mask * self._graph("f_bias")(veh.q0, np.zeros(veh.nv), *P)
        return passive_forces(K, C, preload, q, veh.q0, vfull)

    def _null_space(self, q, u, P: list):
        """The speeds of the rolling constraints ``A(q) v = 0`` from the independent ones:
        ``(A, S, v, w)`` with ``v = S u`` and ``dv/dt = S du/dt + w`` (MX)."""
        n = self.vehicle.nv
        f_constraint = self._graph("f_constraint")
        Pi, Pd = _selection(n, self.ind_v), _selection(n, self.dep_v)
        A, _ = f_constraint(q, ca.MX.zeros(n), *P)
        Ad, Ai = A @ Pd, A @ Pi
        S = Pi + Pd @ ca.solve(Ad, -Ai)
        vfull = S @ u
        _, drift = f_constraint(q, vfull, *P)
        w = Pd @ ca.solve(Ad, -drift)
        return A, S, vfull, w

    def _applied(self, q, vfull, tau, F, P: list, moments=None):
        """Applied generalised forces: ``tau``, the passive elements, the aerodynamic wrench
        and the tyres' lateral forces ``F`` with their aligning moments (MX): the laws' at
        the nominal load, or ``moments`` [N m] (per wheel) when given; with :attr:`slip`
        the longitudinal forces (the second half of ``F``) too."""
        applied = tau + self._passive(q, vfull, P) + self._aero(q, vfull, P)
        if self.tyres:
            nt = len(self.tyres)
            kin, maps = self._graph("f_tyre")(q, vfull, *P)
            for k, tyre in enumerate(self._tyre_laws(P).values()):
                moment = tyre.moment(F[k], kin[3 * k + 2]) if moments is None else moments[k]
                applied += maps[2 * k, :].T * F[k] + maps[2 * k + 1, :].T * moment
                if self.slip:
                    applied += maps[2 * nt + k, :].T * F[nt + k]
        return applied

    def _tyre_lags(self, q, vfull, F, Fz, P: list):
        """Tyre force lags ``(v_long / sigma) (F_ss(alpha, gamma, F_z) - F)`` with the slip
        angle ``alpha = -atan(v_lat / v_long)`` [N/s] (MX; empty without tyres); with
        :attr:`slip`, then the longitudinal ones ``(v_long / sigma_kappa) (F_x,ss - F_x)``
        with the slip ratio ``kappa = -v_slip / v_long`` (``v_slip``: the contact material
        point's velocity along the wheel heading) and the combined-slip laws."""
        if not self.tyres:
            return ca.MX(0, 1)
        nt = len(self.tyres)
        kin = self._graph("f_tyre")(q, vfull, *P)[0]
        lag, lag_x = [], []
        for k, tyre in enumerate(self._tyre_laws(P).values()):
            v_lat, v_long, gamma = kin[3 * k], kin[3 * k + 1], kin[3 * k + 2]
            load = law_load(Fz[k])
            alpha = -ca.atan(v_lat / v_long)
            if self.slip:
                Fx, steady = tyre.combined_forces(-kin[3 * nt + k] / v_long, alpha, gamma, load)
                lag_x.append(v_long / tyre.longitudinal_relaxation(load) * (Fx - F[nt + k]))
            else:
                steady = tyre.steady_force(alpha, gamma, load)
            lag.append(v_long / tyre.relaxation(load) * (steady - F[k]))
        return ca.vertcat(*lag, *lag_x)

    def _reduced(self, q, u, tau, F, P: list) -> dict:
        """The reduced equations' pieces at ``(q, u)`` (MX): ``S, v, w, M, applied, Mr,
        rhs``, ``udot`` (:attr:`udot`) and, with :attr:`dynamic_loads`, the normal loads
        ``Fz`` [N] the tyre laws read (else None)."""
        A, S, vfull, w = self._null_space(q, u, P)
        M = self._graph("f_mass")(q, *P)
        h = self._graph("f_bias")(q, vfull, *P)
        Mr = S.T @ M @ S
        Fz = None
        if self.dynamic_loads:
            nt = len(self.tyres)
            laws = list(self._tyre_laws(P).values())
            kin, maps = self._graph("f_tyre")(q, vfull, *P)
            base = self._applied(q, vfull, tau, F, P, moments=[0.0] * nt)
            # The reactions are affine in the applied forces: at zero moments, and per unit
            # moment about each contact normal (one factorisation of Mr and of A A^T).
            G = ca.horzcat(base - h - M @ w, *(maps[2 * k + 1, :].T for k in range(nt)))
            acc = S @ ca.solve(Mr, S.T @ G)
            resid = ca.horzcat(M @ (acc[:, 0] + w) + h - base, M @ acc[:, 1:] - G[:, 1:])
            lam = ca.solve(A @ A.T, A @ resid)
            rows = self.normal_rows
            gamma = [kin[3 * k + 2] for k in range(nt)]
            Fz, moments = solve_dynamic_loads(lam[rows, 0], lam[rows, 1:], laws, F, gamma)
            applied = base + sum(maps[2 * k + 1, :].T * moments[k] for k in range(nt))
        else:
            applied = self._applied(q, vfull, tau, F, P)
        rhs = S.T @ (applied - h - M @ w)
        return {"S": S, "v": vfull, "w": w, "M": M, "h": h, "applied": applied, "Mr": Mr,
                "rhs": rhs, "udot": ca.solve(Mr, rhs), "Fz": Fz}

    @property
    def dynamic_loads(self) -> bool:
        """Whether the tyre laws read the normal loads of the current state (option
        ``tyre_load: dynamic`` with the magic formula; the linear law reads no load).

        The loads are the contact reactions on the wheels' normal rows (world z), from
        ``M dv/dt + h = tau_applied + A^T lambda`` at the current state: load transfer by
        accelerations, turning, aerodynamics and, with radial tyre compliance, the tyre
        springs' force (the tread is massless and only the normal row acts on it, so the
        reaction is the spring-damper force over the cosine of the camber). The lateral
        forces are states, so the one algebraic loop is the aligning and twisting moment's:
        it reads the load and acts on the reactions. Those are affine in the moments,
        ``Fz = lambda_0 + J m(Fz)``, ``J`` the normal reactions per unit moment about each
        contact normal; :func:`~motorider_pin.tyres.laws.solve_dynamic_loads` solves that small
        system by Newton's method (exactly, in one step, when no moment reads the load: the
        fitted laws').
        """
        return self.vehicle.tyre == "magic_formula" and self.vehicle.tyre_load == "dynamic"

    def _symbols(self):
        """MX inputs of the reduced graphs: ``(q, u, tau, F, P, ins, names)`` with ``F`` the
        tyre forces (size 0 without tyres), ``P`` the parameter input ([] without
        parameters), ``ins`` = ``q, u, tau[, F], [p]`` and their names."""
        n, nt = self.vehicle.nv, self.n_forces
        q, u, tau = ca.MX.sym("q", n), ca.MX.sym("u", len(self.ind_v)), ca.MX.sym("tau", n)
        F, P = ca.MX.sym("F", nt), self._sym_p()
        ins = [q, u, tau, *([F] if nt else []), *P]
        names = ["q", "u", "tau", *(["F"] if nt else []), *(["p"] if P else [])]
        return q, u, tau, F, P, ins, names

    def _aero(self, q, vfull, P: list):
        """Aerodynamic generalised forces [N m, N] (:meth:`_aero_forces`): zero without an
        ``aero`` group."""
        if "f_aero" not in self._graphs:
            return ca.DM.zeros(self.vehicle.nv)
        return self._graphs["f_aero"](q, vfull, *P)

    def _aero_forces(self, q, v, par_symbols):
        """The aerodynamic wrench on the rear frame as generalised forces (SX).

        Drag ``-1/2 rho C_D A |v| v``, lift ``1/2 rho C_L A |v|^2`` (up) and the pitching
        moment ``1/2 rho C_M A l |v|^2`` (nose up, about the horizontal normal to ``v``) at
        the centre of pressure, a point of the rear frame; ``v`` is that point's horizontal
        velocity (still air). ``|v|`` is smoothed by 1e-9 m/s so that the graph is
        differentiable at rest.
        """
        veh, twin = self.vehicle, self.twin
        if par_symbols is not None:
            a = self.parameters.field("aero", par_symbols)
        else:
            a = [veh.vp.aero[k] for k in AERO_KEYS]
        rho, cd, cl, cm, x, z = (a[k] for k in range(6))
        jid = veh.joint_id("pitch")  # the rear frame's joint (origin: rear contact, design)
        R = twin.joint_placements(q)[jid][0]
        lin, ang = twin.joint_velocities(q, v)[jid]
        omega = R @ ang
        vc = R @ lin + ca.cross(omega, R @ ca.vertcat(x, 0.0, z))
        vx, vy = vc[0], vc[1]
        speed = ca.sqrt(vx * vx + vy * vy + 1e-18)
        h = 0.5 * rho
        force = ca.vertcat(-h * cd * speed * vx, -h * cd * speed * vy, h * cl * speed**2)
        moment = h * cm * speed * ca.vertcat(vy, -vx, 0.0)
        # Power F . v_c + M . omega is linear in v: its gradient is the generalised force.
        return ca.jacobian(vc, v).T @ force + ca.jacobian(omega, v).T @ moment

    @property
    def f_constraint(self) -> ca.Function:
        """``(q, v) -> (A, drift)``: constraint rows ``A(q) v = 0`` and ``(dA/dt) v``."""
        return self._public("f_constraint")

    @property
    def f_holonomic(self) -> ca.Function:
        """``q -> g``: holonomic constraint residuals [m, rad]."""
        return self._public("f_holonomic")

    @property
    def f_contact_frames(self) -> ca.Function:
        """``q -> (points, headings)``: each wheel's contact point [m] and unit rolling
        direction (the tyre's heading in the contact's tangent plane), world (road-frame)
        axes, one column per wheel (:attr:`Vehicle.contacts` order)."""
        return self._public("f_contact_frames")

    @property
    def f_tyre(self) -> ca.Function:
        """``(q, v) -> (kinematics, maps)``: tyre kinematics and force maps (tyre models)."""
        return self._public("f_tyre")

    @property
    def f_aero(self) -> ca.Function | None:
        """``(q, v) -> tau``: aerodynamic generalised forces [N m, N] (None without aero)."""
        return self._public("f_aero") if "f_aero" in self._graphs else None

    @property
    def f_mass(self) -> ca.Function:
        """``q -> M``: joint-space mass matrix."""
        return self._public("f_mass")

    @property
    def f_bias(self) -> ca.Function:
        """``(q, v) -> h``: Coriolis, centrifugal and gravity forces [N m, N]."""
        return self._public("f_bias")

    @property
    def udot(self) -> ca.Function:
        """``(q, u, tau[, F]) -> (du/dt, v, M_r, rhs)``: reduced dynamics (MX graph).

        ``tau`` are applied joint forces [N m, N] besides the passive elements, which are
        included; ``F`` the tyre lateral forces [N] (rear, front) of a tyre model, then
        with :attr:`slip` the longitudinal ones;
        ``M_r = S^T M S`` and ``rhs = S^T (tau + tau_p + tau_tyre - h - M w)``; with
        :attr:`dynamic_loads`, a fifth output ``Fz``: the normal loads [N] the laws read.
        """
        return self._public("udot")

    def _build_udot(self) -> ca.Function:
        q, u, tau, F, P, ins, names = self._symbols()
        r = self._reduced(q, u, tau, F, P)
        extra = [r["Fz"]] if self.dynamic_loads else []
        return ca.Function("udot", ins, [r["udot"], r["v"], r["Mr"], r["rhs"], *extra], names,
                           ["udot", "v", "Mr", "rhs", *(["Fz"] if extra else [])])

    @property
    def reactions(self) -> ca.Function:
        """``(q, u, tau[, F]) -> lambda``: constraint reactions [N, N m], constraint-row order.

        From ``M dv/dt + h = tau_applied + A^T lambda`` with the reduced accelerations: the
        force on each wheel at its contact (world x, y, z for rolling; normal and
        longitudinal with tyres; on a road surface heading, lateral and normal without
        tyres, normal and heading with them), then the loop closures' forces. On a road,
        "world" is the road frame.
        """
        return self._public("reactions")

    def _build_reactions(self) -> ca.Function:
        q, u, tau, F, P, ins, names = self._symbols()
        r = self._reduced(q, u, tau, F, P)
        A = self._graph("f_constraint")(q, r["v"], *P)[0]
        a = r["S"] @ r["udot"] + r["w"]  # all accelerations
        resid = r["M"] @ a + r["h"] - r["applied"]
        return ca.Function("reactions", ins, [ca.solve(A @ A.T, A @ resid)], names, ["lambda"])

    @property
    def ode(self) -> ca.Function:
        """``(q, u, tau, F, Fz) -> (v, du/dt, dF/dt)``: the nonlinear equations of motion in
        one call (simulation): speeds, reduced accelerations and tyre force lags
        ``(v_long / sigma) (F_ss - F)`` for normal loads ``Fz`` [N] (ignored with
        :attr:`dynamic_loads`: the laws read the current state's)."""
        return self._public("ode")

    def _build_ode(self) -> ca.Function:
        q, u, tau, F, P, ins, _ = self._symbols()
        Fz = ca.MX.sym("Fz", len(self.tyres))
        ud, vfull, *rest = self._graph("udot")(*ins)
        loads = rest[2] if self.dynamic_loads else Fz
        return ca.Function("ode", [q, u, tau, F, Fz, *P],
                           [vfull, ud, self._tyre_lags(q, vfull, F, loads, P)],
                           ["q", "u", "tau", "F", "Fz", *(["p"] if P else [])],
                           ["v", "udot", "Fdot"])

    @property
    def velocity(self) -> ca.Function:
        """``(q, u) -> v``: all speeds from the independent ones (``v = S(q) u``)."""
        return self._public("velocity")

    def _build_velocity(self) -> ca.Function:
        q, u, _, _, P, _, _ = self._symbols()
        return ca.Function("velocity", [q, u, *P], [self._null_space(q, u, P)[2]],
                           ["q", "u", *(["p"] if P else [])], ["v"])

    def traced_speeds(self, q: ca.SX, u: ca.SX) -> tuple[ca.SX, ca.SX]:
        """:attr:`velocity` traced in SX: all speeds ``v = S(q) u`` [m/s, rad/s] and the
        constraint matrix ``A(q)``, for SX ``q``, ``u``. :attr:`velocity` is an MX graph,
        which an SX graph cannot call; the compiled closed loop (one SX graph,
        :mod:`motorider_pin.simulation.closed_loop`) and the arms' steer map in it
        (:meth:`~motorider_pin.control.arms.ArmSteering.joint_gains`) trace the same solve
        of the dependent speeds, ``A_d v_d = -A_i u``, here."""
        n = self.vehicle.nv
        A, _ = self.f_constraint(q, ca.SX.zeros(n))
        v = ca.SX.zeros(n)
        v[self.ind_v] = u
        v[self.dep_v] = ca.solve(A[:, self.dep_v], -ca.mtimes(A[:, self.ind_v], u))
        return v, A

    @property
    def dependent(self) -> ca.Function:
        """``(q_guess_dep, q) -> q_dep``: dependent coordinates from the holonomic constraints."""
        return self._public("dependent")

    def _build_dependent(self) -> ca.Function:
        n = self.vehicle.nv
        qd, qp = ca.MX.sym("qd", len(self.dep_q)), ca.MX.sym("q", n)
        P = self._sym_p()
        Pd = _selection(n, self.dep_q)
        qfull = qp - Pd @ (Pd.T @ qp) + Pd @ qd
        G = ca.Function("G", [qd, qp, *P], [self._graph("f_holonomic")(qfull, *P)])
        return ca.rootfinder("dependent", "newton", G, {"abstol": 1e-14, "max_iter": 50})

    # ------------------------------------------------------------------ linearisation
    @property
    def states(self) -> tuple[str, ...]:
        """Names of the linear model's states: coordinates, their rates (``<name>_rate``),
        ``lateral_velocity`` and ``yaw_rate`` with tyre forces, then the tyre lateral forces
        (``rear_lateral_force``, ``front_lateral_force`` [N]). With :attr:`slip` also
        ``forward_velocity`` (in the heading frame) and ``front_wheel_rate``, deviations
        from ``V`` and ``V / r_F`` [m/s, rad/s], and the longitudinal forces
        (``rear_longitudinal_force``, ``front_longitudinal_force`` [N]) last."""
        special = {"x": "forward_velocity", "y": "lateral_velocity", "yaw": "yaw_rate"}
        speeds = [self.vehicle.independent_speeds[k] for k in self.lin_u]
        rates = [special.get(c, f"{c}_rate") for c in speeds]
        forces = [f"{end}_lateral_force" for end in self.tyres]
        if self.slip:
            forces += [f"{end}_longitudinal_force" for end in self.tyres]
        return tuple(list(self.coordinates) + rates + forces)

    @property
    def coordinates(self) -> tuple[str, ...]:
        """Names of the linear model's coordinates."""
        return tuple(self.vehicle.q_names[i] for i in self.lin_q)

    def configuration(self, x, speed=0.0):
        """Full configuration and independent speeds of a linear state.

        Parameters
        ----------
        x : numpy.ndarray or casadi.MX, shape (n_states,)
            Linear state (:attr:`states`): coordinates as deviations from the reference
            configuration [rad, m], rates, tyre forces.
        speed : float or casadi.MX
            Forward speed V [m/s].

        Returns
        -------
        q : numpy.ndarray, shape (nq,)
            Configuration: the linear coordinates from ``x``, the dependent ones (height,
            pitch, closures) solved from the holonomic constraints, the cyclic ones at their
            reference values [m, rad].
        u : numpy.ndarray, shape (n_independent_speeds,)
            Independent speeds: the rate states from ``x``, the forward-speed joint (the rear
            wheel's spin) at ``V`` times :attr:`Vehicle.forward_speed_scale`, zero elsewhere.

        CasADi inputs give CasADi expressions (as the linear model builds them).
        """
        q, u = self._public("configuration")(x, speed)
        if isinstance(q, ca.DM):
            return np.asarray(q).ravel(), np.asarray(u).ravel()
        return q, u

    def _build_configuration(self) -> ca.Function:
        x, V, P = ca.MX.sym("x", len(self.states)), ca.MX.sym("V"), self._sym_p()
        return ca.Function("configuration", [x, V, *P], list(self._state_map(x, V, P)),
                           ["x", "V", *(["p"] if P else [])], ["q", "u"])

    def _state_map(self, x, V, P: list):
        """:meth:`configuration` as MX expressions."""
        veh = self.vehicle
        n, nl, nr, nu = veh.nv, len(self.lin_q), len(self.lin_u), len(self.ind_v)
        q_par = veh.q0 + _selection(n, self.lin_q) @ x[:nl]
        qd = self._graph("dependent")(veh.q0[self.dep_q], q_par, *P)
        Pdq = _selection(n, self.dep_q)
        q = q_par - Pdq @ (Pdq.T @ q_par) + Pdq @ qd
        e_fwd = np.zeros(nu)  # speed -> wheel spin
        if P:
            e_fwd[self.fwd_u] = 1.0
            spin = e_fwd * (self.parameters.forward_speed_scale(P[0]) * V)
        else:
            e_fwd[self.fwd_u] = veh.forward_speed_scale
            spin = e_fwd * V
        if self.slip:  # the free forward speed and front spin: deviations from rolling at V
            names = veh.independent_speeds
            r_front = (self.parameters.contacts(P[0]) if P else veh.contacts)[1].radius
            e_x, e_f = np.zeros(nu), np.zeros(nu)
            e_x[names.index("x")], e_f[names.index("front_wheel")] = 1.0, 1.0
            spin = spin + e_x * V + e_f * (V / r_front)
        return q, _selection(nu, self.lin_u) @ x[nl : nl + nr] + spin

    @property
    def linear_function(self) -> ca.Function:
        """The linear model's CasADi function, about any state and input (MX graph).

        ``(x, V, f, fq, Fz) -> (A, B, xdot, udot, fwd_coupling, Minv, drive)``, inputs and
        outputs by these names: state ``x`` (:attr:`states`), speed ``V`` [m/s] held by the
        rear-wheel drive torque ``drive`` [N m], inputs ``f`` (:attr:`Vehicle.inputs`),
        generalised forces ``fq`` on the coordinates, tyre normal loads ``Fz``
        (:meth:`tyre_loads`; ignored with :attr:`dynamic_loads`); ``A = dxdot/dx``,
        ``B = dxdot/df``, ``udot`` the free independent accelerations (wheel undriven),
        ``fwd_coupling`` their forward row's derivative in ``x``, ``Minv`` the coordinates'
        acceleration response to ``fq``.
        """
        return self._public("linear")

    def _core(self, *args):
        """``(A, B, xdot)`` of the linear graph, at this instance's parameter values."""
        self._graph("linear")
        return self._graphs["linear_core"](*args, *self._p_arg())

    def _p_arg(self) -> list:
        return [self._p] if self._np else []

    def _linear_terms(self) -> SimpleNamespace:
        """The linear model's symbols and state derivative (MX), speed held: what the
        linear graph and the equilibrium's Newton graph are built from."""
        veh = self.vehicle
        n, nl, nr, nt = veh.nv, len(self.lin_q), len(self.lin_u), len(self.tyres)
        nu = len(self.ind_v)
        x, V = ca.MX.sym("x", nl + nr + self.n_forces), ca.MX.sym("V")
        f_in = ca.MX.sym("f", len(self.input_idx))
        f_q = ca.MX.sym("fq", nl)  # generalised forces on the linear coordinates
        Fz = ca.MX.sym("Fz", nt)  # tyre normal loads [N] (magic formula)
        P = self._sym_p()
        q, u = self._state_map(x, V, P)
        tau = _selection(n, self.input_idx) @ f_in + _selection(n, self.lin_q) @ f_q
        F = x[nl + nr :]
        args = [q, u, tau, F] if nt else [q, u, tau]
        ud_free, vfull, Mr, rhs, *loads = self._graph("udot")(*args, *P)
        # Speed held: du_fwd/dt = 0, the drive torque T on the rear wheel is the unknown.
        others = [k for k in range(nu) if k != self.fwd_u]
        # A drive torque T on the wheel joint enters the reduced equations as S^T e_wheel T,
        # and S^T e_wheel is the unit vector of that joint's independent speed.
        s_T = np.zeros(nu)
        s_T[self.fwd_u] = 1.0
        sol = ca.solve(ca.horzcat(Mr[:, others], -s_T), rhs)
        ud = _selection(nu, others) @ sol[: nu - 1]
        drive = sol[nu - 1]
        qdot = x[nl : nl + nl]  # the linear coordinates' speeds lead the rate states
        rate_dot = [ud[k] for k in self.lin_u]
        names = veh.independent_speeds
        if "y" in names and self.lin_u.count(names.index("y")):
            # Lateral velocity in the heading frame (yaw is cyclic): d/dt (-sin psi xdot +
            # cos psi ydot) at psi = 0 is yddot - xdot psidot.
            j = self.lin_u.index(names.index("y"))
            yaw_rate = u[names.index("yaw")]
            rate_dot[j] = rate_dot[j] - vfull[veh.index("x")] * yaw_rate
        if self.slip:
            # Forward velocity in the heading frame: d/dt (cos psi xdot + sin psi ydot) at
            # psi = 0 is xddot + ydot psidot.
            j = self.lin_u.index(names.index("x"))
            rate_dot[j] = rate_dot[j] + vfull[veh.index("y")] * u[names.index("yaw")]
        parts = [qdot, ca.vertcat(*rate_dot)]
        if nt:
            parts.append(self._tyre_lags(q, vfull, F, loads[0] if loads else Fz, P))
        xdot = ca.vertcat(*parts)
        return SimpleNamespace(x=x, V=V, f_in=f_in, f_q=f_q, Fz=Fz, P=P, xdot=xdot, ud=ud,
                               ud_free=ud_free, Mr=Mr, s_T=s_T, drive=drive)

    def _build_linear_newton(self) -> ca.Function:
        """Newton's steps of :meth:`equilibrium`: ``(x, V, f, fq, Fz) -> (acc, d_acc, drive)``,
        the coordinate accelerations, their derivative in the coordinates only (forward mode)
        and the drive torque [N m] that holds ``V``: without the linear graph's Jacobians
        (on the biomechanical rider ~0.45 s to build instead of 2.5 s)."""
        e = self._linear_terms()
        nl, nr = len(self.lin_q), len(self.lin_u)
        acc = e.xdot[nl : nl + nr]
        d_acc = ca.jtimes(acc, e.x, _selection(e.x.numel(), list(range(nl))))
        return ca.Function("linear_newton", [e.x, e.V, e.f_in, e.f_q, e.Fz, *e.P],
                           [acc, d_acc, e.drive])

    def _build_linear(self) -> ca.Function:
        veh = self.vehicle
        nl, nr = len(self.lin_q), len(self.lin_u)
        e = self._linear_terms()
        x, V, f_in, f_q, Fz, P, xdot = e.x, e.V, e.f_in, e.f_q, e.Fz, e.P, e.xdot
        ud, ud_free, Mr, s_T, drive = e.ud, e.ud_free, e.Mr, e.s_T, e.drive
        A, B = ca.jacobian(xdot, x), ca.jacobian(xdot, f_in)
        Minv = ca.jacobian(ud[self.lin_u[:nl]], f_q)
        # What linearise and canonical need, without the other derivatives.
        self._graphs["linear_minv"] = ca.Function(
            "linear_minv", [x, V, f_in, f_q, Fz, *P], [Minv]
        )
        # Forward speed free: V a state, the drive torque T an input. Mr du/dt = rhs + s_T T
        # is affine in T, so the free rates are the held ones plus Mr^-1 s_T (T - drive).
        T = ca.MX.sym("T")
        g_T = ca.solve(Mr, s_T) * (T - drive)
        scale = self.parameters.forward_speed_scale(P[0]) if P else veh.forward_speed_scale
        rates = nl + nr
        e_rates = _selection(nl + nr + self.n_forces, list(range(nl, rates)))
        free = ca.vertcat(xdot + e_rates @ g_T[self.lin_u], g_T[self.fwd_u] / scale)
        xv = ca.vertcat(x, V)
        free_at = [ca.substitute(ca.jacobian(free, w), T, drive) for w in (xv, f_in, T)]
        self._graphs["linear_free"] = ca.Function(
            "linear_free", [x, V, f_in, f_q, Fz, *P], free_at,
            ["x", "V", "f", "fq", "Fz", *(["p"] if P else [])], ["A", "B", "b_drive"],
        )
        self._graphs["linear_core"] = ca.Function(
            "linear_core",
            [x, V, f_in, f_q, Fz, *P],
            [A, B, xdot],
            ["x", "V", "f", "fq", "Fz", *(["p"] if P else [])],
            ["A", "B", "xdot"],
        )
        return ca.Function(
            "linear",
            [x, V, f_in, f_q, Fz, *P],
            [
                A,
                B,
                xdot,
                ud_free,
                ca.jacobian(ud_free[self.fwd_u], x),
                Minv,
                drive,
            ],
            ["x", "V", "f", "fq", "Fz", *(["p"] if P else [])],
            ["A", "B", "xdot", "udot", "fwd_coupling", "Minv", "drive"],
        )

    @property
    def normal_loads(self) -> np.ndarray:
        """Static tyre normal loads at the straight-running equilibrium [N] (rear, front).

        Computed with Pinocchio's constrained dynamics at rest in the equilibrium posture
        (with parameters: from the constraint reactions at rest, the same equations without
        a Pinocchio model); the magic formula's peak force scales with them (load transfer
        is not modelled).
        """
        if self.cache.normal_loads is not None:
            return self.cache.normal_loads
        veh = self.vehicle
        q, _ = self.configuration(self.equilibrium(1.0))
        if self._np or (veh.road is not None and veh.road.has_surface):
            # At rest the reactions on the wheels' normal rows (first of each pair) carry
            # the weight; the lateral forces are zero at the equilibrium.
            nf = self.n_forces
            args = [q, np.zeros(len(self.ind_v)), np.zeros(veh.nv), np.zeros(nf),
                    *self._p_arg()]
            lam = np.asarray(self._graph("reactions")(*args)).ravel()
            loads = lam[self.normal_rows].copy()
        else:
            from motorider_pin.dynamics.kkt import constrained_forward_dynamics

            # At rest the rolling constraints' tangential reactions vanish: only normal loads.
            res = constrained_forward_dynamics(veh, q, np.zeros(veh.nv), np.zeros(veh.nv))
            loads = res.contact_forces[:, 2].copy()
        self.cache.normal_loads = loads
        return loads

    def at(self, parameters: ParameterSet) -> ReducedDynamics:
        """The reduced dynamics at another parameter set, on the graphs built once.

        Parameters
        ----------
        parameters : ParameterSet
            A validated set of the same structure (options, groups) as the vehicle's.

        Returns
        -------
        ReducedDynamics
            Its ``vehicle`` is the template's with the point's ``parameters``, ``vp``,
            contacts, forward-speed scale and passive matrices; ``model`` and ``urdf`` stay
            the template's (same joint tree and roles).

        Raises
        ------
        ValueError
            Without parameters, or if the point's description has another structure.
        """
        par = self.parameters
        if par is None:
            raise ValueError("ReducedDynamics.at needs parameters (ReducedDynamics(v, par))")
        vp = vehicle_parameters(parameters, check=False)
        new = copy.copy(self)  # graphs (_graphs) shared
        new._p = par.values(parameters, vp)
        # A fresh cache; Newton starts from the template's equilibrium, and the template's
        # speed-polynomial check holds.
        new.cache = PointCache(
            equilibrium_guess=self.equilibrium(0.0 if not self.tyres else 1.0),
            quadratic_checked=self._is_quadratic(),
        )
        new.vehicle = par.point_vehicle(parameters, vp)
        if new.tyres:
            new.tyres = new._laws(new.vehicle)
        return new

    def _eval(self, x: np.ndarray | None, speed: float, f: np.ndarray | None = None):
        nl = len(self.lin_q)
        if x is None:
            x, f = self.equilibrium(speed), self.equilibrium_inputs(speed)
        f = np.zeros(len(self.input_idx)) if f is None else f
        g = self._graph("linear")  # at this instance's parameter values, no binding needed
        out = g(x, speed, f, np.zeros(nl), self.tyre_loads(), *self._p_arg())
        return {name: np.asarray(v) for name, v in zip(g.name_out(), out, strict=True)}

    def contact_signals(self, q: np.ndarray, lam: np.ndarray, F: np.ndarray) -> dict:
        """Each wheel's contact at a state, or at each of a run's samples, for the run file
        (SI).

        ``{wheel}_contact_x``, ``_contact_y``, ``_contact_z`` [m]: the contact point in the
        road frame (``_contact_z`` is the road's height under the wheel: 0 on a plane);
        ``{wheel}_longitudinal_force`` [N]: the ground's force on the tyre along its heading
        (forward positive: drive; negative: braking), from the rolling reaction or, with
        longitudinal slip, the force state; with rigid rolling also
        ``{wheel}_lateral_force`` [N] (to the tyre's left), the lateral reaction (tyre
        models keep theirs as states). ``lam``: :attr:`reactions` [N]; ``F``: the tyre
        force states (empty without tyres). The normal loads are recorded by the caller.
        One state (1-D arguments) gives floats; ``m`` samples (rows of 2-D arguments, one
        call of :attr:`f_contact_frames` mapped over them) give arrays of length ``m``.
        """
        single = np.ndim(q) == 1
        q, lam = np.atleast_2d(q), np.atleast_2d(lam)
        F = np.asarray(F, dtype=float).reshape(q.shape[0], -1)
        m, nw = q.shape[0], len(self.vehicle.contacts)
        frames = self.f_contact_frames if m == 1 else self.f_contact_frames.map(m)
        # The mapped outputs are the samples' (3, nw) blocks side by side: [i, s * nw + k].
        points, headings = (np.asarray(a).reshape(3, m, nw) for a in frames(q.T))
        road = self.vehicle.road
        on_surface = road is not None and road.has_surface
        nt = len(self.tyres)
        out: dict = {}
        for k, wc in enumerate(self.vehicle.contacts):
            for axis, value in zip("xyz", points[:, :, k], strict=True):
                out[f"{wc.name}_contact_{axis}"] = value
            t = headings[:, :, k]
            if not self.tyres:  # rows x, y, z (world) on a plane; t, l, n on a surface
                rows = lam[:, 3 * k : 3 * k + 3].T
                long, lat = (rows[0], rows[1]) if on_surface else (
                    rows[0] * t[0] + rows[1] * t[1], rows[1] * t[0] - rows[0] * t[1])
                out[f"{wc.name}_lateral_force"] = lat
            else:
                long = F[:, nt + k] if self.slip else lam[:, 2 * k + 1]
            out[f"{wc.name}_longitudinal_force"] = long
        if single:
            return {key: float(np.asarray(v).ravel()[0]) for key, v in out.items()}
        return {key: np.array(v, dtype=float) for key, v in out.items()}

    def tyre_loads(self) -> np.ndarray:
        """Normal loads fed to the tyre laws [N] (the ``Fz`` of :attr:`linear_function` and
        :attr:`ode`): the static loads (:attr:`normal_loads`); empty without tyres.

        While they are being computed (the equilibrium they need has zero tyre forces, which
        no load changes), and for the linear law, which does not read them, a placeholder of
        1 N stands in.
        """
        if not self.tyres:
            return np.zeros(0)
        if self.vehicle.tyre == "linear":  # its law does not read the load: skip the solve
            return np.ones(len(self.tyres))
        cache = self.cache
        if cache.normal_loads is not None or cache.computing_loads:
            return cache.normal_loads if cache.normal_loads is not None else np.ones(
                len(self.tyres))
        cache.computing_loads = True
        try:
            return self.normal_loads
        finally:
            cache.computing_loads = False

    _loads = tyre_loads  # reference.py's name for it

    def state_derivative(
        self, x: np.ndarray, speed: float, f: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Nonlinear reduced dynamics in the linear model's states, at constant speed.

        Parameters
        ----------
        x : numpy.ndarray, shape (n,)
            States :attr:`states`: coordinates as deviations from the reference configuration
            [rad, m], then rates; cyclic coordinates at their reference values.
        speed : float
            Forward speed [m/s], held by a drive torque on the rear wheel.
        f : numpy.ndarray, shape (m,), optional
            Inputs (:attr:`Vehicle.inputs`, N m or N); zero by default.

        Returns
        -------
        xdot : numpy.ndarray, shape (n,)
            State derivative.
        udot : numpy.ndarray, shape (n_independent_speeds,)
            All independent accelerations with the wheel free (no drive torque), including
            the forward-speed joint's.
        """
        out = self._eval(np.asarray(x, dtype=float), speed, f)
        return out["xdot"].ravel(), out["udot"].ravel()

    def equilibrium(self, speed: float = 0.0) -> np.ndarray:
        """Straight-running equilibrium state (suspension sag, rider posture) [m, rad].

        Newton's method on the coordinate accelerations, with the exact Jacobian; the lateral
        coordinates stay zero by symmetry. On a banked road (:mod:`motorider_pin.model.road`) there
        is no symmetry: the straight run leans on the road and the rider holds a steer torque
        (:meth:`equilibrium_inputs`), solved with the turn equations' unknowns at zero yaw
        rate.

        Raises
        ------
        RuntimeError
            If Newton's method does not converge (the message says how far it got).
        """
        key = float(speed)
        cache = self.cache.equilibria
        if key in cache:
            return cache[key]
        nl = len(self.lin_q)
        start = self.cache.equilibrium_guess  # at(): the template's equilibrium
        if start is None:
            start = np.zeros(len(self.states))
        f0, fq = np.zeros(len(self.input_idx)), np.zeros(nl)
        loads = self.tyre_loads()
        road = self.vehicle.road
        if road is not None and road.bank != 0.0:
            x, f0 = self._banked(speed, start, loads)
            if not self.cache.computing_loads:  # solved with placeholder loads otherwise
                self.cache.equilibrium_inputs[key] = f0
                cache[key] = x
            return x
        x = self._equilibrium_start(key) if cache else start.copy()
        res, best, prev, floor = np.inf, x.copy(), np.inf, 0.0
        newton = self._graph("linear_newton")
        for k in range(30):
            try:  # CasADi prints a failed rootfinder's inputs: kept out of the one-line error
                with contextlib.redirect_stderr(io.StringIO()):
                    acc, jac, _ = newton(x, speed, f0, fq, loads, *self._p_arg())
            except RuntimeError:  # the rootfinder of the dependent coordinates failed
                raise EquilibriumError(
                    f"{self.vehicle.name}: static equilibrium not found at {speed:g} m/s:"
                    f" Newton step {k} left the configurations where the wheels can touch"
                    f" the ground (best residual {res:.3g} m/s^2 or rad/s^2)"
                ) from None
            acc, jac = np.asarray(acc).ravel(), np.asarray(jac)
            r = float(np.abs(acc).max())
            if r < res:
                res, best = r, x.copy()
            # The accelerations' round-off floor: eps times the largest stiffness term
            # (|J| |x|), which a stiff rider (joint stiffness x 1e4) raises to ~1e-8.
            floor = 8.0 * np.finfo(float).eps * np.abs(jac).max() * max(np.abs(x).max(), 1e-3)
            # Near the floor a step that does not reduce the residual ends the iteration
            # (the best point is kept).
            if r < max(1e-11, floor) or (r < max(1e-9, floor) and r >= prev):
                break
            prev = r
            step = np.linalg.lstsq(jac, acc, rcond=None)[0]
            x[:nl] -= step
            if np.abs(step).max() < 1e-15 * (1.0 + np.abs(x[:nl]).max()):
                break
        x = best
        if res > max(1e-8, 16.0 * floor):
            raise EquilibriumError(
                f"{self.vehicle.name}: static equilibrium not found at {speed:g} m/s: residual"
                f" {res:.3g} m/s^2 or rad/s^2 after 30 Newton steps (round-off floor"
                f" {floor:.2g})"
            )
        cache[key] = x
        return x

    def _equilibrium_start(self, speed: float) -> np.ndarray:
        """Newton's start at ``speed`` from the equilibria already solved: in-plane straight
        running depends on speed only through aerodynamic lift and drag (V^2), so the two
        nearest, extrapolated linearly in V^2 (up to three of their spacings away), else the
        nearest."""
        cache = self.cache.equilibria
        near = sorted(cache, key=lambda v: abs(v - speed))[:2]
        x = cache[near[0]].copy()
        if len(near) == 2 and abs(near[1] ** 2 - near[0] ** 2) > 0.0:
            t = (speed**2 - near[0] ** 2) / (near[1] ** 2 - near[0] ** 2)
            if abs(t) <= 3.0:
                x += t * (cache[near[1]] - cache[near[0]])
        return x

    def drive_torque(self, speed: float) -> float:
        """Rear-wheel drive torque that holds ``speed`` [m/s] at the straight-running
        equilibrium [N m] (zero on level ground; ``m g sin(theta) r_R`` up a slope)."""
        x, f = self.equilibrium(speed), self.equilibrium_inputs(speed)
        out = self._graph("linear_newton")(x, speed, f, np.zeros(len(self.lin_q)),
                                           self.tyre_loads(), *self._p_arg())
        return float(out[2])

    def equilibrium_inputs(self, speed: float = 0.0) -> np.ndarray:
        """Inputs held at the straight-running equilibrium (:attr:`Vehicle.inputs` order) [N m,
        N]: zero, but for the steer torque on a banked road."""
        self.equilibrium(speed)
        f = self.cache.equilibrium_inputs.get(float(speed))
        return np.zeros(len(self.input_idx)) if f is None else f

    def _banked(self, speed: float, start: np.ndarray, loads: np.ndarray):
        """The straight run on a banked road at ``speed`` [m/s]: ``(x, inputs)``.

        Newton starts from the solved speed nearest ``speed``, else upright in the world
        (roll = -bank, where a knife edge balances the bank's lateral gravity); when it
        fails (tyres: from far away it can run away), from the run at half the speed,
        continued. At rest (rigid rolling) "straight" (zero yaw rate) holds for any steer:
        the limit V -> 0, the run at 1 m/s (its posture and torques do not depend on speed
        with rigid rolling), checked at rest.
        """
        nl = len(self.lin_q)
        if speed == 0.0 and not self.tyres:
            x, f = self._banked(1.0, start, loads)
            xdot = np.asarray(self._core(x, 0.0, f, np.zeros(nl), loads)[2]).ravel()
            res = float(np.abs(xdot[nl:]).max())
            if res > 1e-8:
                raise RuntimeError(f"static equilibrium on the banked road: residual {res:.3g}")
            return x, f
        known = self.cache.equilibria
        if known:
            near = min(known, key=lambda v: abs(v - speed))
            x, f = known[near], self.cache.equilibrium_inputs[near]
        else:
            x, f = start.copy(), np.zeros(len(self.input_idx))
            x[self.coordinates.index("roll")] = -self.vehicle.road.bank
        try:
            return self._banked_equilibrium(x, f, speed, loads)
        except RuntimeError:
            if speed <= 1.0 or (known and abs(near - speed) <= 0.5 * speed):
                raise
        self.equilibrium(0.5 * speed)  # cached: the next start
        return self._banked(speed, start, loads)

    def _banked_equilibrium(self, x: np.ndarray, f: np.ndarray, speed: float,
                            loads: np.ndarray):
        """Straight running on a banked road from ``(x, f)``: Newton's method with the exact
        Jacobian on the rate and tyre-lag rows and ``yaw_rate = 0``, for the coordinates, the
        free rates (lateral velocity, yaw rate with tyres), the tyre forces and the steer
        torque (the steady-turn equations of :mod:`motorider_pin.stability.turning` at infinite
        radius)."""
        nl, nr, nt = len(self.lin_q), len(self.lin_u), len(self.tyres)
        fn = self._graph("straight")
        steer = list(self.vehicle.inputs).index("steer_torque")
        idx = list(range(nl)) + list(range(2 * nl, nl + nr + nt))
        x, f = x.copy(), f.copy()
        # Tyre-lag rows [N/s] weighed as force errors per unit load and speed.
        scale = np.ones(nr + nt + 1)
        scale[nr : nr + nt] = 1.0 / (np.maximum(loads, 1.0) * max(speed, 1.0))

        def evaluate(x, f):
            try:
                r, Jx, Jf = (np.asarray(v) for v in fn(x, speed, f, loads, *self._p_arg()))
            except RuntimeError:  # the dependent coordinates not found: too far a step
                return np.inf, None, None
            r = r.ravel()
            return float(np.linalg.norm(r * scale)), r, np.column_stack([Jx[:, idx],
                                                                         Jf[:, steer]])

        res, r, J = evaluate(x, f)
        for _ in range(40):
            if res < 1e-11 or r is None:
                break
            step = np.linalg.solve(J, r)
            # Backtracking: halve the step until the scaled residual's 2-norm falls (10
            # times; Newton's full step from upright can run away with tyres).
            for _ in range(11):
                xt, ft = x.copy(), f.copy()
                xt[idx] -= step[:-1]
                ft[steer] -= step[-1]
                trial = evaluate(xt, ft)
                if trial[0] < res or trial[0] < 1e-11:
                    break
                step = 0.5 * step
            if not trial[0] < res:
                break  # the rounding floor, or no descent
            x, f, (res, r, J) = xt, ft, trial
        if res > 1e-8:
            raise RuntimeError(
                f"straight run on the banked road not found: scaled residual {res:.3g} after"
                " Newton's method (40 steps at most, with backtracking)"
            )
        return x, f

    def _build_straight(self) -> ca.Function:
        veh = self.vehicle
        nl, nt = len(self.lin_q), len(self.tyres)
        self._graph("linear")  # builds linear_core
        x, V = ca.MX.sym("x", len(self.states)), ca.MX.sym("V")
        f, Fz, P = ca.MX.sym("f", len(self.input_idx)), ca.MX.sym("Fz", nt), self._sym_p()
        A, B, xdot = self._graphs["linear_core"](x, V, f, ca.DM.zeros(nl), Fz, *P)
        q, u = self._state_map(x, V, P)
        yaw_rate = self._graph("velocity")(q, u, *P)[veh.index("yaw")]
        # The exact Jacobians: the linear graph's A and B, and the yaw rate's (cheap).
        return ca.Function("straight", [x, V, f, Fz, *P], [
            ca.vertcat(xdot[nl:], yaw_rate),
            ca.vertcat(A[nl:, :], ca.jacobian(yaw_rate, x)),
            ca.vertcat(B[nl:, :], ca.DM.zeros(1, B.shape[1])),
        ])

    def forward_speed_coupling(self, speed: float) -> np.ndarray:
        """Exact derivative of the free forward acceleration with respect to the linear states.

        Zero when the forward speed decouples from the linear model (mirror symmetry, no
        suspension); then holding it constant needs no drive torque at linear order.
        """
        return self._eval(None, speed)["fwd_coupling"].ravel()

    def equilibrium_residual(self, speed: float) -> np.ndarray:
        """Free reduced accelerations at the straight-running equilibrium [rad/s^2, m/s^2]."""
        return self._eval(None, speed)["udot"].ravel()

    def linearise(
        self, speed: float, x: np.ndarray | None = None, f: np.ndarray | None = None
    ) -> LinearModel:
        """Exact linearisation at ``speed`` [m/s], inputs held, speed held by the drive torque.

        About straight upright running by default, or about the state ``x`` (:attr:`states`)
        with inputs ``f`` (:attr:`Vehicle.inputs`; zero by default), e.g. a steady turn.
        """
        AB = None
        at_eq = x is None and f is None and not self.cache.computing_loads
        if x is None:
            x = self.equilibrium(speed)
            AB = self.cache.at_equilibrium.get(float(speed)) if at_eq else None
            f = self.equilibrium_inputs(speed) if f is None else f
        if AB is None:
            f = np.zeros(len(self.input_idx)) if f is None else f
            AB = self._core(x, speed, f, np.zeros(len(self.lin_q)), self.tyre_loads())[:2]
            if at_eq:
                self.cache.at_equilibrium[float(speed)] = AB
        A, B = AB[0], AB[1]
        return LinearModel(
            np.asarray(A), np.asarray(B), self.states, tuple(self.vehicle.inputs), float(speed)
        )

    def linearise_free_speed(
        self, speed: float, x: np.ndarray | None = None, f: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact linearisation with the forward speed free and the rear-wheel drive torque
        an input, about the state ``x`` (default: straight running, with its
        :meth:`equilibrium_inputs`) held by inputs ``f`` and the drive torque that holds
        ``speed`` [m/s].

        Returns ``(A, B, b)``: ``d(x, V)/dt = A d(x, V) + B df + b dT``, states
        :attr:`states` then the forward speed V [m/s], inputs :attr:`Vehicle.inputs`, ``b``
        the response to the drive torque T [N m]. Eliminating T by ``dV/dt = 0`` gives
        :meth:`linearise`'s ``A`` and ``B``. Not with :attr:`slip` (its speed states are
        deviations from ``V``).
        """
        if self.slip:
            raise ValueError("linearise_free_speed: not with combined slip")
        if x is None:
            x = self.equilibrium(speed)
            f = self.equilibrium_inputs(speed) if f is None else f
        f = np.zeros(len(self.input_idx)) if f is None else f
        self._graph("linear")
        out = self._graphs["linear_free"](x, speed, f, np.zeros(len(self.lin_q)),
                                          self.tyre_loads(), *self._p_arg())
        return tuple(np.asarray(a) for a in out)

    def speed_polynomial(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``A(V) = A0 + V A1 + V^2 A2``: the state matrix as an exact polynomial in speed.

        Rigid rolling and tyres with relaxation both give one: the reduced dynamics is
        quadratic in the speeds, and the tyre lag ``(V / sigma) (F_ss - F)`` with the slip
        angle ``-v_lat / V`` is affine in ``V`` about straight running. Identified from three
        exact linearisations (``V = 0, 1, -1``; ``1, 2, 3`` m/s with tyres) and checked at two
        more (1.5 and 7 m/s) to 1e-9 of the largest entry.

        Raises
        ------
        ValueError
            If the check fails.
        """
        cache = self.cache
        if cache.speed_polynomial_error is not None:
            raise ValueError(cache.speed_polynomial_error)
        if cache.speed_polynomial is not None:
            return cache.speed_polynomial
        nodes = np.array([1.0, 2.0, 3.0] if self.tyres else [0.0, 1.0, -1.0])
        mats = np.array([self.linearise(float(V)).A for V in nodes])
        vander = np.vander(nodes, 3, increasing=True)
        coef = np.linalg.solve(vander, mats.reshape(3, -1)).reshape(mats.shape)
        out = tuple(coef)
        # Being quadratic in speed is a property of the equations, not of parameter values:
        # points of at() rely on the template's check (tests compare them with exact builds).
        for V in () if cache.quadratic_checked else (1.5, 7.0):
            A_true = self.linearise(V).A
            A_fit = sum(Ak * V**k for k, Ak in enumerate(out))
            if not np.allclose(A_fit, A_true, rtol=1e-9, atol=1e-9 * np.abs(A_true).max()):
                cache.speed_polynomial_error = "the state matrix is not quadratic in speed"
                raise ValueError(cache.speed_polynomial_error)
        cache.speed_polynomial = out
        return out

    def _is_quadratic(self) -> bool:
        """Whether :meth:`speed_polynomial` exists."""
        try:
            self.speed_polynomial()
        except ValueError:
            return False
        return True

    def canonical(self) -> CanonicalMatrices:
        """Identify ``M, C0, C1, K0, K1, K2`` from the exact speed polynomial of the state
        matrix (:meth:`speed_polynomial`: linearisations at ``V = 0, 1, -1``, checked at 1.5
        and 7 m/s).

        ``M`` is the inverse of the exact response of the coordinate accelerations to
        generalised forces on the coordinates; ``K_k = -M A_k[rates, coordinates]`` and
        ``C_k = -M A_k[rates, rates]`` for each power ``k`` of the speed.

        Raises
        ------
        ValueError
            If the model is not quadratic in speed (e.g. tyre relaxation states).
        """
        cache = self.cache
        if cache.canonical_error is not None:
            raise ValueError(cache.canonical_error)
        if cache.canonical is not None:
            return cache.canonical
        try:
            cm = self._identify_canonical()
        except ValueError as exc:
            cache.canonical_error = str(exc)
            raise
        cache.canonical = cm
        return cm

    def _identify_canonical(self) -> CanonicalMatrices:
        nl = len(self.lin_q)
        if self.tyres or len(self.lin_u) != nl:
            raise ValueError(
                "tyre forces: the linear model has first-order states and no "
                "second-order canonical form"
            )
        # The exact speed polynomial of the state matrix gives the stiffness and damping per
        # power of V once multiplied by the mass matrix (one more evaluation).
        A0, A1, A2 = self.speed_polynomial()
        x0 = self.equilibrium(0.0)
        f0, fq = np.zeros(len(self.input_idx)), np.zeros(nl)
        self._graph("linear")
        Minv = self._graphs["linear_minv"](x0, 0.0, f0, fq, self.tyre_loads(), *self._p_arg())
        M = np.linalg.inv(np.asarray(Minv))
        K0, K1, K2 = (-M @ Ak[nl:, :nl] for Ak in (A0, A1, A2))
        C0, C1, C2 = (-M @ Ak[nl:, nl:] for Ak in (A0, A1, A2))
        if not np.allclose(C2, 0.0, atol=1e-9 * max(1.0, np.abs(C1).max())):
            raise ValueError("the damping is not affine in speed: no canonical form")
        g = self.vehicle.vp.gravity
        return CanonicalMatrices(
            M=M,
            C0=C0,
            C1=C1,
            K0=K0 / g if g > 0 else K0,
            K1=K1,
            K2=K2,
            gravity=g,
            coordinates=self.coordinates,
        )
