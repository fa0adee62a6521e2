"""The linearisation about a steady turn with tyres, open and closed loop, against the
nonlinear equations the simulation integrates.

Seed motorcycle, rigid rider (and upper body, open loop), linear tyres, the paper's 41 deg
turn at 20 m/s. The state of the linear model is written in the heading frame (the lateral
velocity along the rear frame's heading, yaw cyclic); here the heading-frame rates come from
the simulation's equations in world coordinates by rotating the velocity, not from the
linear graph's formula. Closed loop: :func:`motorider_pin.studies.tune.closed_loop` (ideal
steer torque, the speed controller) against the compiled closed loop's right-hand side
(:func:`motorider_pin.simulation.closed_loop.build_closed_loop`) and a perturbed run of it.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from motorider_pin.control.gains import ControlGains
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.closed_loop import build_closed_loop
from motorider_pin.simulation.maneuvers import corner
from motorider_pin.stability.turning import linearise_turn, steady_turn
from motorider_pin.studies.tune import closed_loop

V, ROLL = 20.0, math.radians(41.0)


@pytest.fixture(scope="module")
def rd():
    return ReducedDynamics(build_vehicle("seed-motorcycle", rider="rigid", tyre="linear"))


@pytest.fixture(scope="module")
def turn(rd):
    return steady_turn(rd, V, roll=ROLL)


def _central(fun, x0: np.ndarray, rel: float = 1e-6) -> np.ndarray:
    """Jacobian of ``fun`` at ``x0`` by central differences."""
    cols = []
    for k in range(x0.size):
        h = rel * max(1.0, abs(x0[k]))
        e = np.zeros(x0.size)
        e[k] = h
        cols.append((fun(x0 + e) - fun(x0 - e)) / (2 * h))
    return np.column_stack(cols)


def _heading_rates(rd, x, speed, f, drive=None):
    """``(dx/dt, dV/dt)`` of the linear state from the simulation's plant ``rd.ode`` (wheel
    free, drive torque ``drive`` on it, or the one that holds the speed when None), the
    lateral-velocity rate by rotating the world velocity: ``d/dt (-sin psi xdot + cos psi
    ydot)`` along the motion, by a central difference in time."""
    veh = rd.vehicle
    nl, nr = len(rd.lin_q), len(rd.lin_u)
    q, u = rd.configuration(x, speed)
    wheel = veh.index(veh.forward_speed_joint)

    def ode(T):
        tau = np.zeros(veh.nv)
        tau[rd.input_idx] = f
        tau[wheel] += T
        return [np.asarray(a).ravel() for a in rd.ode(q, u, tau, x[nl + nr:], rd.tyre_loads())]

    if drive is None:  # the accelerations are affine in the drive torque
        a0, a1 = ode(0.0)[1][rd.fwd_u], ode(1.0)[1][rd.fwd_u]
        drive = -a0 / (a1 - a0)
    v, ud, Fdot = ode(drive)
    ix, iy, iyaw = veh.index("x"), veh.index("y"), veh.index("yaw")

    def lateral(qq, uu):
        vv = np.asarray(rd.velocity(qq, uu)).ravel()
        return -math.sin(qq[iyaw]) * vv[ix] + math.cos(qq[iyaw]) * vv[iy]

    h = 1e-6
    rates = ud[rd.lin_u].copy()
    rates[rd.lin_u.index(veh.independent_speeds.index("y"))] = (
        lateral(q + h * v, u + h * ud) - lateral(q - h * v, u - h * ud)) / (2 * h)
    return np.concatenate([v[rd.lin_q], rates, Fdot]), ud[rd.fwd_u] / veh.forward_speed_scale


@pytest.mark.parametrize("rider", ["rigid", "upper_body"])
def test_open_loop_turn_linearisation_equals_finite_differences(rd, turn, rider):
    """Held speed (linearise_turn) and free speed (linearise_free_speed) about the turn."""
    if rider != "rigid":
        rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre="linear"))
        turn = steady_turn(rd, V, roll=ROLL)
    f = turn.inputs
    xdot, _ = _heading_rates(rd, turn.x, V, f)
    assert np.abs(xdot[: -rd.n_forces]).max() < 1e-9  # a steady turn (measured 1.5e-10)
    A = linearise_turn(rd, turn).A
    J = _central(lambda x: _heading_rates(rd, x, V, f)[0], turn.x)
    assert np.abs(J - A).max() <= 1e-6 * np.abs(A).max()  # measured 1.0e-10 (both riders)
    # Speed free, the drive torque an input (at the holding torque, turn.drive_torque).
    A_f, _, b = rd.linearise_free_speed(V, turn.x, f)

    def free(xv, T=turn.drive_torque):
        xd, vd = _heading_rates(rd, xv[:-1], xv[-1], f, T)
        return np.append(xd, vd)

    J_f = _central(free, np.append(turn.x, V))
    assert np.abs(J_f - A_f).max() <= 1e-6 * np.abs(A_f).max()
    h = 1e-3
    b_fd = (free(np.append(turn.x, V), turn.drive_torque + h)
            - free(np.append(turn.x, V), turn.drive_torque - h)) / (2 * h)
    np.testing.assert_allclose(b_fd, b.ravel(), rtol=0, atol=1e-6 * np.abs(b).max())


class _Sim:
    """The compiled closed loop at the turn, in the tune's closed-loop state
    ``X = (x, V, integral of the roll error, speed integral)`` (heading frame)."""

    def __init__(self, rd, turn, gains):
        veh = rd.vehicle
        self.rd, self.gains = rd, gains
        self.cl = cl = build_closed_loop(rd, corner(ROLL), V, gains, neural=False)
        n, nu, nt = cl.sizes["n"], cl.sizes["nu"], cl.sizes["nt"]
        self.nx, self.n_m = len(turn.x), cl.sizes["n_muscle"]  # muscles idle (ideal torques)
        # The closed loop's own steady state: the integrals hold the turn's torques.
        self.I0 = np.array([turn.steer_torque / gains.steer_ki,
                            SpeedController.of(rd, gains).initial_integral(turn.drive_torque)])
        self.X0 = np.concatenate([turn.x, [V], np.zeros(2)])
        z = ca.MX.sym("z", cl.z0.size)
        iy, iyaw = veh.index("y"), veh.index("yaw")
        vel = rd.velocity(z[:n], z[n : n + nu])
        lateral = -ca.sin(z[iyaw]) * vel[veh.index("x")] + ca.cos(z[iyaw]) * vel[iy]
        uy = list(rd.ind_v).index(iy)
        rates = [lateral if k == uy else z[n + k] for k in rd.lin_u]
        X = ca.vertcat(z[rd.lin_q] - veh.q0[rd.lin_q], *rates, z[n + nu : n + nu + nt],
                       z[n + rd.fwd_u] / veh.forward_speed_scale,
                       z[n + nu + nt : n + nu + nt + 2] - self.I0)
        self.state = ca.Function("X", [z], [X])
        self.rate = ca.Function("Xdot", [z], [ca.jtimes(X, z, cl.rhs(30.0, z, cl.p))])

    def z(self, X):
        """The simulation's state at ``X`` (yaw, position and wheel angles at zero)."""
        q, u = self.rd.configuration(X[: self.nx], X[self.nx])
        return np.concatenate([q, u, X[self.nx - self.rd.n_forces : self.nx],
                               self.I0 + X[self.nx + 1 :], np.zeros(self.n_m)])

    def Xdot(self, X):
        return np.asarray(self.rate(self.z(X))).ravel()


GAINS = {"decaying": ControlGains(steer_kp=60.0, steer_ki=40.0, steer_kd=20.0),
         "growing": ControlGains(steer_kp=120.0, steer_ki=60.0, steer_kd=3.0)}


@pytest.fixture(scope="module")
def sims(rd, turn):
    return {k: _Sim(rd, turn, g) for k, g in GAINS.items()}


@pytest.mark.parametrize("case", list(GAINS))
def test_closed_loop_turn_linearisation_equals_the_simulations_rhs(rd, sims, case):
    sim = sims[case]
    A_cl = closed_loop(rd, V, sim.gains, ("steer",), through_body=False, activation=False,
                       roll=ROLL)[0]
    assert np.abs(sim.Xdot(sim.X0)).max() < 1e-9  # the closed loop's equilibrium
    J = _central(sim.Xdot, sim.X0)
    assert np.abs(J - A_cl).max() <= 1e-6 * np.abs(A_cl).max()  # measured 7e-11


@pytest.mark.parametrize("case", list(GAINS))
def test_perturbed_turn_grows_or_decays_at_the_least_damped_rate(rd, sims, case):
    """A run of the compiled closed loop from the turn perturbed along the least-damped
    mode: its modal amplitude ``|w^H dX(t)|`` (``w`` the left eigenvector) follows
    ``exp(Re(lambda) t)``, to 1e-4 1/s over 3 s."""
    sim = sims[case]
    A_cl = closed_loop(rd, V, sim.gains, ("steer",), through_body=False, activation=False,
                       roll=ROLL)[0]
    lam, R = np.linalg.eig(A_cl)
    k = int(np.argmax(lam.real))
    w = np.linalg.inv(R)[k]  # left eigenvector, w R[:, k] = 1
    motion = sim.nx - rd.n_forces  # coordinates and rates [rad, m, rad/s, m/s], and V
    v = R[:, k] / np.abs(np.append(R[:motion, k], R[sim.nx, k])).max()
    dX = 1e-5 * v.real
    T, h = 3.0, 0.05
    integ = sim.cl.integrator(1e-11, 1e-13, round(T / h))
    # from t = 30 s: the corner's roll reference is at its target (after 2 s)
    zs = np.asarray(integ(x0=sim.z(sim.X0 + dX), p=[30.0, h, *sim.cl.p])["xf"])
    X = np.asarray(sim.state(zs))  # states by output time (columns)
    c = np.abs(w @ (X - sim.X0[:, None]))
    t = h * np.arange(1, X.shape[1] + 1)
    rate = np.polyfit(t, np.log(c), 1)[0]
    assert rate == pytest.approx(lam[k].real, abs=1e-4), (rate, lam[k])  # measured 2e-7
    assert (rate > 0.5) == (case == "growing")  # +0.557 and -0.263 1/s
