"""``motorider tir FILE``: read a ``.tir`` tyre property file (MF 5.2 / 6.1) and print its
characteristics per normal load (:mod:`motorider_pin.tyres.magic_formula`).

Registered by :mod:`motorider_pin.cli.main` (:func:`register_cli`).
"""

from __future__ import annotations

from typing import Any

from motorider_pin.tyres.magic_formula import load_magic_formula

__all__ = ["register_cli"]


def _cmd_tir(args: Any) -> int:
    """``motorider tir FILE``: the file's version and its MF characteristics per load."""
    mf = load_magic_formula(args.file)
    loads = args.loads or [0.5 * mf.nominal_load, mf.nominal_load, 1.5 * mf.nominal_load]
    print(f"{mf.tir.path}: MF {mf.version}, Fz0' = {mf.nominal_load:g} N, R0 = {mf.radius:g} m")
    print("  Fz [N]  K_alpha [N/rad]  K_gamma [N/rad]  mu_y [-]  t_0 [m]  sigma [m]")
    for Fz in loads:
        o = mf.evaluate(0.0, 0.0, Fz)
        print(
            f"{Fz:8.0f}  {float(o['Kya']):15.0f}  {float(mf.camber_stiffness(Fz)):15.0f}  "
            f"{float(o['mu_y']):8.4f}  {float(o['trail']):7.4f}  "
            f"{float(mf.relaxation_length(Fz)):9.4f}"
        )
    return 0


def register_cli(subparsers: Any) -> None:
    """Add ``tir`` to ``motorider``'s subparsers."""
    p = subparsers.add_parser(
        "tir",
        help="read a .tir tyre property file (MF 5.2/6.1) and print its characteristics",
        description="Read a .tir file (MF 5.2/6.1), check it, and print cornering and camber "
        "stiffness, friction, pneumatic trail and relaxation length at some loads.",
    )
    p.add_argument("file", metavar="FILE.tir")
    p.add_argument(
        "--loads",
        type=float,
        nargs="+",
        metavar="FZ",
        help="normal loads [N] (default: 0.5, 1 and 1.5 times the nominal load)",
    )
    p.set_defaults(run=_cmd_tir)
