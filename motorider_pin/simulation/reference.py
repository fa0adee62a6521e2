"""Nonlinear time simulation: reduced dynamics, the rider's controllers through the neural
command, manoeuvres, events, and the run file.

The state is ``(q, u, F, I, a)``: all coordinates, the independent speeds (the rolling and
loop-closure constraints give the others, ``v = S(q) u``), tyre lateral forces, controller
integrals and muscle activations. SciPy's LSODA integrates it between output times (this
module's Python loop, the reference; by default :func:`simulate` runs the same loop compiled,
:mod:`motorider_pin.simulation.closed_loop`); at each
output time the holonomic constraints' residual is recorded and the dependent coordinates
are projected back onto them (Newton), so the residual stays at the integrator's error.

Controllers, the seed paper's Eq. (9)-(12) in this package's sign conventions (roll
positive to the right about +x, steer positive to the left; ``e = phi_ref - phi``):

* steer torque (Eq. 11): ``T_delta = kp e + ki int(e) - kd dphi/dt``;
* rider lean torque (Eq. 12) on the lean joint (``rider_lean`` or ``waist_lean``), same form;
* rider lateral torque (Eq. 10) on ``lower_body_roll``, on the rider's roll error
  ``phi_ref - (phi + lower_body_roll)``;
* leg force (Eq. 9) on ``pelvis_y``, on the rider's lateral displacement (set point 0);
* the longitudinal controller (:class:`~motorider_pin.control.longitudinal.SpeedController`,
  not part of the rider model) makes the forward speed follow the manoeuvre's speed
  reference (the set speed, or a braking or accelerating ramp): a PI with acceleration
  feedforward whose demand becomes a drive torque on the rear wheel or brake torques on
  both wheels (brake balance ``speed_brake_front_share``), joint torques on the wheel spin joints;
  a passive run has neither controllers nor drive or brakes (torque-free).

The loops are the table of :mod:`motorider_pin.control.loops`. With ``neural=True`` the
steer, lean, lateral and leg demands go through muscle groups of :mod:`motorider_pin.rider.groups`
(:class:`~motorider_pin.control.neural.NeuralCommand`: allocation to excitations, activation
lag, force limits) and act through the body:

* hands on the grips (biomechanical rider): the steer demand becomes excitations of both
  arms' muscles, allocated on their steer-equivalent moment arms
  (:class:`~motorider_pin.control.arms.ArmSteering`); their tendon forces act on the elbows
  and, for the biarticular ones, the shoulders; no torque acts at the steer joint, the
  handlebar torque comes through the closures (signal ``handlebar_torque``, from the
  reactions);
* massless arms (upper-body, rigid rider): the arms' torque acts like their spring-damper
  (:func:`~motorider_pin.control.arms.arm_element`), reacting on the upper body or on the
  rear frame that carries the rider;
* lean and lateral torques act at the rider's own joints, reacting on the body below;
* the leg force [N] is the hip muscles' (group ``leg``) on the pelvis slide ``pelvis_y``,
  reacting on the seat.

``neural=False`` applies every demand as an ideal torque (or force) at its loop's
coordinate (the steer joint for steering), for comparison.

Runs that fail say so: capsize, contact loss, integrator failure and a diverging closed
loop (:class:`DivergenceRule`) end the run, whose ``status``/``outcome`` say what and when.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from tqdm import tqdm

from motorider_pin.control.arms import equilibrium_configuration, steer_actuators
from motorider_pin.control.gains import ControlGains
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.control.loops import LOOPS, active_loops
from motorider_pin.control.neural import NeuralCommand
from motorider_pin.dynamics.kkt import mechanical_energy
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.rider.groups import muscle_group
from motorider_pin.simulation.closed_loop import run as run_compiled
from motorider_pin.simulation.maneuvers import DivergenceRule, Maneuver, NotTraceableError
from motorider_pin.simulation.result import SimulationResult
from motorider_pin.simulation.seat import seat_pair_map

__all__ = ["DIVERGENCE", "simulate"]

#: The default divergence rule of :func:`simulate`.
DIVERGENCE = DivergenceRule()


def simulate(
    rd: ReducedDynamics,
    maneuver: Maneuver,
    speed: float,
    duration: float,
    gains: ControlGains | None = None,
    neural: bool = True,
    output_step: float = 0.01,
    roll_limit: float = 1.2,
    rtol: float = 1e-7,
    atol: float = 1e-9,
    emg=None,
    divergence: DivergenceRule | None = DIVERGENCE,
    compiled: bool = True,
    jit: str = "auto",
) -> SimulationResult:
    """Simulate a manoeuvre from straight running at ``speed`` [m/s] for ``duration`` [s]
    (or until the manoeuvre's end, :meth:`Maneuver.stop`: braking ends before standstill).

    Parameters
    ----------
    rd : ReducedDynamics
        The model.
    maneuver : Maneuver
        What the rider does (see :data:`MANEUVERS`).
    gains : ControlGains, optional
        Controller gains (default: zero rider gains, throttle only); a schedule in speed is
        evaluated at ``speed`` (:meth:`ControlGains.at`).
    neural : bool
        Rider torques through the muscles (True) or as ideal torques (False).
    output_step : float
        Output interval [s]; the constraints are projected at each output time.
    roll_limit : float
        Capsize event: ``|roll|`` beyond it [rad] ends the run.
    rtol, atol : float
        Integrator tolerances.
    emg : motorider_pin.rider.emg.EMGRecording, optional
        A recorded EMG: a muscle group all of whose muscles are columns of it is driven
        open-loop by the recorded excitations (its controller's demand is ignored).
    divergence : DivergenceRule or None
        When a controlled run counts as diverging (None: never); passive runs are not
        checked (an unstable open loop is a result, not a failure).
    compiled : bool
        Integrate the compiled closed loop (the default:
        :mod:`motorider_pin.simulation.closed_loop`,
        one CasADi graph with the same loops, arms, muscles, signals and divergence rule,
        CVODES with its exact Jacobian); False runs this module's Python loop (SciPy
        LSODA), the reference. Manoeuvres whose functions cannot take a symbolic time,
        and recorded EMG, run the Python loop.
    jit : {"auto", "on", "off"}
        The compiled closed loop as C (:func:`motorider_pin.simulation.closed_loop.jit_decision`):
        "auto" when a C compiler is present and the library is cached or the run is long
        enough to pay for compiling it; "on" always (``NoCompilerError`` without a
        compiler); "off": CasADi's virtual machine.

    Returns
    -------
    SimulationResult
        What was computed up to the end, an event, or a failure (``status`` says which).

    Raises
    ------
    ValueError
        If the speed does not suit the manoeuvre (:meth:`Maneuver.check_speed`).
    """
    maneuver.check_speed(speed)
    duration, _ = maneuver.stop(speed, duration)  # e.g. braking: before standstill
    gains = (gains or ControlGains()).at(speed)  # a schedule in speed: the set speed's gains
    if compiled and emg is None:
        try:
            return run_compiled(rd, maneuver, speed, duration, gains, neural, output_step,
                                roll_limit, rtol, atol, jit=jit, divergence=divergence)
        except NotTraceableError:
            pass  # untraceable manoeuvre or massless coordinate: the Python loop below
    loop = _PythonLoop(rd, maneuver, speed, gains, neural, emg)
    return loop.run(duration, output_step, roll_limit, rtol, atol,
                    divergence if maneuver.controlled else None)


class _PythonLoop:
    """The set-up of a Python-loop run: the loops of the loop table with their commands
    (:class:`~motorider_pin.control.neural.NeuralCommand`, or ideal torques), the speed
    controller, the state layout ``(q, u, F, I, a)`` and the initial state; its
    :meth:`controls` evaluate the laws of :mod:`motorider_pin.control` on floats, the
    same functions the compiled loop calls on symbols."""

    def __init__(self, rd: ReducedDynamics, maneuver: Maneuver, speed: float,
                 gains: ControlGains, neural: bool, emg) -> None:
        veh = rd.vehicle
        self.rd, self.veh, self.maneuver, self.speed, self.gains = rd, veh, maneuver, speed, gains
        self.n, self.nu, self.nt = veh.nv, len(rd.ind_v), rd.n_forces
        self.idx = {c: i for i, c in enumerate(veh.q_names)}
        self.loops = {loop.name: (loop, coord) for loop, coord in active_loops(veh.q_names)}
        # Steering through the body (neural=True): with hands on the grips, the steer demand
        # is allocated to the arm muscles (elbows and shoulders) and the handlebar torque
        # comes through the closures; with massless arms (upper body), the arms' torque acts
        # like their spring.
        self.arms, self.arm_dir = steer_actuators(rd, neural)
        self.emg = emg
        self.commands = self._commands(neural, emg)
        if emg is not None:  # EMGCoverageError: a stray column or a partly recorded group
            emg.check_covers({f"{loop}/{c}": cmd.group.muscle_names
                              for loop, cmds in self.commands.items() for c, cmd in cmds})
        self.open_loop = {
            (loop, c): [emg.muscles.index(mu) for mu in cmd.group.muscle_names]
            for loop, cmds in self.commands.items()
            for c, cmd in cmds
            if emg is not None and set(cmd.group.muscle_names) <= set(emg.muscles)
        }
        self.names = list(self.loops)
        sizes = [sum(cmd.state_size for _, cmd in self.commands.get(k, [])) for k in self.names]
        self.offs = np.cumsum([0, *sizes])
        # One integral per error signal (loops on the same error share it), and the
        # throttle's.
        self.signal_names = list(dict.fromkeys(LOOPS[k].signal for k in self.names))
        self.n_int = len(self.signal_names) + 1
        # Before the speed controller: the equilibria solve warm-started from the model's
        # cache, so their order moves the initial state by round-off.
        self.z0 = self._initial_state()
        self.loads = rd.tyre_loads()
        self.seat_pair = seat_pair_map(rd) if maneuver.seat_force is not None else None

    def _commands(self, neural: bool, emg) -> dict[str, list[tuple[str, NeuralCommand]]]:
        """Per loop with a muscle group: ``[(coordinate, command)]`` (the steer loop through
        the arms: one channel of both arms' muscles); open-loop groups of a recorded EMG get
        their own."""
        group_of = {k: v.muscle_group for k, v in LOOPS.items() if v.muscle_group}

        def loop_commands(loop: str, coord: str, mode: str) -> list[tuple[str, NeuralCommand]]:
            if loop == "steer" and self.arms is not None:  # one channel: both arms' muscles
                return [("arms", self.arms.command(mode))]
            return [(coord, NeuralCommand(muscle_group(group_of[loop], coordinate=coord),
                                          mode=mode))]

        commands = {}
        for loop, (_, coord) in self.loops.items():
            if loop in group_of and self.maneuver.controlled:
                commands[loop] = loop_commands(loop, coord, "muscle" if neural else "ideal_torque")
        if emg is not None:  # open loop: groups the recording covers get their own commands
            for loop, (_, coord) in self.loops.items():
                if loop in group_of and loop not in commands:
                    commands[loop] = loop_commands(loop, coord, "muscle")
        return commands

    def _initial_state(self) -> np.ndarray:
        """Straight running at the set speed on the equilibrium (the manoeuvre's initial roll
        rate), zero tyre forces, the speed integral at the torque that holds the speed; sets
        :attr:`longitudinal`, the speed controller."""
        rd, speed = self.rd, self.speed
        q0 = equilibrium_configuration(rd, speed)
        u0 = rd.configuration(rd.equilibrium(speed), speed)[1].copy()  # rolling at the speed
        u0[list(self.veh.independent_speeds).index("roll")] = self.maneuver.initial_roll_rate
        muscles0 = [cmd.initial_state(0.0) for k in self.names
                    for _, cmd in self.commands.get(k, [])]
        self.longitudinal = SpeedController.of(rd, self.gains)
        I0 = np.zeros(self.n_int)
        I0[-1] = self.longitudinal.initial_integral(rd.drive_torque(speed))
        return np.concatenate([q0, u0, np.zeros(self.nt), I0, *muscles0])

    def controls(self, t, q, v, I, m):
        """Applied joint forces [N, N m], the signals, the integrals' and the muscle states'
        rates at a state."""
        maneuver, idx = self.maneuver, self.idx
        tau = np.zeros(self.n)
        ref, dref = maneuver.roll_reference(t)
        sig: dict[str, float] = {"roll_reference": ref, "roll_reference_rate": dref}
        dI = np.zeros(self.n_int)
        m_dots: list[np.ndarray] = []
        phi, dphi = q[idx["roll"]], v[idx["roll"]]
        for k, name in enumerate(self.names):
            law, coord = self.loops[name]
            j = self.signal_names.index(law.signal)
            measured = law.measure(ref, phi, dphi, q[idx[coord]], v[idx[coord]])
            demand, dI[j] = law.demand(self.gains, I[j], *measured)
            demand = demand if maneuver.controlled else 0.0
            sig[f"{name}_demand"] = demand
            if name not in self.commands:  # an ideal torque (or force) on the coordinate
                tau[idx[coord]] += demand
                sig[f"{name}_delivered"] = demand
                continue
            sig.update(self._muscles(t, name, demand, q, v, m[self.offs[k] : self.offs[k + 1]],
                                     tau, m_dots))
        # Longitudinal control: the forward speed (rear wheel rate) follows the reference.
        tau_v, dI[-1], speed_signals = self.longitudinal.speed_loop(
            self.veh, self.speed, maneuver.speed_reference(t), v, I[-1], maneuver.controlled)
        tau += tau_v
        sig.update(speed_signals)
        tau_d, disturbance_signals = maneuver.forces(self.veh, t, q, self.seat_pair)
        tau += tau_d
        sig.update(disturbance_signals)
        return tau, sig, dI, (np.concatenate(m_dots) if m_dots else np.zeros(0))

    def _muscles(self, t, loop: str, demand: float, q, v, state, tau, m_dots) -> dict:
        """The loop's muscle commands on ``demand``: their torques added to ``tau``, their
        state rates appended to ``m_dots``; returns their signals."""
        arms, sig = self.arms, {}
        through_arms = loop == "steer" and arms is not None
        delivered, start, acts, excs = 0.0, 0, [], []
        for c, cmd in self.commands[loop]:
            x = state[start : start + cmd.state_size]
            start += cmd.state_size
            if through_arms:  # the arm joints' coordinates and the steer map
                (qc, vc), w = arms.joint_state(q, v), arms.joint_gains(q)
            else:
                qc, vc, w = q[self.idx[c]], v[self.idx[c]], None
            if (loop, c) in self.open_loop:  # recorded EMG drives the group; no demand
                u_emg = np.asarray(self.emg.excitation_at(t)).ravel()[self.open_loop[loop, c]]
                a = cmd.activation_dynamics.clamp(x)
                m_dots.append(cmd.activation_dynamics.derivative(a, u_emg))
                out = cmd.derivative(x, 0.0, qc, vc, w)  # its forces, not its rates
                activation, excitation = a, u_emg
            else:
                out = cmd.derivative(x, demand, qc, vc, w)
                activation, excitation = out.activation, out.excitation
                m_dots.append(out.state_derivative)
            torque = out.delivered_torque  # steer-equivalent through the arms
            if through_arms:  # at every joint the muscles cross
                tau += arms.joint_forces(out.joint_torques)
                sig.update(arms.signals(out.joint_torques, activation))
            elif self.arm_dir is not None and loop == "steer":
                tau += torque * self.arm_dir  # the arms turn the bars, reacting on the body
            else:
                tau[self.idx[c]] += torque
            delivered += torque
            acts.append(activation)
            excs.append(excitation)
            for mu, a_i, u_i in zip(cmd.group.muscle_names, activation, excitation, strict=True):
                sig[f"activation_{mu}"], sig[f"excitation_{mu}"] = a_i, u_i
        sig[f"{loop}_activation_mean"] = float(np.mean(np.concatenate(acts)))
        sig[f"{loop}_excitation_max"] = float(np.max(np.concatenate(excs)))
        sig[f"{loop}_delivered"] = delivered
        return sig

    def split(self, z):
        """``(q, u, F, I, a)`` of a state."""
        n, nu, nt, ni = self.n, self.nu, self.nt, self.n_int
        return (z[:n], z[n : n + nu], z[n + nu : n + nu + nt],
                z[n + nu + nt : n + nu + nt + ni], z[n + nu + nt + ni :])

    def rhs(self, t, z):
        """``dz/dt``: the speeds do not depend on the applied forces, so one cheap call for
        the controllers, then the equations of motion in one call."""
        q, u, F, I, m = self.split(z)
        v = np.asarray(self.rd.velocity(q, u)).ravel()
        tau, _, dI, m_dot = self.controls(t, q, v, I, m)
        _, ud, dF = self.rd.ode(q, u, tau, F, self.loads)
        return np.concatenate([v, np.asarray(ud).ravel(), np.asarray(dF).ravel(), dI, m_dot])

    def record(self, t, z, residual, rec: dict, signals: dict) -> dict:
        """Append the outputs at an output time to ``rec`` and ``signals``; returns the
        signals of that time."""
        rd, veh = self.rd, self.veh
        q, u, F, I, m = self.split(z)
        v = np.asarray(rd.velocity(q, u)).ravel()
        tau, sig, _, _ = self.controls(t, q, v, I, m)
        lam = np.asarray(rd.reactions(*([q, u, tau, F] if self.nt else [q, u, tau]))).ravel()
        sig.update({f"{wc.name}_normal_load": lam[i]
                    for wc, i in zip(veh.contacts, rd.normal_rows, strict=True)})
        for k, end in enumerate(rd.tyres):
            sig[f"{end}_lateral_force"] = F[k]
        sig.update(rd.contact_signals(q, lam, F))
        # Handlebar torque of the rider's active arms: through the grips' closure reactions
        # (hands on the grips; passive arm forces included), else the arms' torque itself.
        if self.arms is not None:
            sig["handlebar_torque"] = self.arms.handlebar_torque(q, lam)
        elif "steer_delivered" in sig:
            sig["handlebar_torque"] = sig["steer_delivered"]
        sig["forward_speed"] = v[veh.index(veh.forward_speed_joint)] / veh.forward_speed_scale
        for key, val in (("q", q.copy()), ("v", v), ("tau", tau),
                         ("energy", mechanical_energy(veh, q, v)), ("residual", residual)):
            rec[key].append(val)
        for key, val in sig.items():
            signals.setdefault(key, []).append(float(val))
        return sig

    def run(self, duration, output_step, roll_limit, rtol, atol, watch) -> SimulationResult:
        """Integrate from the initial state to ``duration`` [s] (or an event), LSODA
        between output times, the dependent coordinates projected at each; ``watch`` the
        divergence rule (None: not checked)."""
        rd, veh = self.rd, self.veh
        times = np.arange(0.0, duration + 0.5 * output_step, output_step)
        rec: dict[str, list] = {"q": [], "v": [], "tau": [], "energy": [], "residual": []}
        signals: dict[str, list[float]] = {}
        z = self.z0.copy()
        self.record(0.0, z, float(np.abs(np.asarray(rd.f_holonomic(z[: self.n]))).max()), rec,
                    signals)
        # Progress on stderr when it is a terminal (tqdm disables itself otherwise).
        bar = tqdm(total=len(times) - 1, desc=f"simulate {self.maneuver.name}", unit="step",
                   disable=None, leave=False)
        # Divergence watch: every complete window of output samples (controlled runs only).
        per_window = max(1, round(watch.window / output_step)) if watch else 0
        roll, outcome, status = self.idx["roll"], "completed", "completed"
        for k in range(1, len(times)):
            bar.update(1)
            t0, t1 = times[k - 1], times[k]
            z, said, outcome = self._step(t0, t1, z, rtol, atol)
            if z is None:  # the integrator or the projection failed: said says how
                status = said
                break
            sig = self.record(t1, z, said, rec, signals)  # said: the residual
            status, outcome = _events(veh, sig, z[roll], roll_limit, t1)
            if outcome == "completed" and watch and k % per_window == 0:
                found = watch.check(per_window, np.array(rec["v"])[:, self.idx["steer"]],
                                    np.asarray(signals["roll_reference"])
                                    - np.array(rec["q"])[:, roll],
                                    np.asarray(signals["roll_reference_rate"]) == 0.0)
                if found:
                    status, outcome = f"diverged at t = {t1:.3f} s: {found}", "diverged"
            if outcome != "completed":
                break
        bar.close()
        return self._result(times, rec, signals, status, outcome)

    def _step(self, t0, t1, z, rtol, atol):
        """LSODA from ``t0`` to ``t1`` [s] and the projection onto the constraints: ``(z,
        residual before the projection, "completed")``, or ``(None, status, outcome)``."""
        rd = self.rd
        try:
            sol = solve_ivp(self.rhs, (t0, t1), z, method="LSODA", rtol=rtol, atol=atol)
        except (RuntimeError, ValueError, FloatingPointError) as exc:
            return None, f"failed at t = {t0:.4f} s: {exc}".splitlines()[0], "integrator_failure"
        if not sol.success or not np.all(np.isfinite(sol.y[:, -1])):
            reason = sol.message if not sol.success else "the state is not finite"
            return None, f"failed at t = {t0:.4f} s: {reason}", "integrator_failure"
        z = sol.y[:, -1].copy()
        q = z[: self.n]
        residual = float(np.abs(np.asarray(rd.f_holonomic(q))).max())
        try:
            q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
        except RuntimeError as exc:
            return (None, f"failed at t = {t1:.4f} s: constraint projection: {exc}",
                    "integrator_failure")
        z[: self.n] = q
        return z, residual, "completed"

    def _result(self, times, rec, signals, status, outcome) -> SimulationResult:
        """The run's result: what was recorded, up to the end or the event."""
        veh = self.veh
        completed = outcome == "completed"
        m = len(rec["q"])
        return SimulationResult(
            t=times[:m], q=np.array(rec["q"]), v=np.array(rec["v"]), q_names=veh.q_names,
            tau=np.array(rec["tau"]), energy=np.array(rec["energy"]),
            constraint_residual=np.array(rec["residual"]),
            signals={k: np.array(v) for k, v in signals.items()},
            urdf=veh.urdf, road=veh.road.to_yaml() if veh.road else "",
            completed=completed, status="completed" if completed else status,
            outcome=outcome, end_time=float(times[m - 1]),
        )


def _events(veh, sig: dict, roll: float, roll_limit: float, t: float) -> tuple[str, str]:
    """``(status, outcome)`` at output time ``t`` [s]: capsize (``|roll| > roll_limit``
    [rad]), contact loss (a wheel's normal load <= 0), or completed."""
    if abs(roll) > roll_limit:
        return f"capsize at t = {t:.3f} s (|roll| > {roll_limit} rad)", "capsize"
    lost = [wc.name for wc in veh.contacts if sig[f"{wc.name}_normal_load"] <= 0.0]
    if lost:
        return f"contact loss ({', '.join(lost)} wheel) at t = {t:.3f} s", "contact_loss"
    return "completed", "completed"
