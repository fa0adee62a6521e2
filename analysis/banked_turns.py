"""Steady turns on banked roads: lean relative to the road and steer torque against bank.

A turn of horizontal radius R at speed V on a road banked by beta (falling towards the turn's
centre) is, in the road frame where the model lives (:mod:`motorider_pin.model.road`), a steady turn
about the road's normal of radius ``R / cos(beta)`` with gravity rotated by ``beta``: its
in-plane centripetal acceleration ``V^2 cos(beta) / R`` balances the in-plane gravity
``g sin(beta)`` at the ideal bank ``atan(V^2 / (g R))``, where the lean relative to the road
vanishes up to the gyroscopic and mass-distribution corrections (the normal part of the
centripetal acceleration, which only loads the tyres, is not modelled). For each bank the
script solves the turn (``motorider_pin.stability.turning.steady_turn``, continued from the straight
run on the banked road), prints lean, steer angle and steer torque, and plots lean and steer
torque against bank; ``--json`` writes the numbers.

Usage:
  python analysis/banked_turns.py --model benchmark --speed 10 --radius 30 \\
      --banks 0:25:26 --out banked.png --json banked.json
"""

from __future__ import annotations

import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.formats import parse_speeds
from motorider_pin.io import atomic_write, check_writable, write_json
from motorider_pin.model.road import Road
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import ParameterError
from motorider_pin.stability.turning import steady_turn


def banked_turn(model: str, speed: float, radius: float, bank: float, rider=None, tyre=None):
    """The steady right turn of horizontal radius ``radius`` [m] at ``speed`` [m/s] on a road
    banked by ``bank`` [rad] (falling to the right, towards the centre): the
    :class:`~motorider_pin.stability.turning.SteadyTurn` in the road frame."""
    road = Road(bank=bank, source="analysis/banked_turns.py")
    rd = ReducedDynamics(build_vehicle(model, rider=rider, tyre=tyre, road=road))
    return steady_turn(rd, speed, radius=-radius / math.cos(bank))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="benchmark", help="shipped set name or file")
    parser.add_argument("--rider", help="rider fidelity: rigid, upper_body, biomechanical")
    parser.add_argument("--tyre", help="rigid, linear or magic_formula")
    parser.add_argument("--speed", type=float, default=10.0, help="forward speed [m/s]")
    parser.add_argument("--radius", type=float, default=30.0, help="horizontal radius [m] > 0")
    parser.add_argument("--banks", default="0:25:26", help="START:STOP:N bank angles [deg]")
    parser.add_argument("--out", help="figure (png, svg, pdf)")
    parser.add_argument("--json", help="numbers as JSON")
    args = parser.parse_args(argv)
    try:
        banks = np.radians(parse_speeds(args.banks, "--banks", max_n=200))
        if not args.radius > 0 or not args.speed > 0:
            raise ValueError("--speed and --radius must be > 0")
        for path in (args.out, args.json):
            if path:
                check_writable(path)
        g = build_vehicle(args.model, rider=args.rider, tyre=args.tyre).vp.gravity
        turns = [banked_turn(args.model, args.speed, args.radius, b, args.rider, args.tyre)
                 for b in banks]
    except (ValueError, ParameterError, OSError) as exc:
        print(f"error: {exc}".splitlines()[0], file=sys.stderr)
        return 2
    ideal = math.atan(args.speed**2 / (g * args.radius))
    lean = np.array([t.roll for t in turns])  # relative to the road, positive to the right
    torque = np.array([t.steer_torque for t in turns])
    print(f"{args.model}: V = {args.speed:g} m/s, R = {args.radius:g} m (right turn), ideal bank"
          f" atan(V^2/(g R)) = {math.degrees(ideal):.4f} deg")
    print(" bank [deg]  lean on road [deg]  steer [deg]  steer torque [N m]")
    for b, t in zip(banks, turns, strict=True):
        print(f" {math.degrees(b):10.4f}  {math.degrees(t.roll):18.6f}  "
              f"{math.degrees(t.steer):11.6f}  {t.steer_torque:18.6f}")
    if args.json:
        write_json(args.json, {
            "model": args.model, "speed_m_s": args.speed, "radius_m": args.radius,
            "ideal_bank_rad": ideal, "bank_rad": banks.tolist(),
            "lean_on_road_rad": lean.tolist(), "steer_rad": [t.steer for t in turns],
            "steer_torque_N_m": torque.tolist(),
        })
    if args.out:
        fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
        a1.plot(np.degrees(banks), np.degrees(lean), "o-")
        a2.plot(np.degrees(banks), torque, "o-")
        for ax in (a1, a2):
            ax.axvline(math.degrees(ideal), color="0.5", ls="--", label="atan(V²/(g R))")
            ax.grid(alpha=0.3)
        a1.axhline(0.0, color="0.3", lw=0.8)
        a1.set_ylabel("lean relative to the road [deg]")
        a2.set_ylabel("steer torque [N m]")
        a2.set_xlabel("bank angle [deg]")
        a1.legend()
        a1.set_title(f"{args.model}: steady turn, V = {args.speed:g} m/s, R = {args.radius:g} m")
        fmt = args.out.rsplit(".", 1)[-1]
        atomic_write(args.out, lambda fh: fig.savefig(fh, format=fmt, dpi=120))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
