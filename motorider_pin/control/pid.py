"""PID control: a general, pure PID law.

:class:`PID` holds gains and limits only; its integral is a *state* that the caller owns.
In an ODE, put ``I`` in the state vector, take ``dI/dt`` from :meth:`PID.derivative` and the
output from :meth:`PID.evaluate`; in a sampled loop, :meth:`PID.step` takes a
:class:`PIDState` and returns the output with a *new* state. Nothing is mutated.

The rider's loops that use it, and how they read the seed paper's Eq. (9)-(12), are in
:mod:`motorider_pin.control.loops`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

__all__ = ["PID", "PIDOutput", "PIDState", "pid_law"]

DerivativeOn = Literal["measurement", "error"]


def pid_law(kp, ki, kd, integral, setpoint, measurement, measurement_rate,
            setpoint_weight=1.0):
    """The continuous PID law, unsaturated, derivative on the measurement:
    ``u = kp (b r - y) + ki I - kd dy/dt`` and the error ``e = r - y`` (``dI/dt``).

    Floats, NumPy arrays or CasADi expressions alike (the Python loop, the gain search's
    linear rows and the compiled closed loop call it); :meth:`PID.evaluate` is this law
    with saturation and anti-windup. Units: ``u`` in the output's (N m, N), ``r, y`` in
    the error's (rad, m), ``I`` in error unit x s, ``dy/dt`` in error unit / s.

    Returns
    -------
    (u, e)
    """
    u = kp * (setpoint_weight * setpoint - measurement) + ki * integral - kd * measurement_rate
    return u, setpoint - measurement


@dataclass(frozen=True)
class PIDState:
    """State of a sampled PID between calls of :meth:`PID.step`.

    Attributes
    ----------
    integral : float
        ``I = int e dt`` [error unit x s].
    previous_error : float or None
        Error at the previous sample (None before the first sample).
    previous_measurement : float or None
        Measurement at the previous sample (None before the first sample).
    """

    integral: float = 0.0
    previous_error: float | None = None
    previous_measurement: float | None = None


@dataclass(frozen=True)
class PIDOutput:
    """One evaluation of a PID.

    Attributes
    ----------
    output : float
        Control output, saturated to ``[output_min, output_max]``.
    unsaturated : float
        ``P + I + D`` before saturation.
    proportional, integral_term, derivative_term : float
        The three terms (output units).
    integral_rate : float
        ``dI/dt`` to integrate [error unit]: the error, or 0 while clamped (anti-windup).
    error : float
        ``setpoint - measurement``.
    """

    output: float
    unsaturated: float
    proportional: float
    integral_term: float
    derivative_term: float
    integral_rate: float
    error: float

    @property
    def saturated(self) -> bool:
        """Whether the output was clipped."""
        return self.output != self.unsaturated


@dataclass(frozen=True)
class PID:
    """A PID law ``u = kp (b r - y) + ki I + D``, ``r`` the set point, ``y`` the
    measurement, ``e = r - y``, ``I = int e dt``.

    Attributes
    ----------
    kp, ki, kd : float
        Gains [output unit per error unit; per (error unit s); x s per error unit]. Negative
        gains are allowed (the paper's Eq. 11-12 use them).
    derivative_on : {"measurement", "error"}
        ``D = -kd dy/dt`` (no kick on set-point steps) or ``D = kd de/dt``.
    setpoint_weight : float
        ``b`` [-], the set point's weight in the proportional term (a two-degree-of-freedom
        PID, Astrom & Hagglund 2006, "PID Controllers", section 3.4): 1 is the plain law
        ``kp e``; below 1 the loop answers a reference change less abruptly (less
        overshoot), while the closed loop's eigenvalues, set by the feedback path alone,
        and the integral of the error, which drives the output to the set point, are
        unchanged.
    output_min, output_max : float
        Output saturation (default unbounded).
    name : str
        What the output is (for reports).

    Notes
    -----
    Anti-windup by clamping (conditional integration): while the unsaturated output is
    beyond a limit and ``ki e`` would push it further, ``dI/dt = 0``; the integral resumes
    as soon as the error reverses or the output comes back inside the limits.
    """

    kp: float
    ki: float = 0.0
    kd: float = 0.0
    derivative_on: DerivativeOn = "measurement"
    output_min: float = -math.inf
    output_max: float = math.inf
    name: str = ""
    setpoint_weight: float = 1.0

    def __post_init__(self) -> None:
        if self.derivative_on not in ("measurement", "error"):
            raise ValueError(f"derivative_on must be 'measurement' or 'error', "
                             f"not '{self.derivative_on}'")
        if not self.output_min < self.output_max:
            raise ValueError("PID output_min must be < output_max")
        for gain in ("kp", "ki", "kd", "setpoint_weight"):
            if not math.isfinite(getattr(self, gain)):
                raise ValueError(f"PID {gain} must be finite")

    def _combine(self, integral: float, error: float, derivative: float,
                 proportional_error: float) -> PIDOutput:
        p, i = self.kp * proportional_error, self.ki * integral
        raw = p + i + derivative
        out = min(max(raw, self.output_min), self.output_max)
        pushing = self.ki * error
        clamped = (raw > self.output_max and pushing > 0) or (raw < self.output_min and pushing < 0)
        return PIDOutput(out, raw, p, i, derivative, 0.0 if clamped else error, error)

    def evaluate(
        self,
        integral: float,
        setpoint: float,
        measurement: float,
        measurement_rate: float = 0.0,
        setpoint_rate: float = 0.0,
    ) -> PIDOutput:
        """Output and integral rate in continuous time.

        Parameters
        ----------
        integral : float
            ``I``, the integral state.
        setpoint, measurement : float
            ``r`` and ``y``.
        measurement_rate, setpoint_rate : float
            ``dy/dt`` and ``dr/dt`` (the latter used only with ``derivative_on="error"``).
        """
        error = setpoint - measurement
        if self.derivative_on == "measurement":
            d = -self.kd * measurement_rate
        else:
            d = self.kd * (setpoint_rate - measurement_rate)
        return self._combine(integral, error, d, self.setpoint_weight * setpoint - measurement)

    def derivative(
        self,
        integral: float,
        setpoint: float,
        measurement: float,
        measurement_rate: float = 0.0,
        setpoint_rate: float = 0.0,
    ) -> float:
        """``dI/dt`` for an ODE state (the error, or 0 while clamped)."""
        return self.evaluate(integral, setpoint, measurement, measurement_rate,
                             setpoint_rate).integral_rate

    def step(
        self, state: PIDState, setpoint: float, measurement: float, dt: float
    ) -> tuple[PIDOutput, PIDState]:
        """One sample of a discrete PID; returns the output and the *new* state.

        Parameters
        ----------
        state : PIDState
            State after the previous sample (``PIDState()`` before the first).
        setpoint, measurement : float
            ``r_k`` and ``y_k``.
        dt : float
            Time since the previous sample [s], ``> 0``.

        Notes
        -----
        The integral advances by the trapezoidal rule, ``I_k = I_{k-1} + (e_k + e_{k-1}) dt/2``
        (exact for piecewise-linear errors); when that would drive the output beyond a limit
        (and the error pushes that way) it advances only up to the point where the output
        meets the limit, and not at all once there (clamping anti-windup). The derivative
        is the backward difference of the error or of the measurement. On the first sample
        there is no interval yet: the integral is unchanged and the derivative term is 0.
        """
        if not dt > 0:
            raise ValueError(f"PID step needs dt > 0, got {dt}")
        error = setpoint - measurement
        p_error = self.setpoint_weight * setpoint - measurement
        if state.previous_error is None or state.previous_measurement is None:
            out = self._combine(state.integral, error, 0.0, p_error)
            return out, PIDState(state.integral, error, measurement)
        if self.derivative_on == "measurement":
            d = -self.kd * (measurement - state.previous_measurement) / dt
        else:
            d = self.kd * (error - state.previous_error) / dt
        candidate = state.integral + 0.5 * (error + state.previous_error) * dt
        out = self._combine(candidate, error, d, p_error)
        integral = candidate
        if out.integral_rate == 0.0 and error != 0.0:
            # clamped: integrate only up to where the output meets the limit, never beyond
            bound = self.output_max if out.unsaturated > self.output_max else self.output_min
            edge = (bound - out.proportional - d) / self.ki
            lo, hi = sorted((state.integral, candidate))
            integral = min(max(edge, lo), hi)
            out = self._combine(integral, error, d, p_error)
            out = PIDOutput(out.output, out.unsaturated, out.proportional, out.integral_term,
                            out.derivative_term, 0.0, error)
        return out, PIDState(integral, error, measurement)
