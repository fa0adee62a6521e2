"""Steering through the arms: a steer-torque demand becomes excitations of both arms' muscles,
their tendon forces act at every joint their paths cross, and the handlebar torque is what
the hands' loop closures transmit.

The biomechanical rider's hands are closed on the grips; each arm has a spherical shoulder
(roll, pitch, yaw) and an elbow. The closures make the shoulder roll/pitch and the elbow
dependent coordinates: for fixed trunk and shoulder yaw (the arm's swivel), the steer angle
``delta`` sets them, ``dq_arm = S_arm,delta d delta`` with ``S`` the null-space map of the
constraints (:attr:`motorider_pin.dynamics.reduced.ReducedDynamics.velocity`).

**Muscles and joints.** Arm26's six muscles per arm (:func:`~motorider_pin.rider.groups.
arm_group`): brachialis and the lateral and medial triceps cross the elbow; biceps (long,
short heads) and the long triceps also cross the shoulder, about Arm26's one shoulder axis
``r_shoulder_elev``. Muscle ``i``'s tendon force ``F_i`` gives the joint torques
``r_ij F_i`` with ``r_ij = -dl_i/dx_j`` on the joint coordinates ``x`` = (elbow flexion,
shoulder elevation) of each arm.

**Frames.** Arm26's thorax and humerus frames are x anterior, y superior, z right; the
model's are REP-103 (x forward, y left, z up), all world-aligned at the design posture, the
trunk pitched forward by the rider's pitch. At the design posture the thorax axes are, in
the model's upper-body frame, anterior ``up x right``, superior ``up`` (waist to
suprasternale) and right ``-y``: ``n = [anterior, up, right] a`` for the right arm's
elevation axis ``a`` (the left arm's is its mirror image, ``(-n_x, n_y, -n_z)``: an axial
vector reflected in the sagittal plane). The elevation rate is the component along ``n`` of
the upper arm's angular velocity relative to the trunk, ``d theta/dt = n . omega_rel =
sum_k c_k dq_k/dt`` over the shoulder's roll, pitch and yaw, with ``c_k = n . a_k`` (their
joint axes, from Pinocchio's Jacobian, in the trunk frame at the design posture), so that an
elevation moment ``m`` gives the shoulder coordinates the generalised forces ``c m`` (the
moment's ``J^T``). ``x = C (q - q0)`` with ``C`` constant: exact at the design posture and
conservative (the muscle lengths are functions of ``q``). The design elevation is the angle
about ``n`` from Arm26's hanging humerus (shoulder to elbow centre) to the model's upper arm,
projected on the plane normal to ``n``; the model's upper arm is also abducted out of that
plane (about 26 deg for the seed set), which Arm26's one-axis shoulder cannot represent.

**Steer map and allocation.** The steer-equivalent moment arm of muscle ``i`` is
``R_i(q) = sum_j r_ij(q) s_j(q)`` with ``s_j = dx_j/d delta`` (the closures' steer map on
the elbows and the shoulders' elevations): a tendon force ``F_i`` does the work
``R_i F_i d delta`` in a steer displacement. One channel of all twelve muscles: the demand
``T_d`` is allocated by :class:`~motorider_pin.control.neural.NeuralCommand` on the gains
``G_i = R_i F0_i f_L f_V cos(alpha_i)`` (``sum a_i^2`` minimal, ``a = clip(lambda G)``), so
the delivered steer-equivalent torque ``T = sum_i R_i F_i`` equals the demand within the
muscles' capacity; the joints receive ``tau_j = sum_i r_ij F_i`` (``C^T tau`` on the model's
coordinates). In static equilibrium the hands then push on the bars with exactly ``T`` about
the steer axis (virtual work, ``f . dp_grip = tau . dq_arm``). Pure shoulder muscles
(deltoid, pectoralis, rotator cuff) are not in Arm26; the shoulders' other directions are
held by their passive spring-dampers.

**Handlebar torque.** The closure reactions ``lambda`` (:attr:`ReducedDynamics.reactions`)
enter the equations of motion as ``A^T lambda``; the steer component of the closure rows'
part is the moment of the hands' forces on the handlebar about the steer axis [N m].
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from motorider_pin.control.neural import NeuralCommand
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.rider.groups import _ELBOW_CENTER, _SHOULDER_AXIS, arm_group

__all__ = ["ArmSteering", "arm_element", "arm_steering", "equilibrium_configuration",
           "steer_actuators", "steer_direction"]


@dataclass(eq=False)
class ArmSteering:
    """The arms' muscles on the steer of a rider whose hands hold the grips.

    Parameters
    ----------
    rd : ReducedDynamics
        A model with hand closures (the biomechanical rider).

    Raises
    ------
    ValueError
        If the model has no hand closures or an arm lacks its elbow joint.
    """

    rd: ReducedDynamics

    def __post_init__(self) -> None:
        veh = self.rd.vehicle
        if not veh.closures:
            raise ValueError("steering through the arms needs hands closed on the grips")
        self.sides = tuple(cl.name.removeprefix("hand_") for cl in veh.closures)
        for side in self.sides:
            if f"elbow_{side}" not in veh.q_names:
                raise ValueError(f"the arm has no elbow joint 'elbow_{side}'")
        self.steer_idx = veh.index("steer")
        self.shoulders = {side: tuple(f"shoulder_{side}_{a}" for a in ("roll", "pitch", "yaw"))
                          for side in self.sides}
        flex = {side: self.elbow_flexion(side) for side in self.sides}
        elev = {side: self.shoulder_elevation(side) for side in self.sides}
        # Both arms are mirror images: one posture for the group.
        self.group = arm_group(self.sides, flex[self.sides[0]], elev[self.sides[0]])
        C = np.zeros((2 * len(self.sides), veh.nv))  # x = C (q - q0)
        for k, side in enumerate(self.sides):
            C[2 * k, veh.index(f"elbow_{side}")] = 1.0
            C[2 * k + 1, veh.indices(self.shoulders[side])] = self.elevation_coefficients(side)
        self.C = C
        n, nu = veh.nv, len(self.rd.ind_v)
        q = ca.MX.sym("q", n)
        e_steer = np.zeros(nu)
        e_steer[veh.independent_speeds.index("steer")] = 1.0
        self._e_steer = e_steer
        col = self.rd.velocity(q, ca.DM(e_steer))
        self._f_gain = ca.Function("steer_joint_gain", [q], [ca.mtimes(ca.DM(C), col)])
        # Constraint rows of the closures follow the wheel rows (reaction order).
        rows = 2 if self.rd.tyres else 3
        start = rows * len(veh.contacts)
        self.closure_rows = list(range(start, start + sum(cl.rows for cl in veh.closures)))

    # --- the design posture and the frames ------------------------------------------------
    def _design(self) -> tuple[pin.Model, pin.Data]:
        veh = self.rd.vehicle
        data = veh.model.createData()
        pin.forwardKinematics(veh.model, data, veh.q0)
        return veh.model, data

    def thorax_axes(self) -> np.ndarray:
        """Arm26's thorax axes (anterior, superior, right) in the model's upper-body frame
        at the design posture, as columns, shape (3, 3): ``v_model = M v_Arm26``."""
        model, data = self._design()
        M_ub = data.oMi[model.getJointId("waist_lean")]
        up = data.oMi[model.getJointId("neck_pitch")].translation - M_ub.translation
        up = M_ub.rotation.T @ (up / np.linalg.norm(up))
        right = np.array([0.0, -1.0, 0.0])
        return np.column_stack([np.cross(up, right), up, right])

    def elevation_axis(self, side: str) -> np.ndarray:
        """Arm26's shoulder elevation axis of arm ``side`` in the model's upper-body frame
        (unit; flexion positive), shape (3,)."""
        a = np.asarray(_SHOULDER_AXIS, dtype=float)
        n = self.thorax_axes() @ (a / np.linalg.norm(a))
        return n if side == "right" else np.array([-n[0], n[1], -n[2]])

    def elevation_coefficients(self, side: str) -> np.ndarray:
        """``c_k = n . a_k``: the elevation rate per unit rate of the shoulder's roll, pitch
        and yaw at the design posture [rad/rad], shape (3,) (``a_k`` their joint axes in the
        upper-body frame, from Pinocchio's joint Jacobian)."""
        veh = self.rd.vehicle
        model, data = self._design()
        jid = model.getJointId(self.shoulders[side][-1])
        J = pin.computeJointJacobian(model, data, veh.q0, jid)  # local frame of the arm
        R_ub = data.oMi[model.getJointId("waist_lean")].rotation
        axes = R_ub.T @ data.oMi[jid].rotation @ J[3:, veh.indices(self.shoulders[side])]
        return self.elevation_axis(side) @ axes

    def elbow_flexion(self, side: str) -> float:
        """Elbow flexion of the design posture [rad]: the angle between the upper arm
        (shoulder to elbow) and the forearm (elbow to grip), 0 for a straight arm."""
        model, data = self._design()
        closure = next(cl for cl in self.rd.vehicle.closures if cl.name == f"hand_{side}")
        S = data.oMi[model.getJointId(f"shoulder_{side}_roll")].translation
        M_e = data.oMi[model.getJointId(f"elbow_{side}")]
        E, G = M_e.translation, M_e.act(closure.point_a)
        u, w = E - S, G - E
        return float(np.arccos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1, 1)))

    def shoulder_elevation(self, side: str) -> float:
        """Arm26 shoulder elevation of the design posture [rad]: the angle about the
        elevation axis from Arm26's hanging humerus to the model's upper arm, both projected
        on the plane normal to the axis."""
        model, data = self._design()
        R_ub = data.oMi[model.getJointId("waist_lean")].rotation
        S = data.oMi[model.getJointId(f"shoulder_{side}_roll")].translation
        E = data.oMi[model.getJointId(f"elbow_{side}")].translation
        u = R_ub.T @ (E - S)
        h = self.thorax_axes() @ np.asarray(_ELBOW_CENTER)
        if side == "left":
            h = h * np.array([1.0, -1.0, 1.0])
        n = self.elevation_axis(side)
        pu, ph = u - n * (n @ u), h - n * (n @ h)
        return float(np.arctan2(n @ np.cross(ph, pu), ph @ pu))

    # --- the steer map and the muscles ----------------------------------------------------
    def joint_gains(self, q):
        """``s_j = dx_j / d delta`` [rad/rad] at ``q`` (trunk, swivel fixed): per side the
        elbow and the shoulder elevation, shape (2 sides,): ``C`` times the steer column of
        ``S(q)``. NumPy in, NumPy out; a CasADi ``q`` gives the same map traced
        (:meth:`ReducedDynamics.traced_speeds`, shape (2 sides, 1))."""
        if isinstance(q, ca.SX | ca.MX):
            column = self.rd.traced_speeds(q, ca.SX(ca.DM(self._e_steer)))[0]
            return ca.mtimes(ca.DM(self.C), column)
        return np.asarray(self._f_gain(q)).ravel()

    def command(self, mode: str = "muscle") -> NeuralCommand:
        """The neural command of the twelve arm muscles (one channel)."""
        return NeuralCommand(self.group, mode=mode)

    def joint_state(self, q, v):
        """The joint coordinates ``x = C (q - q0)`` [rad] and their rates [rad/s]; NumPy
        arrays or CasADi expressions (then columns)."""
        return self.C @ (q - self.rd.vehicle.q0), self.C @ v

    def joint_forces(self, joint_torques):
        """The generalised forces [N m] of the torques ``tau_x`` [N m] on the joints ``x``
        (elbows, shoulder elevations): ``C^T tau_x``, shape (nv,) (NumPy, or a CasADi
        column)."""
        return self.C.T @ joint_torques

    def moment_arms(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """At ``q``: ``r_ij`` on the joints ``x`` [m/rad], shape (12, 2 sides), and the
        steer-equivalent ``R_i = sum_j r_ij s_j`` [m/rad], shape (12,)."""
        x, _ = self.joint_state(q, np.zeros_like(q))
        r = np.array([act.path.moment_arm(x) for act in self.group.actuators])
        return r, r @ self.joint_gains(q)

    def resting_gains(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """At rest at ``q`` (zero velocity): the active gains ``G_i = R_i F0 f_L cos`` [N m]
        and ``g_i = F0 f_L cos`` [N], shape (12,) each."""
        x, _ = self.joint_state(q, np.zeros_like(q))
        cmd = self.command()
        amin = cmd.activation_dynamics.minimum_activation
        a = np.full(cmd.n_muscles, amin)
        G, _, _, R, _, _ = cmd.muscle_terms(a, None, x, np.zeros_like(x), self.joint_gains(q))
        return G, np.divide(G, R, out=np.zeros_like(G), where=R != 0)

    def capacity(self, q: np.ndarray) -> tuple[float, float]:
        """``(min, max)`` steer-equivalent torque [N m] at rest at ``q`` at which the first
        muscle saturates (activation 1) under the allocation ``a = clip(lambda G)``."""
        x, _ = self.joint_state(q, np.zeros_like(q))
        cmd = self.command()
        amin = cmd.activation_dynamics.minimum_activation
        G, P, _, _, _, _ = cmd.muscle_terms(np.full(cmd.n_muscles, amin), None, x,
                                            np.zeros_like(x), self.joint_gains(q))
        out = []
        for lam in (-1.0 / np.max(-G), 1.0 / np.max(G)):
            out.append(float(G @ np.clip(lam * G, amin, 1.0)) + P)
        return out[0], out[1]

    def direction(self, q: np.ndarray) -> np.ndarray:
        """Generalised forces per N m of steer-equivalent demand at ``q``, shape (nv,): the
        allocation's increment once every agonist is recruited, ``dtau_j/dT =
        sum_(agonists) r_ij g_i G_i / sum_(agonists) G_i^2``, averaged over the two signs of
        the demand (its agonists differ). The average is the describing function of a
        symmetric oscillation about zero demand: ``d(sign T) T`` has the mean direction as
        its fundamental, the difference only in even harmonics."""
        r, _ = self.moment_arms(q)
        G, g = self.resting_gains(q)
        d = np.zeros(r.shape[1])
        for agonist in (G > 0, G < 0):
            d += 0.5 * (r[agonist].T @ (g[agonist] * G[agonist])) / float(G[agonist] @
                                                                        G[agonist])
        return self.C.T @ d

    def signals(self, joint_torques, activation) -> dict:
        """Per arm: ``elbow_<side>_delivered`` (elbow torque, flexion positive) and
        ``shoulder_<side>_elevation_torque`` (moment about Arm26's elevation axis, flexion
        positive) [N m], and ``arm_<side>_activation_mean`` (that arm's muscles) [-]; NumPy
        or CasADi entries."""
        out, k = {}, len(self.group.actuators) // len(self.sides)
        for i, side in enumerate(self.sides):
            out[f"elbow_{side}_delivered"] = joint_torques[2 * i]
            out[f"shoulder_{side}_elevation_torque"] = joint_torques[2 * i + 1]
            out[f"arm_{side}_activation_mean"] = sum(activation[i * k + j]
                                                       for j in range(k)) / k
        return out

    def handlebar_torque(self, q, lam):
        """Moment about the steer axis of the hands' forces on the handlebar [N m], from the
        constraint reactions ``lam`` (:attr:`ReducedDynamics.reactions`) at ``q``: the steer
        column of the closure rows of ``A(q)`` against their reactions. A float for NumPy
        input, an expression for CasADi."""
        rows = self.closure_rows
        column = self.rd.f_constraint(q, 0.0 * q)[0][rows, self.steer_idx]
        if isinstance(q, ca.SX | ca.MX):
            return ca.dot(column, lam[rows])
        return float(np.asarray(column).ravel() @ np.asarray(lam).ravel()[rows])


def equilibrium_configuration(rd: ReducedDynamics, speed: float) -> np.ndarray:
    """All coordinates of straight running at ``speed`` [m/s]: the equilibrium's linear
    coordinates, the dependent ones solved from the constraints [m, rad]."""
    veh = rd.vehicle
    q = veh.q0.copy()
    q[rd.lin_q] = rd.equilibrium(speed)[: len(rd.lin_q)]
    q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
    return q


def steer_actuators(rd: ReducedDynamics, neural: bool):
    """How a run's steer demand acts, ``(arms, arm_dir)``: through the body with ``neural``,
    the arm muscles with hands on the grips (a new :class:`ArmSteering`, ``arm_dir`` None)
    or the massless arms along their spring direction (:func:`arm_element`, ``arms`` None);
    both None without ``neural`` or arms (an ideal torque at the steer joint)."""
    veh = rd.vehicle
    arms = ArmSteering(rd) if neural and veh.closures else None
    return arms, (arm_element(veh) if neural and arms is None else None)


def steer_direction(rd: ReducedDynamics, q: np.ndarray) -> np.ndarray:
    """Generalised forces per N m of steer demand acting through the body, shape (nv,):
    the arm muscles' joint torques with hands on the grips (:meth:`ArmSteering.direction`),
    else the massless arms' direction (:func:`arm_element`), else the steer joint alone."""
    veh = rd.vehicle
    d = np.zeros(veh.nv)
    if veh.closures:
        return arm_steering(rd).direction(q)
    element = arm_element(veh)
    if element is not None:
        return element
    d[veh.index("steer")] = 1.0
    return d


#: One map per model (a CasADi function each).
_ARMS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def arm_steering(rd: ReducedDynamics) -> ArmSteering:
    """The model's :class:`ArmSteering`, built once per model."""
    arms = _ARMS.get(rd)
    return arms if arms is not None else _ARMS.setdefault(rd, ArmSteering(rd))


def arm_element(vehicle) -> np.ndarray | None:
    """The generalised-force direction of the massless arms' spring-damper (``arms``
    passive element: the upper-body rider's ``Delta = delta + sin(lam) phi_r``), shape
    (nv,), or None. A torque ``T`` of the arms is ``T`` times it: it turns the handlebar
    and reacts on the body the arms hang from."""
    rider = vehicle.vp.rider
    if rider is None:
        return None
    element = next((p for p in rider.passive if p.name == "arms"), None)
    if element is None:
        return None
    vec = np.zeros(vehicle.nv)
    for name, coef in element.coefficients.items():
        vec[vehicle.index(name)] = coef
    return vec
