"""Magic Formula MF 5.2 / MF 6.1 steady-state tyre forces and moments from a ``.tir`` file.

Equations: Pacejka, *Tyre and Vehicle Dynamics*, 3rd ed. 2012, Sect. 4.3.2 (MF 6.1, with
the inflation-pressure terms of Besselink, Schmeitz & Pacejka 2010) and the MF-Tyre 5.2
form (PAC2002) for the older coefficient sets; pure and combined slip:

* longitudinal force ``Fx0(kappa, gamma, Fz)`` and ``Fx = Gxa Fx0``;
* lateral force ``Fy0(alpha, gamma, Fz)`` and ``Fy = Gyk Fy0 + SVyk``;
* aligning moment ``Mz = -t Fy' + Mzr + s Fx``: pneumatic trail ``t``, residual moment
  ``Mzr`` (it carries the camber twisting moment); ``Fy'`` is, in MF 6.1, ``Gyk`` times
  the pure lateral force at zero camber (the camber force has no trail) and, in MF 5.2,
  ``Fy - SVyk``;
* overturning moment ``Mx``;
* relaxation lengths as functions of load (see :meth:`MagicFormula.relaxation_length`).

Load dependence: ``dfz = (Fz - Fz0') / Fz0'`` with ``Fz0' = LFZO FNOMIN``; pressure:
``dpi = (p - NOMPRES) / NOMPRES`` (MF 6.1; p = INFLPRES of the file unless given). The
scaling factors ``L*`` of the file are applied (1 when absent). Ignored (stated): turn slip
(all zeta = 1), the speed dependence of friction (LMUV) and of the effective radius, the
low-speed reductions, the rolling resistance moment My, TYRESIDE mirroring, the input
limits of the file (no clipping: a smooth function for AD), and MF 6.2's additions.

Camber: the forces, the residual moment and the trail's shift and curvature use
``gamma* = sin(gamma)`` (large camber, motorcycles); the trail's stiffness and peak factors
(QBZ4, QBZ5, QDZ3, QDZ4) and the overturning moment use ``gamma``. Where the book and the
MF-Tyre manuals differ in such details, this module follows the public reference
implementation MFeval (M. Furlan; its Julia port MFeval.jl), which states that it matches
the TNO solver: ``tests/test_tir.py`` checks every output against MFeval.jl's values for
its MF 5.2 and MF 6.1 sample tyres (relative differences of order 1e-7, from MFeval's
``cos(alpha) = V_cx / (V_c + 1e-6)``). MFeval's ``alpha* = tan(alpha)`` option is
available (``alpha_star=True``); the default uses ``alpha``.

Sign conventions, converted ONCE at the boundary: MF-Tyre files use the TYDEX/ISO W-axis
system (x forward, y left, z up) with the slip angle positive when the contact slides to
the left (``tan(alpha) = V_sy / V_x``: it gives a negative ``Fy``, so ``PKY1 < 0``) and the
inclination angle positive when the wheel top leans to the right (it gives a negative
camber force, ``PKY6 < 0``). This project (REP-103, see :mod:`motorider_pin.tyres.laws`) takes
side slip and camber positive when they push the tyre to its LEFT; forces and moments use
the same x forward, y left, z up axes. So ``alpha_file = -alpha``, ``gamma_file = -gamma``
and every output is used as it is. Files in another convention (``PKY1 > 0``) are refused.

All functions are pure and array-generic: floats and NumPy arrays, or CasADi SX/MX
expressions (then every operation is CasADi's, so the eigen-analysis differentiates them
exactly). Units: angles [rad], slip ratio [-], loads and forces [N], moments [N m],
lengths [m], pressures [Pa].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from motorider_pin.tyres.tir import TirError, TirFile, read_tir

__all__ = ["MagicFormula", "load_magic_formula"]

_EPS = 1e-6  # the MF-Tyre epsilon against division by zero at zero load

# Keys without which a version's equations are not defined (absent higher-order terms
# default to 0, as MF-Tyre itself treats them).
_COMMON = ("FNOMIN", "UNLOADED_RADIUS")
_LATERAL = {
    "5.2": ("PCY1", "PDY1", "PKY1", "PKY2"),
    "6.1": ("PCY1", "PDY1", "PKY1", "PKY2", "PKY4"),
}
_LONGITUDINAL = ("PCX1", "PDX1", "PKX1")
_ALIGNING = ("QBZ1", "QCZ1", "QDZ1")
_COMBINED_Y = ("RBY1", "RCY1")
_COMBINED_X = ("RBX1", "RCX1")


class _Ops:
    """Elementary functions of NumPy or CasADi, chosen by the arguments' types."""

    def __init__(self, symbolic: bool):
        lib = ca if symbolic else np
        self.sin, self.cos, self.exp, self.sqrt, self.sign = (
            lib.sin,
            lib.cos,
            lib.exp,
            lib.sqrt,
            lib.sign,
        )
        self.atan = ca.atan if symbolic else np.arctan
        self.tan = lib.tan
        self.abs = ca.fabs if symbolic else np.abs
        self.fmin = ca.fmin if symbolic else np.minimum


def _ops(*xs: Any) -> _Ops:
    return _Ops(any(isinstance(x, (ca.SX, ca.MX, ca.DM)) for x in xs))


def _is_zero(x: Any) -> bool:
    """Whether ``x`` is the literal number 0 (a pure-slip evaluation, known before tracing)."""
    return isinstance(x, (int, float)) and x == 0.0


@dataclass(frozen=True)
class MagicFormula:
    """The steady-state Magic Formula of one tyre property file.

    Attributes
    ----------
    tir : TirFile
        The parsed file (coefficients in SI).
    pressure : float
        Inflation pressure p [Pa] for MF 6.1's pressure terms (the file's INFLPRES, else
        NOMPRES, unless given).
    alpha_star : bool
        Use ``alpha* = tan(alpha)`` as the slip in the equations (MF-Tyre's option for
        large slip, MFeval's useMode x2x); default: ``alpha`` itself.
    """

    tir: TirFile
    pressure: float | None = None
    alpha_star: bool = False

    def __post_init__(self) -> None:
        t = self.tir
        t.require(_COMMON + _LATERAL[t.version], "the lateral force Fy")
        if t.params["PKY1"] > 0.0:
            raise TirError(
                f"{t.where('PKY1')}: key PKY1 = {t.params['PKY1']:g} > 0: the file is not in "
                "the TYDEX/ISO W-axis convention of MF-Tyre (PKY1 < 0); convert it first"
            )
        if t.params["FNOMIN"] <= 0.0 or t.params["UNLOADED_RADIUS"] <= 0.0:
            key = "FNOMIN" if t.params["FNOMIN"] <= 0.0 else "UNLOADED_RADIUS"
            raise TirError(f"{t.where(key)}: key {key} must be positive, got {t.params[key]:g}")
        if self.pressure is None:
            p = t.get("INFLPRES", t.get("NOMPRES", 0.0))
            object.__setattr__(self, "pressure", p)

    # ------------------------------------------------------------------ common variables
    @property
    def version(self) -> str:
        """``"5.2"`` or ``"6.1"``."""
        return self.tir.version

    @property
    def nominal_load(self) -> float:
        """Fz0' = LFZO FNOMIN [N]."""
        return self.tir.get("LFZO", 1.0) * self.tir.params["FNOMIN"]

    @property
    def radius(self) -> float:
        """Unloaded radius R0 [m]."""
        return self.tir.params["UNLOADED_RADIUS"]

    def _c(self, key: str, default: float = 0.0) -> float:
        return self.tir.get(key, default)

    def _L(self, key: str) -> float:
        return self.tir.get(key, 1.0)

    def _dfz(self, Fz: Any) -> Any:
        return (Fz - self.nominal_load) / self.nominal_load

    def _dpi(self) -> float:
        nom = self._c("NOMPRES")
        if self.version != "6.1" or nom <= 0.0:
            return 0.0
        return (self.pressure - nom) / nom

    def _slip(self, op: _Ops, alpha: Any) -> Any:
        """The slip variable of the equations: tan(alpha) with ``alpha_star``, else alpha."""
        return op.tan(alpha) if self.alpha_star else alpha

    def _camber(self, op: _Ops, gamma: Any) -> Any:
        """The camber variable gamma* = sin(gamma) of the force equations (MF 6.1 and, as
        MFeval, MF 5.2)."""
        return op.sin(gamma) if self.version == "6.1" else op.sin(gamma) * self._L("LGAY")

    # ------------------------------------------------------------------ pure slip, file axes
    def _fy0(self, op: _Ops, alpha: Any, gamma: Any, Fz: Any) -> dict[str, Any]:
        """Pure lateral force and its factors, in the file's (ISO) convention."""
        c, L = self._c, self._L
        dfz, dpi, Fz0 = self._dfz(Fz), self._dpi(), self.nominal_load
        g = self._camber(op, gamma)
        mu_y = (
            (c("PDY1") + c("PDY2") * dfz)
            * (1 + c("PPY3") * dpi + c("PPY4") * dpi**2)
            * (1 - c("PDY3") * g**2)
            * L("LMUY")
        )
        Cy = c("PCY1") * L("LCY")
        Dy = mu_y * Fz
        if self.version == "6.1":
            Kya = (
                c("PKY1")
                * Fz0
                * (1 + c("PPY1") * dpi)
                * (1 - c("PKY3") * op.abs(g))
                * op.sin(
                    c("PKY4")
                    * op.atan(Fz / ((c("PKY2") + c("PKY5") * g**2) * (1 + c("PPY2") * dpi) * Fz0))
                )
                * L("LKY")
            )
            Kyg0 = Fz * (c("PKY6") + c("PKY7") * dfz) * (1 + c("PPY5") * dpi) * L("LKYC")
            SVyg = Fz * (c("PVY3") + c("PVY4") * dfz) * g * L("LKYC") * L("LMUY")
            SVy = Fz * (c("PVY1") + c("PVY2") * dfz) * L("LVY") * L("LMUY") + SVyg
            Kya_e = Kya + _EPS * math.copysign(1.0, c("PKY1"))
            SHy = (c("PHY1") + c("PHY2") * dfz) * L("LHY") + (Kyg0 * g - SVyg) / Kya_e
            Ey_g = 1 + c("PEY5") * g**2
        else:
            Kya = (
                c("PKY1")
                * Fz0
                * op.sin(2 * op.atan(Fz / (c("PKY2") * Fz0)))
                * (1 - c("PKY3") * op.abs(g))
                * L("LKY")
            )
            Kyg0 = Fz * (c("PVY3") + c("PVY4") * dfz) * L("LMUY") + c("PHY3") * Kya
            SHy = (c("PHY1") + c("PHY2") * dfz) * L("LHY") + c("PHY3") * g
            SVy = (
                Fz
                * ((c("PVY1") + c("PVY2") * dfz) * L("LVY") + (c("PVY3") + c("PVY4") * dfz) * g)
                * L("LMUY")
            )
            Kya_e = Kya + _EPS * math.copysign(1.0, c("PKY1"))
            Ey_g = 1.0
        ay = alpha + SHy
        Ey = op.fmin(
            (c("PEY1") + c("PEY2") * dfz)
            * (Ey_g - (c("PEY3") + c("PEY4") * g) * op.sign(ay))
            * L("LEY"),
            1.0,
        )
        By = Kya / (Cy * Dy + _EPS)
        x = By * ay
        Fy0 = Dy * op.sin(Cy * op.atan(x - Ey * (x - op.atan(x)))) + SVy
        return {
            "Fy0": Fy0,
            "mu_y": mu_y,
            "By": By,
            "Cy": Cy,
            "Dy": Dy,
            "Kya": Kya,
            "Kya_e": Kya_e,
            "Kyg0": Kyg0,
            "SHy": SHy,
            "SVy": SVy,
            "g": g,
            "dfz": dfz,
        }

    def _fx0(self, op: _Ops, kappa: Any, gamma: Any, Fz: Any) -> dict[str, Any]:
        """Pure longitudinal force and its factors (the file's convention = ours for x)."""
        c, L = self._c, self._L
        self.tir.require(_LONGITUDINAL, "the longitudinal force Fx")
        dfz, dpi = self._dfz(Fz), self._dpi()
        SHx = (c("PHX1") + c("PHX2") * dfz) * L("LHX")
        kx = kappa + SHx
        Cx = c("PCX1") * L("LCX")
        mu_x = (
            (c("PDX1") + c("PDX2") * dfz)
            * (1 + c("PPX3") * dpi + c("PPX4") * dpi**2)
            * (1 - c("PDX3") * gamma**2)
            * L("LMUX")
        )
        Dx = mu_x * Fz
        Ex = op.fmin(
            (c("PEX1") + c("PEX2") * dfz + c("PEX3") * dfz**2)
            * (1 - c("PEX4") * op.sign(kx))
            * L("LEX"),
            1.0,
        )
        Kxk = (
            Fz
            * (c("PKX1") + c("PKX2") * dfz)
            * op.exp(c("PKX3") * dfz)
            * (1 + c("PPX1") * dpi + c("PPX2") * dpi**2)
            * L("LKX")
        )
        Bx = Kxk / (Cx * Dx + _EPS)
        SVx = Fz * (c("PVX1") + c("PVX2") * dfz) * L("LVX") * L("LMUX")
        x = Bx * kx
        Fx0 = Dx * op.sin(Cx * op.atan(x - Ex * (x - op.atan(x)))) + SVx
        return {"Fx0": Fx0, "Kxk": Kxk, "mu_x": mu_x}

    # ------------------------------------------------------------------ combined slip weights
    def _gyk(self, op: _Ops, alpha: Any, g: Any, kappa: Any, dfz: Any) -> Any:
        c = self._c
        self.tir.require(_COMBINED_Y, "combined slip (Fy with kappa)")
        Byk = (
            (c("RBY1") + c("RBY4") * g**2)
            * op.cos(op.atan(c("RBY2") * (alpha - c("RBY3"))))
            * self._L("LYKA")
        )
        Cyk, Eyk = c("RCY1"), op.fmin(c("REY1") + c("REY2") * dfz, 1.0)
        SHyk = c("RHY1") + c("RHY2") * dfz

        def w(s: Any) -> Any:
            return op.cos(Cyk * op.atan(Byk * s - Eyk * (Byk * s - op.atan(Byk * s))))

        return w(kappa + SHyk) / w(SHyk)

    def _svyk(self, op: _Ops, alpha: Any, g: Any, kappa: Any, Fz: Any, f: dict) -> Any:
        c = self._c
        DVyk = (
            f["mu_y"]
            * Fz
            * (c("RVY1") + c("RVY2") * f["dfz"] + c("RVY3") * g)
            * op.cos(op.atan(c("RVY4") * alpha))
        )
        return DVyk * op.sin(c("RVY5") * op.atan(c("RVY6") * kappa)) * self._L("LVYKA")

    def _gxa(self, op: _Ops, alpha: Any, g: Any, kappa: Any, dfz: Any) -> Any:
        c = self._c
        self.tir.require(_COMBINED_X, "combined slip (Fx with alpha)")
        Bxa = (c("RBX1") + c("RBX3") * g**2) * op.cos(op.atan(c("RBX2") * kappa)) * self._L("LXAL")
        Cxa, Exa = c("RCX1"), op.fmin(c("REX1") + c("REX2") * dfz, 1.0)
        SHxa = c("RHX1")

        def w(s: Any) -> Any:
            return op.cos(Cxa * op.atan(Bxa * s - Exa * (Bxa * s - op.atan(Bxa * s))))

        return w(alpha + SHxa) / w(SHxa)

    # ------------------------------------------------------------------ everything, file axes
    def _evaluate(self, alpha: Any, gamma: Any, Fz: Any, kappa: Any, want_x: bool) -> dict:
        """All outputs in the file's convention (alpha, gamma as the file defines them)."""
        op = _ops(alpha, gamma, Fz, kappa)
        pure = _is_zero(kappa)
        cos_a = op.cos(alpha)
        alpha = self._slip(op, alpha)
        f = self._fy0(op, alpha, gamma, Fz)
        g, dfz = f["g"], f["dfz"]
        if pure:
            Gyk, Fy = 1.0, f["Fy0"]
        else:
            Gyk = self._gyk(op, alpha, g, kappa, dfz)
            Fy = Gyk * f["Fy0"] + self._svyk(op, alpha, g, kappa, Fz, f)
        out = {"Fy": Fy, "Fy0": f["Fy0"], "Gyk": Gyk, "Kya": f["Kya"], "mu_y": f["mu_y"]}
        Fx, Kxk = 0.0, None
        if want_x or not pure:
            fx = self._fx0(op, kappa, gamma, Fz)
            Kxk = fx["Kxk"]
            Gxa = self._gxa(op, alpha, g, kappa, dfz)
            Fx = Gxa * fx["Fx0"]
            out.update(Fx=Fx, Fx0=fx["Fx0"], Gxa=Gxa, Kxk=Kxk, mu_x=fx["mu_x"])

        out.update(self._mz(op, alpha, gamma, Fz, kappa, cos_a, f, Fy, Fx, Gyk, Kxk))
        out["Mx"] = self._mx(op, gamma, Fz, Fy)
        return out

    def _mz_factors(self, op: _Ops, alpha: Any, gamma: Any, Fz: Any, f: dict) -> dict[str, Any]:
        """The aligning moment's factors: the pneumatic trail's (B, C, D, E, its slip ``at``)
        and the residual moment's (B, D, its slip ``ar``), file axes."""
        c, L = self._c, self._L
        self.tir.require(_ALIGNING, "the aligning moment Mz")
        g, dfz, Fz0, R0 = f["g"], f["dfz"], self.nominal_load, self.radius
        dpi, sgn = self._dpi(), 1.0  # forward rolling: sgn(V_cx) = 1
        g6 = g if self.version == "6.1" else g * L("LGAZ") / L("LGAY")
        SHt = c("QHZ1") + c("QHZ2") * dfz + (c("QHZ3") + c("QHZ4") * dfz) * g6
        at = alpha + SHt
        SHf = f["SHy"] + f["SVy"] / f["Kya_e"]
        ar = alpha + SHf
        # One form for both versions: the MF 6.1 terms (inflation pressure, QBZ6, QDZ10-11,
        # LKZC) read as absent in MF 5.2, where the form reduces to the 5.2 equations. The
        # trail's camber terms take the MF 5.2 form in gamma itself (QBZ4 gamma + QBZ5
        # |gamma|, QDZ3 gamma), not the book's gamma* = sin(gamma): MFeval does so to agree
        # with the TNO solver, and tests/test_tir.py checks against MFeval.
        v61 = self.version == "6.1"

        def c6(key: str) -> float:
            return c(key) if v61 else 0.0

        Bt = (
            (c("QBZ1") + c("QBZ2") * dfz + c("QBZ3") * dfz**2)
            * (1 + c("QBZ4") * gamma + c("QBZ5") * op.abs(gamma) + c6("QBZ6") * gamma**2)
            * L("LKY")
            / L("LMUY")
        )
        Dt = (
            Fz
            * (R0 / Fz0)
            * (c("QDZ1") + c("QDZ2") * dfz)
            * (1 - c6("PPZ1") * dpi)
            * L("LTR")
            * sgn
            * (1 + c("QDZ3") * gamma + c("QDZ4") * gamma**2)
        )
        Br = c("QBZ9") * L("LKY") / L("LMUY") + c("QBZ10") * f["By"] * f["Cy"]
        Dr = (
            Fz
            * R0
            * (
                (c("QDZ6") + c("QDZ7") * dfz) * L("LRES")
                + (
                    (c("QDZ8") + c("QDZ9") * dfz) * (1 + c6("PPZ2") * dpi)
                    + (c6("QDZ10") + c6("QDZ11") * dfz) * op.abs(g6)
                )
                * g6
                * (L("LKZC") if v61 else 1.0)
            )
            * L("LMUY")
            * sgn
        )
        Ct = c("QCZ1")
        Et = op.fmin(
            (c("QEZ1") + c("QEZ2") * dfz + c("QEZ3") * dfz**2)
            * (1 + (c("QEZ4") + c("QEZ5") * g6) * (2 / math.pi) * op.atan(Bt * Ct * at)),
            1.0,
        )
        return {
            "at": at,
            "ar": ar,
            "g6": g6,
            "Bt": Bt,
            "Ct": Ct,
            "Dt": Dt,
            "Et": Et,
            "Br": Br,
            "Dr": Dr,
        }

    def _mz(
        self,
        op: _Ops,
        alpha: Any,
        gamma: Any,
        Fz: Any,
        kappa: Any,
        cos_a: Any,
        f: dict,
        Fy: Any,
        Fx: Any,
        Gyk: Any,
        Kxk: Any,
    ) -> dict[str, Any]:
        """Aligning moment [N m]: pneumatic trail [m], residual moment [N m] and the moment of
        Fx about the contact point's lateral offset, file axes."""
        c, L = self._c, self._L
        pure = _is_zero(kappa)
        dfz, Fz0, R0 = f["dfz"], self.nominal_load, self.radius
        k = self._mz_factors(op, alpha, gamma, Fz, f)
        at, ar, g6 = k["at"], k["ar"], k["g6"]
        Bt, Ct, Dt, Et, Br, Dr = (k[n] for n in ("Bt", "Ct", "Dt", "Et", "Br", "Dr"))
        if pure:
            at_eq, ar_eq = at, ar  # sqrt(x^2) sgn(x) would break AD at alpha = 0
        else:
            # Equivalent slip of the MF-Tyre equation manual (Besselink et al. 2010, A54-55),
            # as MFeval; the book's sqrt(alpha^2 + ...) differs at large slip.
            r = (Kxk / f["Kya_e"]) ** 2 * kappa**2
            at_eq = op.atan(op.sqrt(op.tan(at) ** 2 + r)) * op.sign(at)
            ar_eq = op.atan(op.sqrt(op.tan(ar) ** 2 + r)) * op.sign(ar)
        x = Bt * at_eq
        t = Dt * op.cos(Ct * op.atan(x - Et * (x - op.atan(x)))) * cos_a
        # cos of the slip variable here (cos(alpha*) with alpha_star), as MFeval does; the
        # trail takes cos(alpha). Both are cos(alpha) without alpha_star.
        Mzr = Dr * op.cos(op.atan(Br * ar_eq)) * op.cos(alpha)
        # Fy': MF 6.1 takes the lateral force at zero camber (the camber force has no
        # trail), MF 5.2 the force less the kappa-induced SVyk (MF-Tyre, as MFeval).
        if self.version == "6.1":
            Fy_p = self._fy0(op, alpha, 0.0 * alpha, Fz)["Fy0"]
            gs = g6
        else:
            Fy_p, gs = f["Fy0"], gamma * L("LGAZ")
        if not pure:
            Fy_p = Gyk * Fy_p
        s = R0 * (c("SSZ1") + c("SSZ2") * Fy / Fz0 + (c("SSZ3") + c("SSZ4") * dfz) * gs) * L("LS")
        return {"trail": t, "Mzr": Mzr, "Mz": -t * Fy_p + Mzr + s * Fx}

    def _mx(self, op: _Ops, gamma: Any, Fz: Any, Fy: Any) -> Any:
        """Overturning moment [N m] (MF 6.1 full form; MF 5.2 uses QSX1..QSX3), file axes."""
        c, L = self._c, self._L
        Fz0, R0, dpi = self.nominal_load, self.radius, self._dpi()
        y = Fy / Fz0
        base = c("QSX1") * L("LVMX") - c("QSX2") * gamma * (1 + c("PPMX1") * dpi) + c("QSX3") * y
        if self.version == "6.1":
            base = (
                base
                + c("QSX4")
                * op.cos(c("QSX5") * op.atan((c("QSX6") * Fz / Fz0) ** 2))
                * op.sin(c("QSX7") * gamma + c("QSX8") * op.atan(c("QSX9") * y))
                + c("QSX10") * op.atan(c("QSX11") * Fz / Fz0) * gamma
            )
        Mx = R0 * Fz * base * L("LMX") + R0 * L("LMX") * (
            Fy * (c("QSX13") + c("QSX14") * op.abs(gamma)) - Fz * c("QSX12") * gamma * op.abs(gamma)
        )
        return Mx

    # ------------------------------------------------------------------ public, our axes
    def evaluate(self, alpha: Any, gamma: Any, Fz: Any, kappa: Any = 0.0) -> dict[str, Any]:
        """Forces and moments for side slip ``alpha`` and camber ``gamma`` [rad] (positive
        when they push the tyre to its left), normal load ``Fz`` [N] and slip ratio
        ``kappa`` [-] (positive driving).

        Returns ``Fx, Fy`` [N] (x forward, y left), ``Mz`` [N m] about the contact normal
        (up), ``Mx`` [N m] about x, ``trail`` [m], ``Mzr`` [N m], the combined-slip weights
        ``Gyk, Gxa`` [-], ``Fy0`` and ``Fx0`` (pure slip) [N], ``mu_y`` [-]. ``kappa = 0``
        (the number) evaluates pure lateral slip and leaves out ``Fx``.
        """
        out = self._evaluate(-alpha, -gamma, Fz, kappa, want_x=not _is_zero(kappa))
        out["Kya"] = -out["Kya"]  # dFy/dalpha in our sign of alpha
        return out

    def lateral_force(self, alpha: Any, gamma: Any, Fz: Any, kappa: Any = 0.0) -> Any:
        """Fy [N] (positive to the wheel's left); arguments as :meth:`evaluate`."""
        op = _ops(alpha, gamma, Fz, kappa)
        a, g = self._slip(op, -alpha), -gamma
        f = self._fy0(op, a, g, Fz)
        if _is_zero(kappa):
            return f["Fy0"]
        return self._gyk(op, a, f["g"], kappa, f["dfz"]) * f["Fy0"] + self._svyk(
            op, a, f["g"], kappa, Fz, f
        )

    def longitudinal_force(self, kappa: Any, gamma: Any, Fz: Any, alpha: Any = 0.0) -> Any:
        """Fx [N] (positive forward) for slip ratio ``kappa`` [-]; arguments as above."""
        op = _ops(alpha, gamma, Fz, kappa)
        a, g = self._slip(op, -alpha), -gamma
        fx = self._fx0(op, kappa, g, Fz)
        return self._gxa(op, a, self._camber(op, g), kappa, self._dfz(Fz)) * fx["Fx0"]

    def aligning_moment(self, alpha: Any, gamma: Any, Fz: Any, kappa: Any = 0.0) -> Any:
        """Mz [N m] about the contact normal (up): aligning and camber twisting moment."""
        return self.evaluate(alpha, gamma, Fz, kappa)["Mz"]

    def overturning_moment(self, alpha: Any, gamma: Any, Fz: Any, kappa: Any = 0.0) -> Any:
        """Mx [N m] about the forward axis."""
        return self.evaluate(alpha, gamma, Fz, kappa)["Mx"]

    def cornering_stiffness(self, Fz: Any, gamma: Any = 0.0) -> Any:
        """K_y,alpha = dFy0/dalpha [N/rad] by the MF formula (positive in our convention)."""
        return -self._fy0(_ops(Fz, gamma), 0.0, -gamma, Fz)["Kya"]

    def camber_stiffness(self, Fz: Any) -> Any:
        """K_y,gamma0 [N/rad], the camber stiffness by the MF formula (positive: toward the
        lean in our convention)."""
        return -self._fy0(_ops(Fz), 0.0, 0.0, Fz)["Kyg0"]

    def relaxation_length(self, Fz: Any, gamma: Any = 0.0) -> Any:
        """Lateral relaxation length sigma_alpha [m] as a function of load.

        MF 6.1 (its carcass stiffness): ``sigma = |K_y,alpha / C_y|`` with
        ``C_y = LATERAL_STIFFNESS (1 + PCFY1 dfz + PCFY2 dfz^2)(1 + PCFY3 dpi)``.
        MF 5.2, or an MF 6.1 file without a positive LATERAL_STIFFNESS, by its transient
        parameters PTY1, PTY2 (MF-Swift):
        ``sigma = PTY1 sin(2 atan(Fz / (PTY2 Fz0'))) (1 - PKY3 |gamma|) R0 LFZO LSGAL``.
        """
        op, c = _ops(Fz, gamma), self._c
        if self.version == "6.1" and c("LATERAL_STIFFNESS") > 0.0:
            dfz = self._dfz(Fz)
            Cy = (
                c("LATERAL_STIFFNESS")
                * (1 + c("PCFY1") * dfz + c("PCFY2") * dfz**2)
                * (1 + c("PCFY3") * self._dpi())
            )
            return op.abs(self._fy0(op, 0.0, -gamma, Fz)["Kya"] / Cy)
        self._require_transient(("PTY1", "PTY2"), "LATERAL_STIFFNESS")
        return (
            c("PTY1")
            * op.sin(2 * op.atan(Fz / (c("PTY2") * self.nominal_load)))
            * (1 - c("PKY3") * op.abs(gamma))
            * self.radius
            * self._L("LFZO")
            * self._L("LSGAL")
        )

    def longitudinal_relaxation_length(self, Fz: Any) -> Any:
        """sigma_kappa [m]: ``|K_x,kappa / C_x|`` in MF 6.1 (C_x from
        LONGITUDINAL_STIFFNESS and PCFX1..3, as C_y); MF 5.2, or without a positive
        LONGITUDINAL_STIFFNESS: ``Fz (PTX1 + PTX2 dfz) exp(-PTX3 dfz) R0 / Fz0' LSGKP``."""
        op, c = _ops(Fz), self._c
        dfz = self._dfz(Fz)
        if self.version == "6.1" and c("LONGITUDINAL_STIFFNESS") > 0.0:
            Cx = (
                c("LONGITUDINAL_STIFFNESS")
                * (1 + c("PCFX1") * dfz + c("PCFX2") * dfz**2)
                * (1 + c("PCFX3") * self._dpi())
            )
            return op.abs(self._fx0(op, 0.0, 0.0, Fz)["Kxk"] / Cx)
        self._require_transient(("PTX1",), "LONGITUDINAL_STIFFNESS")
        return (
            Fz
            * (c("PTX1") + c("PTX2") * dfz)
            * op.exp(-c("PTX3") * dfz)
            * (self.radius / self.nominal_load)
            * self._L("LSGKP")
        )

    def _require_transient(self, keys: tuple[str, ...], stiffness: str) -> None:
        """The transient parameters must be given and non-zero (TirError naming the key)."""
        what = "the relaxation length"
        if self.version == "6.1":
            what += f" (MF 6.1 files: a positive {stiffness}, or these)"
        self.tir.require(keys, what)
        for key in keys:
            if self.tir.params[key] == 0.0:
                raise TirError(f"{self.tir.where(key)}: key {key} is 0: {what} is undefined")


def load_magic_formula(
    path: str | Path, pressure: float | None = None, alpha_star: bool = False
) -> MagicFormula:
    """Read a ``.tir`` file and check it has what the lateral force needs (TirError if not)."""
    return MagicFormula(read_tir(path), pressure, alpha_star)
