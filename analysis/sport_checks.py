"""Results a researcher checks first on the sport set: steady-turn steer torque against speed at
40 degrees roll, and the pneumatic trail's and the steering damper's effect on wobble damping.

Usage: python analysis/sport_checks.py [--model sharp-limebeer2001] [--rider rigid]
           [--turn-speeds 10:60:11] [--roll-deg 40] [--wobble-speeds 20:80:4]
           [--json OUT.json] [--plot OUT.png]

Steady turns (motorider_pin.stability.turning.steady_turn, roll imposed, speed held) with the magic
formula at dynamic normal loads and, for comparison, at the static ones: steer angle [deg],
rider's steer torque [N m] (positive to the left; the turn is to the right, so negative
torque steers into the turn) and radius [m]. Wobble (analysis/sport_modes.py, by
eigenvector content) with the linear tyres of the set (the magic formula linearises to
them): frequency [Hz] and damping ratio [1] with the front pneumatic trail at 0, the set's
and twice the set's value, and with the steering damper at 0, the set's and twice it.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sport_modes import wobble_and_weave

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.io import atomic_write, check_writable, write_json
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import load_parameter_set
from motorider_pin.stability.turning import steady_turn


def steer_torques(model: str, rider: str, speeds: np.ndarray, roll: float, load: str) -> list:
    """(speed [m/s], steer [rad], steer torque [N m], radius [m]) of steady turns at ``roll``
    [rad] (to the right), magic formula at ``load`` (static | dynamic) normal loads."""
    veh = build_vehicle(model, rider=rider, tyre="magic_formula", tyre_load=load)
    rd = ReducedDynamics(veh)
    out = []
    for V in speeds:
        t = steady_turn(rd, float(V), roll=roll)
        out.append((float(V), t.steer, t.steer_torque, t.radius))
    return out


def wobble_vs(model: str, rider: str, key: str, values, speeds: np.ndarray) -> dict:
    """Wobble (frequency [Hz], damping ratio [1]) at each speed for each value of ``key``."""
    out = {}
    for val in values:
        rd = ReducedDynamics(build_vehicle(model, {key: val}, rider=rider, tyre="linear"))
        modes = [wobble_and_weave(rd, float(V))[0] for V in speeds]
        out[float(val)] = [(m.frequency_hz, m.damping_ratio) for m in modes]
    return out


def _range(text: str) -> np.ndarray:
    lo, hi, n = text.split(":")
    return np.linspace(float(lo), float(hi), int(n))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="sharp-limebeer2001")
    p.add_argument("--rider", default="rigid")
    p.add_argument("--turn-speeds", default="10:60:11", help="START:STOP:N in m/s")
    p.add_argument("--roll-deg", type=float, default=40.0, help="roll angle [deg]")
    p.add_argument("--wobble-speeds", default="20:80:4", help="START:STOP:N in m/s")
    p.add_argument("--json", metavar="OUT.json")
    p.add_argument("--plot", metavar="OUT.png")
    a = p.parse_args(argv)
    for out in (a.json, a.plot):
        if out:
            check_writable(out)
    v = load_parameter_set(a.model).values
    roll = np.radians(a.roll_deg)
    turns = {load: steer_torques(a.model, a.rider, _range(a.turn_speeds), roll, load)
             for load in ("dynamic", "static")}
    print(f"steady turns at {a.roll_deg:g} deg roll (right), magic formula, {a.rider} rider")
    print("speed_m_s  steer_deg  torque_Nm  radius_m  | static loads: steer_deg  torque_Nm")
    for d, s in zip(turns["dynamic"], turns["static"], strict=True):
        print(f"{d[0]:9.1f}  {np.degrees(d[1]):9.3f}  {d[2]:9.2f}  {d[3]:8.1f}  |"
              f"  {np.degrees(s[1]):20.3f}  {s[2]:9.2f}")
    wspeeds = _range(a.wobble_speeds)
    trail, damper = v["tyres.front_pneumatic_trail"], v["steering.damper"]
    studies = {
        "tyres.front_pneumatic_trail": wobble_vs(a.model, a.rider, "tyres.front_pneumatic_trail",
                                                 (0.0, trail, 2 * trail), wspeeds),
        "steering.damper": wobble_vs(a.model, a.rider, "steering.damper",
                                     (0.0, damper, 2 * damper), wspeeds),
    }
    for key, rows in studies.items():
        print(f"wobble against {key} (linear tyres, {a.rider} rider): frequency [Hz], zeta [1]")
        print("value      " + "  ".join(f"{V:11.0f}m/s" for V in wspeeds))
        for val, modes in rows.items():
            print(f"{val:9.4g}  " + "  ".join(f"{f:6.2f} {z:7.3f}" for f, z in modes))
    if a.json:
        doc = {
            "model": a.model, "rider": a.rider, "roll_rad": roll,
            "units": {"speed": "m/s", "steer": "rad", "steer_torque": "N m (positive left)",
                      "radius": "m", "frequency": "Hz", "damping_ratio": "1"},
            "steady_turns": {load: [dict(zip(("speed", "steer", "steer_torque", "radius"), r,
                                             strict=True)) for r in rows]
                             for load, rows in turns.items()},
            "wobble_speeds": wspeeds.tolist(),
            "wobble": {key: {str(val): [{"frequency": f, "damping_ratio": z} for f, z in m]
                             for val, m in rows.items()} for key, rows in studies.items()},
        }
        write_json(a.json, doc)
        print(f"wrote {a.json}")
    if a.plot:
        _plot(a, turns, wspeeds, studies)
        print(f"wrote {a.plot}")
    return 0


def _plot(a, turns, wspeeds, studies) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_p, ax_d) = plt.subplots(1, 3, figsize=(12.0, 3.8))
    for load, style in (("dynamic", "-"), ("static", "--")):
        rows = turns[load]
        ax_t.plot([r[0] for r in rows], [r[2] for r in rows], style, label=f"{load} loads")
    ax_t.set_xlabel("speed [m/s]")
    ax_t.set_ylabel("steer torque [N m] (+ left)")
    ax_t.set_title(f"steady turn, {a.roll_deg:g} deg roll right, MF")
    for ax, key, unit in ((ax_p, "tyres.front_pneumatic_trail", "m"),
                          (ax_d, "steering.damper", "N m s/rad")):
        for val, modes in studies[key].items():
            ax.plot(wspeeds, [z for _, z in modes], "o-", label=f"{val:g} {unit}")
        ax.set_xlabel("speed [m/s]")
        ax.set_ylabel("wobble damping ratio [1]")
        ax.set_title(key)
    for ax in (ax_t, ax_p, ax_d):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"{a.model}, {a.rider} rider", fontsize=9)
    fig.tight_layout()
    atomic_write(a.plot, lambda fh: fig.savefig(fh, format="png", dpi=90))


if __name__ == "__main__":
    sys.exit(main())
