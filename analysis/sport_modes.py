"""Wobble and weave of a motorcycle set against speed, identified by eigenvector content.

Usage: python analysis/sport_modes.py [--model sharp-limebeer2001] [--rider rigid]
           [--tyre linear] [--speeds 5:80:76] [--every 5] [--plot OUT.png]

Prints speed [m/s], then frequency [Hz] and damping ratio [1] of wobble and weave. The
modes are found by what they are, not by the package's labels. Each eigenvector's
displacements (the coordinates, and the heading: the yaw-rate state over |lambda|) are
weighted by the square root of their diagonal mass-matrix entry, so that a light rider
joint (the head) does not dominate. Weave is the mode between 0.3 and 5 Hz with the
largest roll-and-heading share of those weighted displacements (above 0.5). Wobble is
the mode above 4 Hz with the largest steer share of the unweighted ones (above 0.3;
weighted, the heavy roll axis would hide it). "-": no such mode (weave is not
oscillatory at low speed).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.model.vehicle import build_vehicle


@dataclass(frozen=True)
class Mode:
    """One oscillatory mode: eigenvalue [1/s], frequency [Hz], damping ratio [1]."""

    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float


def candidates(rd: ReducedDynamics, speed: float) -> tuple[list, list]:
    """Wobble and weave candidates at ``speed`` [m/s]: lists of (score, eigenvalue [1/s]),
    the score being the steer share (wobble, above 0.3) or the roll-and-heading share
    (weave, above 0.5); below these a mode is neither."""
    lin = rd.linearise(speed)
    states = lin.states
    veh = rd.vehicle
    M = pin.crba(veh.model, veh.model.createData(), veh.q0)
    M = 0.5 * (M + M.T)
    q_index = {name: i for i, name in enumerate(veh.q_names)}
    # Coordinates, and the heading behind the yaw-rate state (the lateral displacement is
    # left out: at speed it grows like V / omega and would swamp every lateral mode).
    rows, weights, names = [], [], []
    for i, s in enumerate(states):
        name = {"yaw_rate": "yaw"}.get(s, s)
        if name in q_index:
            rows.append(i)
            weights.append(np.sqrt(M[q_index[name], q_index[name]]))
            names.append(name)
    is_rate = np.array([states[i] == "yaw_rate" for i in rows])
    roll, steer, yaw = names.index("roll"), names.index("steer"), names.index("yaw")
    lam, V = np.linalg.eig(lin.A)
    wobbles, weaves = [], []
    for j in np.flatnonzero(lam.imag > 1e-6):
        raw = np.abs(V[rows, j]) / np.where(is_rate, abs(lam[j]), 1.0)
        share = raw * weights / np.linalg.norm(raw * weights)
        f = lam[j].imag / (2 * np.pi)
        steer_share = float(raw[steer] / np.linalg.norm(raw))
        if f > 4.0 and steer_share > 0.3:
            wobbles.append((steer_share, complex(lam[j])))
        lateral = float(np.hypot(share[roll], share[yaw]))
        if 0.3 < f < 5.0 and lateral > 0.5:
            weaves.append((lateral, complex(lam[j])))
    return wobbles, weaves


def _mode(x: complex | None) -> Mode | None:
    return None if x is None else Mode(x, x.imag / (2 * np.pi), -x.real / abs(x))


def wobble_and_weave(rd: ReducedDynamics, speed: float) -> tuple[Mode | None, Mode | None]:
    """Wobble and weave at one ``speed`` [m/s]: the best-scoring candidates (None: none)."""
    return tuple(_mode(max(c)[1] if c else None) for c in candidates(rd, speed))


def sweep(
    model: str, rider: str | None, tyre: str, speeds: np.ndarray
) -> list[tuple[float, Mode | None, Mode | None]]:
    """(speed [m/s], wobble, weave) at each speed, each mode followed by continuity from
    where it is least ambiguous: the wobble both ways from the speed of its largest steer
    share, the weave (not oscillatory at low speed) from the highest speed down. Where
    several modes share the motion (the weave and the biomechanical rider's lateral modes;
    the wobble and the frame-twist mode, which can carry as large a steer share at low and
    high speed), the nearest eigenvalue continues the branch."""
    return track(ReducedDynamics(build_vehicle(model, rider=rider, tyre=tyre)), speeds)


def track(rd: ReducedDynamics, speeds: np.ndarray) -> list[tuple[float, Mode | None, Mode | None]]:
    """:func:`sweep` on a model already built."""
    up = [int(k) for k in np.argsort(speeds)]
    found = {k: candidates(rd, float(speeds[k])) for k in up}
    picked: dict[int, list] = {k: [None, None] for k in up}
    best = [max(found[k][0])[0] if found[k][0] else 0.0 for k in up]
    i0 = int(np.argmax(best))
    for m, runs in ((0, (up[i0:], up[i0::-1])), (1, (up[::-1],))):
        for order in runs:
            prev = None
            for k in order:
                c = found[k][m]
                if not c:
                    prev = None
                    continue
                lam = max(c)[1] if prev is None else min(c, key=lambda x: abs(x[1] - prev))[1]
                picked[k][m] = prev = lam
    return [(float(speeds[k]), *(_mode(x) for x in picked[k])) for k in range(len(speeds))]


def plot(model: str, tyre: str, speeds: np.ndarray, out: str) -> None:
    """Wobble and weave frequency [Hz] and damping ratio [1] against speed, each rider."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_f, ax_z) = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0))
    for rider, colour in (("rigid", "C0"), ("upper_body", "C1"), ("biomechanical", "C2")):
        rows = sweep(model, rider, tyre, speeds)
        for k, (name, style) in enumerate((("wobble", "-"), ("weave", "--"))):
            v = [r[0] for r in rows if r[1 + k] is not None]
            m = [r[1 + k] for r in rows if r[1 + k] is not None]
            label = f"{name}, {rider} rider"
            ax_f.plot(v, [x.frequency_hz for x in m], style, color=colour, label=label)
            ax_z.plot(v, [x.damping_ratio for x in m], style, color=colour, label=label)
    ax_z.axhline(0.0, color="k", lw=0.8)
    ax_f.set_ylabel("frequency [Hz]")
    ax_z.set_ylabel("damping ratio [1]")
    ax_z.set_xlabel("speed [m/s]")
    ax_f.set_title(f"{model}, {tyre} tyres: wobble (solid) and weave (dashed)")
    ax_f.legend(fontsize=7, ncol=2)
    ax_f.grid(alpha=0.3)
    ax_z.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=90)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", default="sharp-limebeer2001")
    p.add_argument("--rider", default=None)
    p.add_argument("--tyre", default="linear")
    p.add_argument("--speeds", default="5:80:76", help="START:STOP:N in m/s")
    p.add_argument("--every", type=int, default=5, help="print every n-th speed")
    p.add_argument("--plot", metavar="OUT.png", help="plot every rider fidelity instead")
    a = p.parse_args(argv)
    lo, hi, n = a.speeds.split(":")
    speeds = np.linspace(float(lo), float(hi), int(n))
    if a.plot:
        plot(a.model, a.tyre, speeds, a.plot)
        print(f"wrote {a.plot}")
        return 0
    print("speed_m_s  wobble_hz  wobble_zeta  weave_hz  weave_zeta")

    def cols(m: Mode | None) -> str:
        return (
            "        -            -"
            if m is None
            else f"{m.frequency_hz:9.2f}  {m.damping_ratio:11.3f}"
        )

    for v, wob, wea in sweep(a.model, a.rider, a.tyre, speeds[:: a.every]):
        print(f"{v:9.1f}  {cols(wob)}  {cols(wea)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
