"""Tyre lateral force laws: linear with relaxation, and Pacejka's magic formula with camber.

The tyre keeps its normal contact (holonomic) and rolls without longitudinal slip; the
lateral force ``F_y`` (along the ground-plane lateral direction of the wheel, positive to
the wheel's left) follows a first-order lag (relaxation length ``sigma``):

    (sigma / V) dF_y/dt + F_y = F_ss(alpha, gamma)

with ``V`` the wheel centre's forward speed, ``alpha`` the side-slip angle and ``gamma`` the
camber angle, both positive when they push the tyre to its left:

* ``alpha = -atan(v_lat / V)``, ``v_lat`` the lateral sliding velocity of the wheel's
  material point at the contact;
* ``gamma = -asin(a_z)``, ``a_z`` the vertical component of the spin axis (a wheel leaning
  right, positive roll, has ``a_z > 0`` and is pushed right).

Steady-state laws:

``linear``
    ``F_ss = C_alpha alpha + C_gamma gamma``.
``magic_formula``
    Pacejka's motorcycle form (Pacejka, *Tyre and Vehicle Dynamics*, 2006, Sect. 11.5),
    ``F_ss = D sin(C atan(B alpha - E (B alpha - atan(B alpha)))
    + C_g atan(B_g gamma - E_g (B_g gamma - atan(B_g gamma))))``, ``D = mu F_z``, with ``B``
    and ``B_g`` chosen so that its slopes at the origin are ``C_alpha`` and ``C_gamma``
    (``B = C_alpha / (C D)``, ``B_g = C_gamma / (C_g D)``): the two laws share their
    linearisation, which the eigen-analysis uses exactly.

Aligning and twisting moments about the contact normal: ``M_z = -t_p F_y + k_t gamma``.
The functions use CasADi operations, so they accept floats and CasADi expressions alike.

A tyre property file (``.tir``, MF 5.2/6.1, see :mod:`motorider_pin.tyres.tir` and
:mod:`motorider_pin.tyres.magic_formula`) can replace the fitted formula of a wheel: a parameter
set's
``tyre_files: {rear: PATH, front: PATH}``, or ``tyre_models(..., tir={"rear": path})``.
Then ``magic_formula`` uses the file's MF lateral force at the normal load it is given
(the static loads today), the load-dependent relaxation length
:meth:`TyreModel.relaxation` and the moment ``M_z = -t_0(F_z) F_y + M_zr(0, gamma, F_z)``
(the file's pneumatic trail at zero slip and its residual, camber twisting, moment).
Force and residual moment are taken odd in (alpha, gamma), i.e. without the measured
tyre's conicity and ply-steer offsets, so that straight running stays an equilibrium (the
slopes are unchanged). ``linear`` keeps the ``tyres.*`` values and ignores the files.
With static loads (the default) the dynamics call ``moment(F, gamma)`` without a load, so
a ``.tir`` moment is evaluated at the file's nominal load ``LFZO FNOMIN``; with the option
``tyre_load: dynamic`` every law reads the state's normal load
(:func:`solve_dynamic_loads`, :attr:`motorider_pin.dynamics.reduced.ReducedDynamics.dynamic_loads`).

Longitudinal slip (option ``tyre_slip: combined``): :meth:`TyreModel.combined_forces`
gives ``(F_x, F_y)`` from the slip ratio ``kappa`` (positive driving), side slip, camber
and load, by MF combined slip (``.tir``) or the friction ellipse (fitted laws, the
``tyres_longitudinal`` group); the longitudinal force lags with ``sigma_kappa``
(:meth:`TyreModel.longitudinal_relaxation`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from motorider_pin.tyres.magic_formula import MagicFormula, load_magic_formula

__all__ = [
    "MIN_LOAD",
    "TyreModel",
    "check_tyre_speeds",
    "law_load",
    "solve_dynamic_loads",
    "tyre_models",
]

#: The least normal load a law reads [N]: a wheel about to leave the ground (the reaction
#: at or below zero, which simulation reports as contact loss) gives no force, not a NaN.
MIN_LOAD = 1.0

#: Newton steps of :func:`solve_dynamic_loads` after its fixed-point start. Measured on
#: Sharp (1971) with the public MF 6.1 file at 0.6 rad roll and 2.5 kN lateral force:
#: relative load errors 1e-2, 4e-6, 3e-13 after the start and one and two steps; a third
#: step is margin at negligible cost (a 2 x 2 solve).
LOAD_NEWTON_STEPS = 3


def law_load(normal_load: Any) -> Any:
    """The normal load a tyre law reads [N]: ``max(F_z, MIN_LOAD)`` (float or CasADi)."""
    return ca.fmax(normal_load, MIN_LOAD)


def check_tyre_speeds(tyre: str, speeds: Any) -> None:
    """Refuse forward speeds <= 0 m/s with a tyre model (the slip angle divides by the speed).

    Parameters
    ----------
    tyre : str
        The tyre model (``rigid`` takes any speed).
    speeds : float or array_like
        Forward speeds [m/s].

    Raises
    ------
    ValueError
        ``the <tyre> tyre model needs speeds > 0 m/s (...)``.
    """
    if tyre != "rigid" and np.min(speeds) <= 0.0:
        raise ValueError(
            f"the {tyre} tyre model needs speeds > 0 m/s (the slip angle divides by the speed)"
        )


@dataclass(frozen=True)
class TyreModel:
    """One tyre's force law.

    Attributes
    ----------
    kind : str
        ``linear`` or ``magic_formula``.
    cornering_stiffness, camber_stiffness : float
        C_alpha, C_gamma [N/rad].
    relaxation_length : float
        sigma [m].
    pneumatic_trail : float
        t_p [m].
    twist_stiffness : float
        k_t [N m/rad].
    shape, curvature, camber_shape, camber_curvature, friction : float
        Magic formula C, E, C_g, E_g, mu [-].
    mf : MagicFormula or None
        A ``.tir`` file's MF 5.2/6.1 model: with ``magic_formula`` it replaces the fitted
        formula, the moment law and the constant relaxation length of this tyre.
    longitudinal_stiffness : float or None
        C_kappa [N per unit slip ratio] (``tyres_longitudinal.*``; longitudinal slip).
    longitudinal_relaxation_length : float or None
        sigma_kappa [m].
    longitudinal_shape : float
        Magic formula C_x [-].
    """

    kind: str
    cornering_stiffness: float
    camber_stiffness: float
    relaxation_length: float
    pneumatic_trail: float
    twist_stiffness: float
    shape: float = 1.0
    curvature: float = 0.0
    camber_shape: float = 1.0
    camber_curvature: float = 0.0
    friction: float = 1.0
    mf: MagicFormula | None = None
    longitudinal_stiffness: float | None = None
    longitudinal_relaxation_length: float | None = None
    longitudinal_shape: float = 1.0

    @property
    def uses_file(self) -> bool:
        """Whether the ``.tir`` model gives this law (``magic_formula`` with a file)."""
        return self.mf is not None and self.kind == "magic_formula"

    def longitudinal_force(self, kappa: Any, gamma: Any, normal_load: Any) -> Any:
        """Pure longitudinal force [N] (positive forward) for the slip ratio ``kappa`` [-]
        (positive driving), camber [rad] and normal load [N].

        ``.tir``: the MF's ``Fx0``, its part odd in ``kappa`` and even in camber (no offsets,
        as :meth:`steady_force`). Fitted: ``D_x sin(C_x atan(B_x kappa))``, ``D_x = mu F_z``,
        ``B_x = C_kappa / (C_x D_x)`` (slope ``C_kappa`` at zero slip); linear:
        ``C_kappa kappa``.
        """
        return self.combined_forces(kappa, 0.0 * kappa, gamma, normal_load)[0]

    def combined_forces(self, kappa: Any, alpha: Any, gamma: Any, normal_load: Any) -> tuple:
        """Steady longitudinal and lateral forces ``(F_x, F_y)`` [N] under combined slip.

        ``.tir``: MF combined slip, ``F_x = G_xa F_x0``, ``F_y = G_yk F_y0 + S_Vyk``
        (:mod:`motorider_pin.tyres.magic_formula`), symmetrised as :meth:`steady_force` (``F_x``
        odd in
        ``kappa`` and even in ``(alpha, gamma)``, ``F_y`` odd in ``(alpha, gamma)``). Fitted
        magic formula: the friction ellipse ``F_y = F_y0 sqrt(1 - (F_x / (mu F_z))^2)``
        with ``F_x`` the pure longitudinal force (at most ``mu F_z``). Linear: the pure
        forces. At ``kappa = 0`` every law gives ``(0, steady_force)`` and at
        ``alpha = gamma = 0`` ``F_x`` is the pure longitudinal force, exactly.
        """
        if self.uses_file:
            mf = self.mf

            def fx(k, a, g):
                return 0.5 * (mf.longitudinal_force(k, g, normal_load, a)
                              - mf.longitudinal_force(-k, g, normal_load, a))

            def fy(a, g):
                return 0.5 * (mf.lateral_force(a, g, normal_load, kappa)
                              - mf.lateral_force(-a, -g, normal_load, kappa))

            return 0.5 * (fx(kappa, alpha, gamma) + fx(kappa, -alpha, -gamma)), fy(alpha, gamma)
        Ck = self.longitudinal_stiffness
        lateral = self.steady_force(alpha, gamma, normal_load)
        if self.kind == "linear":
            return Ck * kappa, lateral
        D = self.friction * normal_load
        Fx = D * ca.sin(self.longitudinal_shape * ca.atan(Ck / (self.longitudinal_shape * D)
                                                           * kappa))
        return Fx, lateral * ca.sqrt(ca.fmax(1.0 - (Fx / D) ** 2, 0.0))

    def longitudinal_compliance(self) -> float:
        """``sigma_kappa / C_kappa`` [m/N], the longitudinal carcass compliance: the fitted
        values, or a ``.tir`` model's at its nominal load (``C_kappa`` its exact slope)."""
        if not self.uses_file:
            return self.longitudinal_relaxation_length / self.longitudinal_stiffness
        k, load = ca.SX.sym("k"), self.mf.nominal_load
        slope = ca.Function("C", [k], [ca.jacobian(self.longitudinal_force(k, 0.0, load), k)])
        return float(self.longitudinal_relaxation(load)) / float(slope(0.0))

    def longitudinal_relaxation(self, normal_load: Any) -> Any:
        """sigma_kappa [m] at a normal load [N]: the ``.tir`` model's, else the constant."""
        if self.uses_file:
            return self.mf.longitudinal_relaxation_length(normal_load)
        return self.longitudinal_relaxation_length

    def steady_force(self, alpha: Any, gamma: Any, normal_load: Any) -> Any:
        """Steady-state lateral force [N] for side slip and camber [rad], normal load [N]."""
        if self.mf is not None and self.kind == "magic_formula":
            # The part odd in (alpha, gamma): a measured tyre's conicity and ply-steer
            # offsets would make straight running no equilibrium; the slopes are unchanged.
            return 0.5 * (
                self.mf.lateral_force(alpha, gamma, normal_load)
                - self.mf.lateral_force(-alpha, -gamma, normal_load)
            )
        if self.kind == "linear":
            return self.cornering_stiffness * alpha + self.camber_stiffness * gamma
        D = self.friction * normal_load
        B = self.cornering_stiffness / (self.shape * D)
        if isinstance(self.camber_shape, ca.SX | ca.MX):  # a parameter: the same rule
            Bg = ca.if_else(
                self.camber_shape > 0, self.camber_stiffness / (self.camber_shape * D), 0.0
            )
        else:
            Bg = self.camber_stiffness / (self.camber_shape * D) if self.camber_shape > 0 else 0.0
        E, Eg = self.curvature, self.camber_curvature
        slip = B * alpha - E * (B * alpha - ca.atan(B * alpha))
        camber = Bg * gamma - Eg * (Bg * gamma - ca.atan(Bg * gamma))
        return D * ca.sin(self.shape * ca.atan(slip) + self.camber_shape * ca.atan(camber))

    def moment(self, force: Any, gamma: Any, normal_load: Any = None) -> Any:
        """Aligning plus twisting moment about the contact normal [N m] for the lateral force
        [N] and camber [rad]; with a ``.tir`` model, at ``normal_load`` [N] (default: the
        file's nominal load)."""
        if self.mf is None or self.kind != "magic_formula":
            return -self.pneumatic_trail * force + self.twist_stiffness * gamma
        load = self.mf.nominal_load if normal_load is None else normal_load
        zero = 0.0 * gamma  # same type as gamma (float or CasADi)
        trail = self.mf.evaluate(zero, zero, load)["trail"]
        # odd part in gamma of the residual moment (no moment offset in straight running)
        twist = 0.5 * (
            self.mf.evaluate(zero, gamma, load)["Mzr"] - self.mf.evaluate(zero, -gamma, load)["Mzr"]
        )
        return -trail * force + twist

    def relaxation(self, normal_load: Any) -> Any:
        """Relaxation length sigma [m] at a normal load [N]: the ``.tir`` model's
        load-dependent one (``magic_formula``), else the constant ``relaxation_length``."""
        if self.mf is None or self.kind != "magic_formula":
            return self.relaxation_length
        return self.mf.relaxation_length(normal_load)


def tyre_models(
    kind: str,
    values: Mapping[str, float],
    tir: Mapping[str, str | Path | MagicFormula] | None = None,
    longitudinal: Mapping[str, float] | None = None,
) -> dict[str, TyreModel]:
    """The rear and front tyre models from a parameter group ``tyres.*`` (names without
    prefix); ``tir`` optionally gives a ``.tir`` file (or a loaded model) for ``"rear"``
    and/or ``"front"`` (a :class:`~motorider_pin.tyres.tir.TirError` if it is malformed);
    ``longitudinal`` the group ``tyres_longitudinal.*`` (names without prefix)."""
    files = {
        end: f if isinstance(f, MagicFormula) else load_magic_formula(f)
        for end, f in (tir or {}).items()
    }
    unknown = set(files) - {"rear", "front"}
    if unknown:
        raise ValueError(f"tir: unknown wheel(s) {sorted(unknown)}; expected 'rear', 'front'")
    shared = {
        "shape": values["mf_shape"],
        "curvature": values["mf_curvature"],
        "camber_shape": values["mf_camber_shape"],
        "camber_curvature": values["mf_camber_curvature"],
        "friction": values["mf_friction"],
    }
    return {
        end: TyreModel(
            kind=kind,
            cornering_stiffness=values[f"{end}_cornering_stiffness"],
            camber_stiffness=values[f"{end}_camber_stiffness"],
            relaxation_length=values[f"{end}_relaxation_length"],
            pneumatic_trail=values[f"{end}_pneumatic_trail"],
            twist_stiffness=values[f"{end}_twist_stiffness"],
            mf=files.get(end),
            **shared,
            **({} if longitudinal is None else {
                "longitudinal_stiffness": longitudinal[f"{end}_stiffness"],
                "longitudinal_relaxation_length": longitudinal[f"{end}_relaxation_length"],
                "longitudinal_shape": longitudinal["shape"],
            }),
        )
        for end in ("rear", "front")
    }


def _moment_function(tyre: TyreModel) -> ca.Function:
    """``(F, gamma, F_z) -> (M_z, dM_z/dF_z)`` of a law whose moment reads the load (SX)."""
    f, g, z = ca.SX.sym("F"), ca.SX.sym("gamma"), ca.SX.sym("Fz")
    m = tyre.moment(f, g, law_load(z))
    return ca.Function("moment", [f, g, z], [m, ca.jacobian(m, z)])


def solve_dynamic_loads(lam0: Any, J: Any, laws: list[TyreModel], F: Any, gamma: list) -> tuple:
    """The normal loads of the algebraic loop ``F_z = lambda_0 + J m(F_z)`` and the moments.

    Parameters
    ----------
    lam0 : casadi.MX or casadi.SX, shape (n,)
        The wheels' normal reactions [N] with zero moments about the contact normals.
    J : casadi.MX or casadi.SX, shape (n, n)
        Normal reactions per unit moment about each contact normal [N/(N m)]: the
        reactions are affine in the applied forces, so ``lambda_0 + J m`` is exact.
    laws : list of TyreModel
        The wheels' laws (rear, front).
    F, gamma : casadi expressions
        Lateral forces [N] (states) and cambers [rad], per wheel.

    Returns
    -------
    Fz : casadi expression, shape (n,)
        Normal loads [N] (the reactions, not floored; the laws read :func:`law_load`).
    moments : list
        Aligning plus twisting moments [N m] at those loads.

    Notes
    -----
    A fitted law's moment ``-t_p F + k_t gamma`` reads no load: then ``F_z = lambda_0 + J m``
    in one step, exactly. A ``.tir`` law's does (trail and residual moment): a fixed-point
    step from ``lambda_0`` starts Newton's method on ``F_z - lambda_0 - J m(F_z)`` with the
    exact derivative, :data:`LOAD_NEWTON_STEPS` steps. The contraction ``|J dm/dF_z|`` (the
    trail's load slope times the lateral force times ``J``) is small, so the unrolled steps
    converge quadratically to rounding, and their AD derivatives to the implicit function's;
    ``tests/test_tyre_loads.py`` checks the residual, the Jacobian against finite
    differences, and a coupling far stronger than a machine's.
    """
    n = len(laws)
    fns = [_moment_function(t) if t.uses_file else None for t in laws]  # moments reading F_z

    def moments(Fz):
        return [
            fns[k](F[k], gamma[k], Fz[k]) if fns[k] is not None
            else (laws[k].moment(F[k], gamma[k]), 0.0)
            for k in range(n)
        ]

    m = moments(lam0)
    Fz = lam0 + J @ ca.vertcat(*(mk for mk, _ in m))
    if any(f is not None for f in fns):
        for _ in range(LOAD_NEWTON_STEPS):
            m = moments(Fz)
            r = Fz - lam0 - J @ ca.vertcat(*(mk for mk, _ in m))
            jac = ca.DM.eye(n) - J @ ca.diag(ca.vertcat(*(d for _, d in m)))
            Fz = Fz - ca.solve(jac, r)
        m = moments(Fz)
    return Fz, [mk for mk, _ in m]
