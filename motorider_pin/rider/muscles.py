"""Activation dynamics and Hill-type muscle-tendon units (Thelen 2003, OpenSim conventions).

The rider's neural-command chain of the seed paper (section 4.1, Fig. 5) is
``excitation u -> activation a -> muscle force -> joint torque``. This module holds the
middle links, independent of any multibody model:

* :class:`ActivationDynamics` -- first-order activation dynamics of Thelen (2003),
  Eq. (1)-(2), in the form of OpenSim's ``MuscleFirstOrderActivationDynamicModel`` and
  ``FirstOrderMuscleActivationDynamics`` (defaults ``tau_a = 10 ms``, ``tau_d = 40 ms``,
  minimum activation 0.01), with its derivative and an exact step for a constant
  excitation (closed form, Lambert W), both pure functions of the state.
* :class:`Thelen2003Curves` -- the normalised curves of OpenSim's ``Thelen2003Muscle``:
  Gaussian active force-length, exponential passive force-length, Thelen's
  force-velocity and its inverse, exponential/linear tendon force-strain.
* :class:`MuscleParameters` -- one muscle's OpenSim properties (N, m, rad, l_opt/s).
* Rigid-tendon and elastic-tendon muscle-tendon units with the constant-thickness
  (``MuscleFixedWidthPennationModel``) pennation model.
* :class:`PolynomialMomentArm` and :class:`MuscleActuator`: a muscle acting on one
  coordinate through a moment arm ``r(q) = -dl/dq`` (the OpenSim definition), torque
  ``r F_tendon``.

Conventions (OpenSim): lengths in m, forces in N, times in s; *normalised fibre length*
``l_M / l_opt``; *normalised fibre velocity* ``v_M / (v_max l_opt)``, negative when
shortening; ``max_contraction_velocity`` ``v_max`` in optimal fibre lengths per second;
pennation angle ``alpha`` between fibre and tendon; tendon strain ``l_T / l_s - 1``.

References
----------
Thelen, D. G. (2003). Adjustment of muscle mechanics model parameters to simulate dynamic
contractions in older adults. J. Biomech. Eng. 125(1), 70-77.
OpenSim source (opensim-org/opensim-core): ``OpenSim/Actuators/Thelen2003Muscle.cpp``
(curves, ``calcdlceN``, tendon constants), ``MuscleFirstOrderActivationDynamicModel.cpp``
and ``FirstOrderMuscleActivationDynamics.cpp`` (activation), and the fixed-width pennation
model used by ``Thelen2003Muscle``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from scipy.optimize import brentq
from scipy.special import lambertw

from motorider_pin.rider.symbolic import as_real, is_symbolic, ops, select

__all__ = [
    "ActivationDynamics",
    "FiberState",
    "MomentArmPath",
    "MuscleActuator",
    "MuscleParameters",
    "PolynomialMomentArm",
    "Thelen2003Curves",
    "elastic_equilibrium_fiber_length",
    "elastic_fiber_velocity",
    "pennation_angle",
    "rigid_tendon_state",
]

ArrayLike = float | np.ndarray  # or a CasADi symbol, where a law says so


def _array(x):
    """A float array of a number, a CasADi symbol as it is."""
    return x if is_symbolic(x) else np.asarray(x, dtype=float)


# ---------------------------------------------------------------------------------------
# Activation dynamics
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ActivationDynamics:
    """First-order excitation-to-activation dynamics (Thelen 2003, Eq. 1-2).

    ``da/dt = (u - a) / tau(u, a)`` with ``tau = tau_a (0.5 + 1.5 a)`` when ``u > a``
    (activation) and ``tau = tau_d / (0.5 + 1.5 a)`` otherwise (deactivation).

    Attributes
    ----------
    activation_time_constant : float
        ``tau_a`` [s]; default 0.010 s (the default of OpenSim's
        ``MuscleFirstOrderActivationDynamicModel`` and ``FirstOrderMuscleActivationDynamics``,
        and the value in the Gait2392 and Arm26 model files; ``Thelen2003Muscle`` itself
        defaults to 0.015 s).
    deactivation_time_constant : float
        ``tau_d`` [s]; default 0.040 s (same sources; ``Thelen2003Muscle``: 0.050 s).
    minimum_activation : float
        Lower bound ``a_min`` of the activation [-]; default 0.01 (OpenSim
        ``Thelen2003Muscle`` ``minimum_activation``, which it may not go below).

    Notes
    -----
    OpenSim clamps the activation to ``[a_min, 1]`` where it reads it and clamps the
    excitation to ``[0, 1]``. Here the excitation is clamped to ``[a_min, 1]`` as well, so
    that ``[a_min, 1]`` is an invariant set of the ODE (with the excitation clamped only to
    ``[0, 1]`` the state would drift below ``a_min`` under zero excitation while the force
    used the clamped value). Inside ``[a_min, 1]`` this is OpenSim's law exactly.

    The local time constant ``tau(u, a)`` equals ``tau_a`` and ``tau_d`` at ``a = 1/3``.

    The form is that of the current OpenSim source (``calcDerivative`` of
    ``MuscleFirstOrderActivationDynamicModel``, ``calcActivationDerivative`` of
    ``FirstOrderMuscleActivationDynamics``). An older revision of the former multiplied
    ``tau_d`` by ``(0.5 + 1.5 a)`` and rescaled the activation by ``a_min``; it is not used.
    """

    activation_time_constant: float = 0.010
    deactivation_time_constant: float = 0.040
    minimum_activation: float = 0.01

    def __post_init__(self) -> None:
        if not (self.activation_time_constant > 0 and self.deactivation_time_constant > 0):
            raise ValueError("activation and deactivation time constants must be > 0 s")
        if not 0.0 <= self.minimum_activation < 1.0:
            raise ValueError("minimum_activation must be in [0, 1)")

    def clamp(self, value: ArrayLike) -> np.ndarray:
        """``value`` clipped to ``[a_min, 1]``, as an array (a CasADi symbol stays one)."""
        return ops(value).clip(_array(value), self.minimum_activation, 1.0)

    def _tau(self, a, u):
        """``tau(u, a)`` [s] of clamped ``a``, ``u``."""
        return ops(a, u).where(
            u > a,
            self.activation_time_constant * (0.5 + 1.5 * a),
            self.deactivation_time_constant / (0.5 + 1.5 * a),
        )

    def time_constant(self, activation: ArrayLike, excitation: ArrayLike) -> np.ndarray:
        """The local time constant ``tau(u, a)`` [s], broadcast over the inputs (numbers or
        CasADi symbols)."""
        return self._tau(self.clamp(activation), self.clamp(excitation))

    def derivative(self, activation: ArrayLike, excitation: ArrayLike) -> np.ndarray:
        """``da/dt`` [1/s] for activation ``a`` and excitation ``u`` (any broadcastable shapes,
        numbers or CasADi symbols).

        A pure function of its arguments: the ODE right-hand side to put in a larger state.
        """
        a, u = self.clamp(activation), self.clamp(excitation)
        return (u - a) / self._tau(a, u)

    def step(self, activation: ArrayLike, excitation: ArrayLike, dt: float) -> np.ndarray:
        """Activation after ``dt`` [s] of constant excitation, in closed form.

        Parameters
        ----------
        activation : float or ndarray
            Activation at the start of the step [-].
        excitation : float or ndarray
            Excitation held over the step [-] (zero-order hold).
        dt : float
            Step length [s], ``>= 0``; any length (the solution is exact, not a scheme).

        Returns
        -------
        ndarray
            Activation at the end of the step, broadcast shape of the inputs.

        Notes
        -----
        With ``u`` constant, ``a`` approaches ``u`` monotonically without crossing it, so one
        branch of ``tau`` holds over the whole step. Writing ``c = 0.5 + 1.5 u``:

        * activation (``u > a``): separating variables gives
          ``t / tau_a = c ln((u - a0)/(u - a)) - 1.5 (a - a0)``, solved by
          ``a = u + (c / 1.5) W0(w0 exp(w0) exp(-t / (c tau_a)))`` with
          ``w0 = -1.5 (u - a0) / c`` in ``(-1, 0]`` (principal branch of Lambert's W);
        * deactivation (``u < a``): ``(0.5 + 1.5 a)/(a - u) = K exp(c t / tau_d)`` with
          ``K = (0.5 + 1.5 a0)/(a0 - u) > 1.5``, i.e.
          ``a = u + c e / (K - 1.5 e)``, ``e = exp(-c t / tau_d)``.
        """
        if dt < 0:
            raise ValueError(f"dt must be >= 0, got {dt}")
        a0, u = np.broadcast_arrays(self.clamp(activation), self.clamp(excitation))
        a0, u = a0.astype(float), u.astype(float)
        c = 0.5 + 1.5 * u
        out = a0.copy()
        up = u > a0
        if np.any(up):
            w0 = -1.5 * (u[up] - a0[up]) / c[up]
            z = w0 * np.exp(w0) * np.exp(-dt / (c[up] * self.activation_time_constant))
            out[up] = u[up] + (c[up] / 1.5) * np.real(lambertw(z, 0))
        down = u < a0
        if np.any(down):
            K = (0.5 + 1.5 * a0[down]) / (a0[down] - u[down])
            e = np.exp(-c[down] * dt / self.deactivation_time_constant)
            out[down] = u[down] + c[down] * e / (K - 1.5 * e)
        return out


# ---------------------------------------------------------------------------------------
# Normalised curves
# ---------------------------------------------------------------------------------------
# OpenSim's exact versions of Thelen's rounded tendon constants (eToe = 0.609 e0,
# klin = 1.712 / e0): they make the curve C1 at the toe and equal to 1 at the strain e0.
_KTOE = 3.0
_FTOE = 0.33
_E3 = math.exp(3.0)
_TOE_FRACTION = 99.0 * _E3 / (166.0 * _E3 - 67.0)  # eToe / e0 = 0.6086...


@dataclass(frozen=True)
class Thelen2003Curves:
    """The normalised curves of OpenSim's ``Thelen2003Muscle`` (Thelen 2003).

    Attributes
    ----------
    active_shape : float
        ``gamma`` (OpenSim ``KshapeActive``), width of the Gaussian active force-length
        curve [-]; 0.45 (OpenSim default; the Gait2392/Arm26 files carry 0.5).
    passive_shape : float
        ``k_PE`` (OpenSim ``KshapePassive``), exponential shape factor [-]; 4.0 (the value
        of OpenSim's Thelen2003Muscle_Deprecated and of the Gait2392/Arm26 model files;
        OpenSim 4's Thelen2003Muscle default is 5.0). ``f_PE(1 + e0M) = 1`` for any value.
    passive_strain_at_one : float
        ``e0M`` (OpenSim ``FmaxMuscleStrain``), fibre strain at which the passive force is
        ``F0`` [-]; 0.6 (OpenSim default and model files).
    tendon_strain_at_one : float
        ``e0T`` (OpenSim ``FmaxTendonStrain``), tendon strain at ``F0`` [-]; 0.033 (Thelen
        2003; Gait2392/Arm26 files; OpenSim 4 defaults to 0.04, "was 0.033").
    af : float
        Force-velocity shape factor ``A_f`` [-]; 0.25 (OpenSim default; the model files
        carry 0.3).
    flen : float
        Maximum normalised lengthening force ``F_len`` [-]; 1.4 (OpenSim 4 default, "was
        1.8"; the model files carry 1.8).
    fv_extrapolation_threshold : float
        Fraction of ``F_len`` beyond which the inverse force-velocity curve is continued
        linearly (OpenSim ``fv_linear_extrap_threshold``, 0.95).
    maximum_pennation_angle : float
        Pennation angle at which the fibre reaches its minimum length [rad]; ``acos(0.1)``
        (OpenSim default).
    """

    active_shape: float = 0.45
    passive_shape: float = 4.0
    passive_strain_at_one: float = 0.6
    tendon_strain_at_one: float = 0.033
    af: float = 0.25
    flen: float = 1.4
    fv_extrapolation_threshold: float = 0.95
    maximum_pennation_angle: float = math.acos(0.1)

    def __post_init__(self) -> None:
        for name in ("active_shape", "passive_shape", "passive_strain_at_one",
                     "tendon_strain_at_one", "af"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if not self.flen > 1.0:
            raise ValueError("flen must be > 1")
        if not 1.0 / self.flen < self.fv_extrapolation_threshold < 1.0:
            raise ValueError("fv_extrapolation_threshold must be in (1/flen, 1)")
        if not 0.0 < self.maximum_pennation_angle < math.pi / 2:
            raise ValueError("maximum_pennation_angle must be in (0, pi/2)")

    # -- force-length ------------------------------------------------------------------
    def active_force_length(self, normalized_fiber_length: ArrayLike) -> np.ndarray:
        """``f_L = exp(-(l - 1)^2 / gamma)`` [-] at normalised fibre length ``l`` (numbers or
        CasADi symbols)."""
        x = _array(normalized_fiber_length)
        return ops(x).exp(-((x - 1.0) ** 2) / self.active_shape)

    def passive_force_length(self, normalized_fiber_length: ArrayLike) -> np.ndarray:
        """``f_PE = (exp(k_PE (l - 1)/e0M) - 1)/(exp(k_PE) - 1)`` for ``l > 1``, else 0 [-]
        (numbers or CasADi symbols)."""
        x = _array(normalized_fiber_length)
        xp = ops(x)
        k, e0 = self.passive_shape, self.passive_strain_at_one
        stretched = xp.maximum(x - 1.0, 0.0)
        return xp.expm1(k * stretched / e0) / np.expm1(k)

    def tendon_force_length(self, tendon_strain: ArrayLike) -> np.ndarray:
        """Normalised tendon force ``f_T`` [-] at tendon strain ``l_T/l_s - 1``.

        Exponential toe ``F_toe (exp(k_toe e/e_toe) - 1)/(exp(k_toe) - 1)`` up to
        ``e_toe``, then linear ``k_lin (e - e_toe) + F_toe``; zero when slack. ``k_toe = 3``,
        ``F_toe = 0.33``; ``e_toe = 99 e0 e^3/(166 e^3 - 67)`` and
        ``k_lin = 0.67/(e0 - e_toe)`` are OpenSim's exact forms of Thelen's ``0.609 e0`` and
        ``1.712/e0``: the curve is C1 and ``f_T(e0T) = 1``.
        """
        e = np.asarray(tendon_strain, dtype=float)
        e0 = self.tendon_strain_at_one
        e_toe = _TOE_FRACTION * e0
        k_lin = (1.0 - _FTOE) / (e0 - e_toe)
        toe = _FTOE * np.expm1(_KTOE * np.clip(e, 0.0, e_toe) / e_toe) / math.expm1(_KTOE)
        return np.where(e > e_toe, k_lin * (e - e_toe) + _FTOE, np.where(e > 0.0, toe, 0.0))

    # -- force-velocity ----------------------------------------------------------------
    @property
    def _lengthening_c(self) -> float:
        return (2.0 + 2.0 / self.af) / (self.flen - 1.0)

    def force_velocity(
        self, normalized_fiber_velocity: ArrayLike, activation: ArrayLike = 1.0
    ) -> np.ndarray:
        """Force-velocity multiplier ``f_V`` [-] (Thelen 2003, Eq. 6-7, solved for the force).

        Parameters
        ----------
        normalized_fiber_velocity : float or ndarray or CasADi symbol
            ``v_M / (v_max l_opt)`` [-], negative when shortening.
        activation : float or ndarray or CasADi symbol
            Thelen scales the maximum velocity by ``0.25 + 0.75 a``; with
            ``v' = v / (0.25 + 0.75 a)``:

            * shortening, ``-1 < v' <= 0``: ``f_V = (1 + v') / (1 - v'/A_f)``
              (Hill's hyperbola; 1 at rest, 0 at ``v' = -1``); 0 for ``v' <= -1``
              (a fibre cannot push);
            * lengthening, ``v' > 0``: ``f_V = (1 + c F_len v') / (1 + c v')`` with
              ``c = (2 + 2/A_f)/(F_len - 1)``, rising to ``F_len`` as ``v' -> inf``.

        Notes
        -----
        This is the exact inverse of Thelen's Eq. (6) (velocity from force) on
        ``0 <= f_V < F_len``; OpenSim's rigid-tendon Thelen muscle obtains it by Newton
        iteration on that equation. :meth:`fiber_velocity` below is the inverse used for
        the elastic tendon.
        """
        v, a = _array(normalized_fiber_velocity), _array(activation)
        xp = ops(v, a)
        vp = v / (0.25 + 0.75 * a)
        c = self._lengthening_c
        short = (1.0 + vp) / (1.0 - xp.minimum(vp, 0.0) / self.af)
        long = (1.0 + c * self.flen * xp.maximum(vp, 0.0)) / (1.0 + c * xp.maximum(vp, 0.0))
        return xp.where(vp <= -1.0, 0.0, xp.where(vp <= 0.0, short, long))

    def fiber_velocity(self, force_velocity: ArrayLike, activation: ArrayLike) -> np.ndarray:
        """Normalised fibre velocity [-] producing the multiplier ``force_velocity``.

        Thelen (2003) Eq. (6)-(7), as in OpenSim's ``Thelen2003Muscle::calcdlceN``: the
        inverse of :meth:`force_velocity` on ``0 <= f_V <= threshold F_len``, continued
        linearly (value and slope) below ``f_V = 0`` and above ``threshold F_len``, so that the
        elastic-tendon ODE stays finite when the tendon force leaves the curve's range.

        Parameters
        ----------
        force_velocity : float or ndarray
            ``f_V = (F_T/cos(alpha) - f_PE) / (a f_L)`` [-].
        activation : float or ndarray
            Activation ``a`` [-] (scales the maximum velocity by ``0.25 + 0.75 a``).
        """
        fv = np.asarray(force_velocity, dtype=float)
        scale = 0.25 + 0.75 * np.asarray(activation, dtype=float)
        c, flen, af = self._lengthening_c, self.flen, self.af
        f_hi = self.fv_extrapolation_threshold * flen

        def lengthening(x: np.ndarray) -> np.ndarray:
            return (x - 1.0) / (c * (flen - x))

        v_short = (fv - 1.0) / (1.0 + np.clip(fv, 0.0, 1.0) / af)
        v_low = -1.0 + (1.0 + 1.0 / af) * fv  # slope of the shortening branch at f_V = 0
        v_long = lengthening(np.clip(fv, 1.0, f_hi))
        slope_hi = (flen - 1.0) / (c * (flen - f_hi) ** 2)
        v_high = lengthening(np.asarray(f_hi)) + slope_hi * (fv - f_hi)
        vp = np.where(
            fv < 0.0, v_low, np.where(fv <= 1.0, v_short, np.where(fv <= f_hi, v_long, v_high))
        )
        return scale * vp


# ---------------------------------------------------------------------------------------
# Muscle parameters and muscle-tendon states
# ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MuscleParameters:
    """One muscle's OpenSim properties.

    Attributes
    ----------
    name : str
        Muscle name (OpenSim's where it comes from an OpenSim model).
    max_isometric_force : float
        ``F0`` [N].
    optimal_fiber_length : float
        ``l_opt`` [m].
    tendon_slack_length : float
        ``l_s`` [m].
    pennation_angle_at_optimal : float
        ``alpha_0`` [rad], pennation at ``l_M = l_opt``; in ``[0, pi/2)``.
    max_contraction_velocity : float
        ``v_max`` [optimal fibre lengths / s]; default 10 (Thelen 2003; OpenSim).
    source : str
        Where the numbers come from.
    """

    name: str
    max_isometric_force: float
    optimal_fiber_length: float
    tendon_slack_length: float
    pennation_angle_at_optimal: float = 0.0
    max_contraction_velocity: float = 10.0
    source: str = ""

    def __post_init__(self) -> None:
        for attr in ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
                     "max_contraction_velocity"):
            value = getattr(self, attr)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"muscle '{self.name}': {attr} must be finite and > 0")
        if not 0.0 <= self.pennation_angle_at_optimal < math.pi / 2:
            raise ValueError(f"muscle '{self.name}': pennation_angle_at_optimal not in [0, pi/2)")

    @property
    def pennation_height(self) -> float:
        """Constant fibre-parallelogram height ``h = l_opt sin(alpha_0)`` [m]."""
        return self.optimal_fiber_length * math.sin(self.pennation_angle_at_optimal)

    def minimum_fiber_length(self, curves: Thelen2003Curves) -> float:
        """Shortest fibre [m]: ``h / sin(alpha_max)``, at least ``0.01 l_opt``.

        OpenSim's fixed-width pennation model stops the fibre where the pennation reaches
        ``alpha_max``; the ``0.01 l_opt`` floor (our choice) covers unpennated muscles.
        """
        h = self.pennation_height
        return max(h / math.sin(curves.maximum_pennation_angle), 0.01 * self.optimal_fiber_length)


def pennation_angle(muscle: MuscleParameters, fiber_length: ArrayLike) -> np.ndarray:
    """Pennation angle [rad] of the constant-thickness model, ``sin(alpha) = h / l_M``."""
    lm = np.asarray(fiber_length, dtype=float)
    return np.arcsin(np.clip(muscle.pennation_height / lm, 0.0, 1.0))


@dataclass(frozen=True)
class FiberState:
    """A muscle-tendon unit's fibre quantities and tendon force (floats; CasADi symbols when
    :func:`rigid_tendon_state` is evaluated on symbols).

    Attributes
    ----------
    fiber_length : float
        ``l_M`` [m].
    normalized_fiber_length : float
        ``l_M / l_opt`` [-].
    normalized_fiber_velocity : float
        ``v_M / (v_max l_opt)`` [-], negative shortening.
    pennation_angle : float
        ``alpha`` [rad].
    active_force_length : float
        ``f_L`` [-].
    passive_force_length : float
        ``f_PE`` [-].
    force_velocity : float
        ``f_V`` [-].
    tendon_force : float
        Force along the tendon ``F_T`` [N].
    cos_pennation : float
        ``cos(alpha)`` [-], as computed (not through ``alpha``: ``acos`` has no derivative at
        ``alpha = 0``, an unpennated fibre's).
    """

    fiber_length: float
    normalized_fiber_length: float
    normalized_fiber_velocity: float
    pennation_angle: float
    active_force_length: float
    passive_force_length: float
    force_velocity: float
    tendon_force: float
    cos_pennation: float


def rigid_tendon_state(
    muscle: MuscleParameters,
    activation: float,
    mtu_length: float,
    mtu_velocity: float,
    curves: Thelen2003Curves,
) -> FiberState:
    """Fibre state and tendon force with an inextensible tendon.

    Parameters
    ----------
    muscle : MuscleParameters
    activation : float
        ``a`` [-] (used as given; clamp it with :class:`ActivationDynamics` first).
    mtu_length : float
        Muscle-tendon length ``l_MT`` [m].
    mtu_velocity : float
        Its rate ``dl_MT/dt`` [m/s], positive lengthening.
    curves : Thelen2003Curves

    Any of ``activation``, ``mtu_length``, ``mtu_velocity`` may be CasADi symbols: the state's
    fields are then expressions, the slack case an ``if_else``.

    Notes
    -----
    The tendon stays at ``l_s``: the fibre's projection on the tendon is
    ``l_M cos(alpha) = l_MT - l_s``, so ``l_M = sqrt((l_MT - l_s)^2 + h^2)`` and
    ``v_M = v_MT cos(alpha)``. Tendon force ``F_T = F0 (a f_L f_V + f_PE) cos(alpha)``.
    A unit shorter than ``l_s`` plus the shortest fibre's projection is slack: zero force
    (OpenSim likewise produces no force below the minimum fibre length).
    """
    h = muscle.pennation_height
    along = mtu_length - muscle.tendon_slack_length
    l_min = muscle.minimum_fiber_length(curves)
    lopt = muscle.optimal_fiber_length
    cos_min = math.sqrt(max(1.0 - (h / l_min) ** 2, 0.0))
    m = ops(along, activation, mtu_velocity, numeric=math)

    def slack() -> tuple:
        l_norm = l_min / lopt
        return (l_min, l_norm, 0.0, math.acos(cos_min),
                float(curves.active_force_length(l_norm)), 0.0, 1.0, 0.0, cos_min)

    def taut() -> tuple:
        lm = m.hypot(along, h)
        cos_a = along / lm
        vm = mtu_velocity * cos_a
        l_norm = lm / lopt
        v_norm = vm / (muscle.max_contraction_velocity * lopt)
        fl = as_real(curves.active_force_length(l_norm))
        fpe = as_real(curves.passive_force_length(l_norm))
        fv = as_real(curves.force_velocity(v_norm, activation))
        force = muscle.max_isometric_force * (activation * fl * fv + fpe) * cos_a
        return lm, l_norm, v_norm, m.acos(cos_a), fl, fpe, fv, force, cos_a

    # shorter than the shortest fibre: the unit is slack
    return FiberState(*select(along <= l_min * cos_min, slack, taut))


def elastic_fiber_velocity(
    muscle: MuscleParameters,
    activation: float,
    fiber_length: float,
    mtu_length: float,
    curves: Thelen2003Curves,
) -> tuple[float, FiberState]:
    """Fibre velocity ``dl_M/dt`` [m/s] of the elastic-tendon equilibrium model.

    The fibre length is a state; the tendon length follows, ``l_T = l_MT - l_M cos(alpha)``,
    and the force equilibrium ``F0 f_T(l_T/l_s - 1) = F0 (a f_L f_V + f_PE) cos(alpha)`` is
    solved for ``f_V``, then inverted for the velocity (:meth:`Thelen2003Curves.fiber_velocity`),
    as in OpenSim's ``Thelen2003Muscle::calcFiberVelocityInfo``.

    Parameters
    ----------
    muscle : MuscleParameters
    activation : float
        ``a`` [-], ``> 0`` (the minimum activation keeps it so).
    fiber_length : float
        ``l_M`` [m], the state.
    mtu_length : float
        ``l_MT`` [m].
    curves : Thelen2003Curves

    Returns
    -------
    velocity : float
        ``dl_M/dt`` [m/s]; zero when the fibre sits at its minimum length and would shorten.
    state : FiberState
        Fibre quantities, with the tendon force ``F0 f_T`` [N].
    """
    if activation <= 0.0:
        raise ValueError("elastic tendon needs activation > 0 (Thelen's f_V inverse is singular)")
    l_min = muscle.minimum_fiber_length(curves)
    lm = max(fiber_length, l_min)
    h = muscle.pennation_height
    cos_a = math.sqrt(max(1.0 - (h / lm) ** 2, 0.0))
    lopt = muscle.optimal_fiber_length
    l_norm = lm / lopt
    tendon_strain = (mtu_length - lm * cos_a) / muscle.tendon_slack_length - 1.0
    ft = float(curves.tendon_force_length(tendon_strain))
    fl = float(curves.active_force_length(l_norm))
    fpe = float(curves.passive_force_length(l_norm))
    fv = (ft / cos_a - fpe) / (activation * fl)
    v_norm = float(curves.fiber_velocity(fv, activation))
    velocity = v_norm * muscle.max_contraction_velocity * lopt
    if fiber_length <= l_min and velocity < 0.0:
        velocity, v_norm = 0.0, 0.0
    state = FiberState(lm, l_norm, v_norm, math.acos(cos_a), fl, fpe, fv,
                       muscle.max_isometric_force * ft, cos_a)
    return velocity, state


def elastic_equilibrium_fiber_length(
    muscle: MuscleParameters,
    activation: float,
    mtu_length: float,
    curves: Thelen2003Curves,
) -> float:
    """Fibre length [m] at which the elastic tendon is in isometric equilibrium.

    Solves ``f_T(l_T/l_s - 1) = (a f_L + f_PE) cos(alpha)`` (fibre at rest, ``f_V = 1``) for
    ``l_M`` by Brent's method between the minimum fibre length and the length at which the
    tendon is slack (there the tendon side is 0 and the fibre side positive, at the minimum
    the tendon side is at least the fibre side's): the standard initial equilibrium of an
    elastic-tendon muscle at zero velocity (OpenSim's ``computeInitialFiberEquilibrium``).
    Returns the slack-tendon length when the unit is too short to load the tendon.
    """
    h = muscle.pennation_height
    l_min = muscle.minimum_fiber_length(curves)
    lopt, ls = muscle.optimal_fiber_length, muscle.tendon_slack_length

    def residual(lm: float) -> float:
        cos_a = math.sqrt(max(1.0 - (h / lm) ** 2, 0.0))
        strain = (mtu_length - lm * cos_a) / ls - 1.0
        fiber = (activation * curves.active_force_length(lm / lopt)
                 + curves.passive_force_length(lm / lopt)) * cos_a
        return float(curves.tendon_force_length(strain) - fiber)

    along_slack = mtu_length - ls
    if along_slack <= l_min * math.cos(math.asin(min(h / l_min, 1.0))):
        return l_min
    l_slack = math.hypot(along_slack, h)
    if residual(l_min) <= 0.0:
        return l_min
    return brentq(residual, l_min, l_slack, xtol=1e-15, rtol=4 * np.finfo(float).eps)


# ---------------------------------------------------------------------------------------
# Moment arms and actuators
# ---------------------------------------------------------------------------------------
class MomentArmPath(Protocol):
    """A muscle-tendon path over one coordinate ``q``: ``mtu_length(q)``, ``moment_arm(q)``.

    ``moment_arm(q) = -d mtu_length / dq`` [m] (OpenSim's definition, so that the
    generalised force is ``moment_arm * F_tendon``).
    """

    def mtu_length(self, q: float) -> float:
        """Muscle-tendon length [m] at coordinate ``q``."""

    def moment_arm(self, q: float) -> float:
        """Moment arm ``-dl/dq`` [m] (per rad for an angle, dimensionless for a length)."""

    def length_and_moment_arm(self, q: float) -> tuple[float, float]:
        """Both at once: ``(mtu_length(q), moment_arm(q))``."""


@dataclass(frozen=True)
class PolynomialMomentArm:
    """Moment arm polynomial in the coordinate, ``r(q) = sum_k c_k q^k`` [m].

    The muscle-tendon length is its integral, ``l(q) = l(0) - int_0^q r(s) ds``, so that
    ``r = -dl/dq`` holds exactly.

    Attributes
    ----------
    coefficients : tuple of float
        ``(c0, c1, ...)`` [m, m/rad, m/rad^2, ...]; a 1-tuple is a constant moment arm.
    length_at_zero : float
        ``l(0)`` [m].
    """

    coefficients: tuple[float, ...]
    length_at_zero: float

    def __post_init__(self) -> None:
        if len(self.coefficients) == 0:
            raise ValueError("PolynomialMomentArm needs at least one coefficient")

    def moment_arm(self, q: float) -> float:
        """``r(q)`` [m]."""
        return float(np.polynomial.polynomial.polyval(q, self.coefficients))

    def mtu_length(self, q: float) -> float:
        """``l(q) = l(0) - int_0^q r`` [m]."""
        integral = np.polynomial.polynomial.polyint(self.coefficients)
        return float(self.length_at_zero - np.polynomial.polynomial.polyval(q, integral))

    def length_and_moment_arm(self, q: float) -> tuple[float, float]:
        """``(l(q) [m], r(q) [m])``."""
        return self.mtu_length(q), self.moment_arm(q)


@dataclass(frozen=True)
class MuscleActuator:
    """A Hill-type muscle acting on one coordinate through a path.

    Attributes
    ----------
    muscle : MuscleParameters
    path : MomentArmPath
        Gives ``l_MT(q)`` [m] and ``r(q) = -dl_MT/dq`` [m].
    curves : Thelen2003Curves
        Normalised curves (default Thelen 2003 as in :class:`Thelen2003Curves`).
    """

    muscle: MuscleParameters
    path: MomentArmPath
    curves: Thelen2003Curves = field(default_factory=Thelen2003Curves)

    @property
    def name(self) -> str:
        """The muscle's name."""
        return self.muscle.name

    def mtu_length(self, q: float) -> float:
        """``l_MT(q)`` [m]."""
        return self.path.mtu_length(q)

    def moment_arm(self, q: float) -> float:
        """``r(q) = -dl_MT/dq`` [m]."""
        return self.path.moment_arm(q)

    def mtu_velocity(self, q: float, qdot: float) -> float:
        """``dl_MT/dt = -r(q) qdot`` [m/s]."""
        return -self.path.moment_arm(q) * qdot

    def rigid_state(self, activation: float, q: float, qdot: float) -> FiberState:
        """Rigid-tendon fibre state and tendon force at ``(q, qdot)``."""
        length, r = self.path.length_and_moment_arm(q)
        return rigid_tendon_state(self.muscle, activation, length, -r * qdot, self.curves)

    def rigid_torque(self, activation: float, q: float, qdot: float) -> float:
        """Generalised force ``r(q) F_T`` [N m] with a rigid tendon."""
        return self.moment_arm(q) * self.rigid_state(activation, q, qdot).tendon_force

    def elastic_state(
        self, activation: float, fiber_length: float, q: float
    ) -> tuple[float, FiberState]:
        """Elastic tendon: ``(dl_M/dt [m/s], FiberState)`` at fibre length ``l_M`` and ``q``."""
        return elastic_fiber_velocity(self.muscle, activation, fiber_length,
                                      self.mtu_length(q), self.curves)

    def equilibrium_fiber_length(self, activation: float, q: float) -> float:
        """Isometric elastic-tendon equilibrium fibre length [m] at ``q``."""
        return elastic_equilibrium_fiber_length(self.muscle, activation, self.mtu_length(q),
                                                self.curves)
