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

from motorider_pin.control.arms import ArmSteering, arm_element, equilibrium_configuration
from motorider_pin.control.gains import ControlGains
from motorider_pin.control.longitudinal import SpeedController
from motorider_pin.control.loops import LOOPS, active_loops
from motorider_pin.control.neural import NeuralCommand
from motorider_pin.control.pid import PID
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
        Capsize event: |roll| beyond it [rad] ends the run.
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
    veh = rd.vehicle
    gains = (gains or ControlGains()).at(speed)  # a schedule in speed: the set speed's gains
    if compiled and emg is None:
        try:
            return run_compiled(rd, maneuver, speed, duration, gains, neural, output_step,
                                roll_limit, rtol, atol, jit=jit, divergence=divergence)
        except NotTraceableError:
            pass  # untraceable manoeuvre or massless coordinate: the Python loop below
    n, nu, nt = veh.nv, len(rd.ind_v), rd.n_forces
    idx = {c: i for i, c in enumerate(veh.q_names)}
    ui = {c: k for k, c in enumerate(veh.independent_speeds)}

    # The loop table; the PID's derivative acts on the measurement, as Eq. 11-12 write it.
    loops = {
        loop.name: (coord, PID(*(getattr(gains, g) for g in loop.gain_names), name=loop.name,
                               setpoint_weight=loop.setpoint_weight(gains)))
        for loop, coord in active_loops(veh.q_names)
    }
    group_of = {k: v.muscle_group for k, v in LOOPS.items() if v.muscle_group}
    # Steering through the body (neural=True): with hands on the grips, the steer demand is
    # allocated to the arm muscles (elbows and shoulders) and the handlebar torque comes
    # through the closures; with massless arms (upper body), the arms' torque acts like their
    # spring.
    arms = ArmSteering(rd) if neural and veh.closures else None
    arm_dir = arm_element(veh) if neural and arms is None else None
    commands: dict[str, list[tuple[str, NeuralCommand]]] = {}  # loop -> [(coordinate, cmd)]

    def loop_commands(loop: str, coord: str, mode: str) -> list[tuple[str, NeuralCommand]]:
        if loop == "steer" and arms is not None:  # one channel: both arms' muscles
            return [("arms", arms.command(mode))]
        return [(coord, NeuralCommand(muscle_group(group_of[loop], coordinate=coord),
                                      mode=mode))]

    for loop, (coord, *_) in loops.items():
        if loop in group_of and maneuver.controlled:
            commands[loop] = loop_commands(loop, coord, "muscle" if neural else "ideal_torque")
    if emg is not None:  # open loop: groups the recording covers get their own commands
        for loop, (coord, *_) in loops.items():
            if loop in group_of and loop not in commands:
                commands[loop] = loop_commands(loop, coord, "muscle")
    open_loop = {
        (loop, c): [emg.muscles.index(mu) for mu in cmd.group.muscle_names]
        for loop, cmds in commands.items()
        for c, cmd in cmds
        if emg is not None and set(cmd.group.muscle_names) <= set(emg.muscles)
    }
    names = list(loops)
    sizes = [sum(cmd.state_size for _, cmd in commands.get(k, [])) for k in names]
    offs = np.cumsum([0, *sizes])
    # One integral per error signal (loops on the same error share it), and the throttle's.
    signal_names = list(dict.fromkeys(LOOPS[k].signal for k in names))
    n_int = len(signal_names) + 1

    q0 = equilibrium_configuration(rd, speed)
    u0 = rd.configuration(rd.equilibrium(speed), speed)[1].copy()  # rolling at the speed
    u0[ui["roll"]] = maneuver.initial_roll_rate
    muscles0 = [cmd.initial_state(0.0) for k in names for _, cmd in commands.get(k, [])]
    wheel = veh.index(veh.forward_speed_joint)
    front_wheel = veh.index("front_wheel")
    longitudinal = SpeedController.of(rd, gains)
    I0 = np.zeros(n_int)  # the speed integral starts at the torque that holds the speed
    I0[-1] = longitudinal.initial_integral(rd.drive_torque(speed))
    z0 = np.concatenate([q0, u0, np.zeros(nt), I0, *muscles0])
    loads = rd.tyre_loads()
    seat_pair = seat_pair_map(rd) if maneuver.seat_force is not None else None

    def controls(t, q, v, I, m):
        """Applied joint forces and the signals, at a state."""
        tau = np.zeros(n)
        sig: dict[str, float] = {}
        phi, dphi = q[idx["roll"]], v[idx["roll"]]
        ref, dref = maneuver.roll_reference(t)
        dI = np.zeros(n_int)
        m_dots: list[np.ndarray] = []
        sig["roll_reference"] = ref
        sig["roll_reference_rate"] = dref
        for k, loop in enumerate(names):
            coord, law = loops[loop]
            if loop == "leg":  # set point 0 on the pelvis displacement
                setpoint, meas, meas_rate = 0.0, q[idx[coord]], v[idx[coord]]
            elif loop == "lateral":  # the rider's roll: vehicle roll + lower-body roll
                setpoint, meas, meas_rate = ref, phi + q[idx[coord]], dphi + v[idx[coord]]
            else:
                setpoint, meas, meas_rate = ref, phi, dphi
            j = signal_names.index(LOOPS[loop].signal)
            out_pid = law.evaluate(I[j], setpoint, meas, meas_rate)
            demand = out_pid.output if maneuver.controlled else 0.0
            dI[j] = out_pid.integral_rate
            sig[f"{loop}_demand"] = demand
            if loop not in commands:  # an ideal torque (or force) on the coordinate
                tau[idx[coord]] += demand
                sig[f"{loop}_delivered"] = demand
                continue
            cmds, state = commands[loop], m[offs[k] : offs[k + 1]]
            through_arms = loop == "steer" and arms is not None
            delivered, start, acts, excs = 0.0, 0, [], []
            for c, cmd in cmds:
                x = state[start : start + cmd.state_size]
                start += cmd.state_size
                if through_arms:  # the arm joints' coordinates and the steer map
                    qc, vc = arms.joint_state(q, v)
                    w = arms.joint_gains(q)
                else:
                    qc, vc, w = q[idx[c]], v[idx[c]], None
                if (loop, c) in open_loop:  # recorded EMG drives the group; no demand
                    u_emg = np.asarray(emg.excitation_at(t)).ravel()[open_loop[loop, c]]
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
                    tau += arms.C.T @ out.joint_torques
                    sig.update(arms.signals(out.joint_torques, activation))
                elif arm_dir is not None and loop == "steer":
                    tau += torque * arm_dir  # the arms turn the bars, reacting on the body
                else:
                    tau[idx[c]] += torque
                delivered += torque
                acts.append(activation)
                excs.append(excitation)
                for mu, a_i, u_i in zip(cmd.group.muscle_names, activation, excitation,
                                        strict=True):
                    sig[f"activation_{mu}"], sig[f"excitation_{mu}"] = a_i, u_i
            sig[f"{loop}_activation_mean"] = float(np.mean(np.concatenate(acts)))
            sig[f"{loop}_excitation_max"] = float(np.max(np.concatenate(excs)))
            sig[f"{loop}_delivered"] = delivered
        # Longitudinal control: the forward speed (rear wheel rate) follows the reference.
        dv_ref, a_ref = maneuver.speed_reference(t)
        err_v = speed + dv_ref - v[wheel] / veh.forward_speed_scale
        lt = longitudinal.torques(err_v, I[-1], a_ref)
        if maneuver.controlled:
            tau[wheel] += lt.rear
            tau[front_wheel] += lt.front_brake
            sig.update(speed_reference=speed + dv_ref, drive_torque=lt.drive,
                       front_brake_torque=lt.front_brake, rear_brake_torque=lt.rear_brake)
        dI[-1] = err_v
        for coord, force in maneuver.disturbance(t).items():
            if coord in idx:
                tau[idx[coord]] += force
        if seat_pair is not None:  # the pelvis-seat pair through the point Jacobians
            f = maneuver.seat_force(t)
            if f:
                tau += f * np.asarray(seat_pair(q)).ravel()
            sig["pelvis_seat_force"] = f
        return tau, sig, dI, (np.concatenate(m_dots) if m_dots else np.zeros(0))

    def split(z):
        return (
            z[:n],
            z[n : n + nu],
            z[n + nu : n + nu + nt],
            z[n + nu + nt : n + nu + nt + n_int],
            z[n + nu + nt + n_int :],
        )

    def rhs(t, z):
        q, u, F, I, m = split(z)
        # The speeds do not depend on the applied forces: one cheap call for the controllers,
        # then the equations of motion in one call.
        v = np.asarray(rd.velocity(q, u)).ravel()
        tau, _, dI, m_dot = controls(t, q, v, I, m)
        _, ud, dF = rd.ode(q, u, tau, F, loads)
        return np.concatenate([v, np.asarray(ud).ravel(), np.asarray(dF).ravel(), dI, m_dot])

    times = np.arange(0.0, duration + 0.5 * output_step, output_step)
    rec: dict[str, list] = {"q": [], "v": [], "tau": [], "energy": [], "residual": []}
    signals: dict[str, list[float]] = {}
    z = z0.copy()
    status = "completed"

    def record(t, z, residual):
        q, u, F, I, m = split(z)
        v = np.asarray(rd.velocity(q, u)).ravel()
        tau, sig, _, _ = controls(t, q, v, I, m)
        args = [q, u, tau, F] if nt else [q, u, tau]
        lam = np.asarray(rd.reactions(*args)).ravel()
        sig.update(
            {
                f"{wc.name}_normal_load": lam[i]
                for wc, i in zip(veh.contacts, rd.normal_rows, strict=True)
            }
        )
        for k, end in enumerate(rd.tyres):
            sig[f"{end}_lateral_force"] = F[k]
        sig.update(rd.contact_signals(q, lam, F))
        # Handlebar torque of the rider's active arms: through the grips' closure reactions
        # (hands on the grips; passive arm forces included), else the arms' torque itself.
        if arms is not None:
            sig["handlebar_torque"] = arms.handlebar_torque(q, lam)
        elif "steer_delivered" in sig:
            sig["handlebar_torque"] = sig["steer_delivered"]
        sig["forward_speed"] = v[wheel] / veh.forward_speed_scale
        rec["q"].append(q.copy())
        rec["v"].append(v)
        rec["tau"].append(tau)
        rec["energy"].append(mechanical_energy(veh, q, v))
        rec["residual"].append(residual)
        for key, val in sig.items():
            signals.setdefault(key, []).append(float(val))
        return sig

    record(0.0, z, float(np.abs(np.asarray(rd.f_holonomic(z[:n]))).max()))
    # Progress on stderr when it is a terminal (tqdm disables itself otherwise).
    bar = tqdm(
        total=len(times) - 1,
        desc=f"simulate {maneuver.name}",
        unit="step",
        disable=None,
        leave=False,
    )
    # Divergence watch: every complete window of output samples (controlled runs only).
    watch = divergence if maneuver.controlled else None
    per_window = max(1, round(watch.window / output_step)) if watch else 0
    steer_i = idx["steer"]
    outcome = "completed"
    for k in range(1, len(times)):
        bar.update(1)
        t0, t1 = times[k - 1], times[k]
        try:
            sol = solve_ivp(rhs, (t0, t1), z, method="LSODA", rtol=rtol, atol=atol)
        except (RuntimeError, ValueError, FloatingPointError) as exc:
            status = f"failed at t = {t0:.4f} s: {exc}".splitlines()[0]
            outcome = "integrator_failure"
            break
        if not sol.success or not np.all(np.isfinite(sol.y[:, -1])):
            reason = sol.message if not sol.success else "the state is not finite"
            status, outcome = f"failed at t = {t0:.4f} s: {reason}", "integrator_failure"
            break
        z = sol.y[:, -1].copy()
        q = z[:n]
        residual = float(np.abs(np.asarray(rd.f_holonomic(q))).max())
        try:
            q[rd.dep_q] = np.asarray(rd.dependent(q[rd.dep_q], q)).ravel()
        except RuntimeError as exc:
            status = f"failed at t = {t1:.4f} s: constraint projection: {exc}"
            outcome = "integrator_failure"
            break
        z[:n] = q
        sig = record(t1, z, residual)
        if abs(q[idx["roll"]]) > roll_limit:
            status, outcome = f"capsize at t = {t1:.3f} s (|roll| > {roll_limit} rad)", "capsize"
            break
        lost = [wc.name for wc in veh.contacts if sig[f"{wc.name}_normal_load"] <= 0.0]
        if lost:
            status = f"contact loss ({', '.join(lost)} wheel) at t = {t1:.3f} s"
            outcome = "contact_loss"
            break
        if watch and k % per_window == 0:
            found = watch.check(
                per_window,
                np.array(rec["v"])[:, steer_i],
                np.asarray(signals["roll_reference"]) - np.array(rec["q"])[:, idx["roll"]],
                np.asarray(signals["roll_reference_rate"]) == 0.0,
            )
            if found:
                status, outcome = f"diverged at t = {t1:.3f} s: {found}", "diverged"
                break
    bar.close()
    completed = outcome == "completed"
    status = "completed" if completed else status
    m = len(rec["q"])
    return SimulationResult(
        t=times[:m],
        q=np.array(rec["q"]),
        v=np.array(rec["v"]),
        q_names=veh.q_names,
        tau=np.array(rec["tau"]),
        energy=np.array(rec["energy"]),
        constraint_residual=np.array(rec["residual"]),
        signals={k: np.array(v) for k, v in signals.items()},
        urdf=veh.urdf, road=veh.road.to_yaml() if veh.road else "",
        completed=completed,
        status=status,
        outcome=outcome,
        end_time=float(times[m - 1]),
    )
