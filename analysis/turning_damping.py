"""Damping and frequency of the oscillatory modes about steady turns, against roll angle.

At one forward speed, steady turns are solved at each roll angle
(``motorider_pin.stability.turning``,
continued from straight running), linearised with the steer torque and the speed held, and
their modes tracked across roll; each tracked branch keeps the label its mode has in the
straight-running eigen-sweep at that speed (weave, wobble, ...). Prints a table (steer angle,
steer torque, radius; per oscillatory mode the damping ratio ``-Re/|lambda|``, the damped
frequency ``|Im|/2 pi`` and the share of roll + steer in its mode shape) and plots damping ratio,
frequency and real part against roll.

Usage:
  python analysis/turning_damping.py --model sharp1971 --tyre linear --speed 40 \\
      --rolls 0:0.8:41 --out sharp_turning.png
  python analysis/turning_damping.py --model seed-motorcycle --rider rigid --tyre linear \\
      --speed 60 --rolls 0:45:46 --degrees --out seed_turning.png
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.io import atomic_write, check_writable
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import ParameterError
from motorider_pin.stability.modes import mode_column
from motorider_pin.stability.turning import TurnSweep, turn_eigenvalues


def parse_rolls(text: str, degrees: bool) -> np.ndarray:
    """``START:STOP:N`` -> N evenly spaced roll angles [rad] (given in degrees with --degrees)."""
    parts = text.split(":")
    try:
        start, stop, n = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3 or n < 2:
            raise ValueError
    except (ValueError, IndexError):
        raise ValueError(
            f"--rolls {text}: expected START:STOP:N with N >= 2, e.g. 0:0.8:41"
        ) from None
    rolls = np.linspace(start, stop, n)
    return np.radians(rolls) if degrees else rolls


def oscillatory_modes(sweep: TurnSweep) -> list[tuple[str, int]]:
    """(label, column) of each oscillatory mode, slowest first: one column per name, the
    one :func:`motorider_pin.stability.modes.mode_column` picks (of a pair, the member with Im >
    0)."""
    lam = sweep.eigenvalues
    osc = np.abs(lam.imag) > 1e-9 * (1.0 + np.abs(lam))
    out = [
        (label, mode_column(sweep.labels, lam, label))
        for label in dict.fromkeys(sweep.labels)
        if any(osc[:, j].any() for j, lab in enumerate(sweep.labels) if lab == label)
    ]
    # Slowest first (by frequency at the first roll angle).
    out.sort(key=lambda m: abs(lam[0, m[1]].imag))
    return out


def lateral_share(rd: ReducedDynamics, sweep: TurnSweep, j: int) -> np.ndarray:
    """Share of roll + steer in the kinetic energy of mode ``j``'s coordinate motion, per roll.

    ``M_ii |x_i|^2`` summed over roll and steer, over the sum for all linear coordinates, with
    ``M`` the reduced mass matrix at the turn (diagonal only, as the mode labels weigh shares):
    a guide to whether the branch is still a lateral mode once the turn couples it to the
    in-plane (suspension) motion.
    """
    nl, nr = len(rd.lin_q), len(rd.lin_u)
    lat = [rd.coordinates.index(c) for c in ("roll", "steer")]
    share = np.empty(len(sweep.turns))
    for k, turn in enumerate(sweep.turns):
        _, u = rd.configuration(turn.x, turn.speed)
        forces = [turn.x[nl + nr :]] if rd.tyres else []
        Mr = np.asarray(rd.udot(turn.q, u, np.zeros(rd.vehicle.nv), *forces)[2])
        w = np.diag(Mr)[rd.lin_u[:nl]]
        energy = w * np.abs(sweep.eigenvectors[k, :nl, j]) ** 2
        share[k] = energy[lat].sum() / energy.sum()
    return share


def table(rd: ReducedDynamics, sweep: TurnSweep, modes: list[tuple[str, int]]) -> str:
    head = f"{'roll':>6} {'steer':>8} {'T_steer':>8} {'radius':>9}"
    sub = f"{'[deg]':>6} {'[deg]':>8} {'[N m]':>8} {'[m]':>9}"
    # The lateral share only says something when there are coordinates besides roll, steer.
    shares = {j: lateral_share(rd, sweep, j) for _, j in modes} if len(rd.lin_q) > 2 else {}
    width = 22 if shares else 16
    for name, _ in modes:
        head += f" | {name[:width]:^{width}}"
        sub += f" | {'zeta':>6} {'f [Hz]':>7}" + (f" {'lat':>5}" if shares else "")
    lines = [head, sub]
    zeta, freq = sweep.damping_ratios, sweep.frequencies_hz
    for k, turn in enumerate(sweep.turns):
        row = (
            f"{np.degrees(turn.roll):6.1f} {np.degrees(turn.steer):8.4f}"
            f" {turn.steer_torque:8.3f} {abs(turn.radius):9.4g}"
        )
        for _, j in modes:
            row += f" | {zeta[k, j]:6.3f} {freq[k, j]:7.3f}"
            if shares:
                row += f" {shares[j][k]:5.2f}"
        lines.append(row)
    return "\n".join(lines)


def plot(sweep: TurnSweep, modes: list[tuple[str, int]], path: Path, title: str) -> None:
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    roll = np.degrees(sweep.rolls)
    for name, j in modes:
        lam = sweep.eigenvalues[:, j]
        (line,) = axes[0].plot(roll, sweep.damping_ratios[:, j], "-", label=name)
        axes[1].plot(roll, sweep.frequencies_hz[:, j], "-", color=line.get_color())
        axes[2].plot(roll, lam.real, "-", color=line.get_color())
    for ax in (axes[0], axes[2]):
        ax.axhline(0.0, color="k", lw=0.8)
    axes[0].set(xlabel="roll angle [deg]", ylabel="damping ratio [-]", title="damping ratio")
    axes[1].set(xlabel="roll angle [deg]", ylabel="frequency [Hz]", title="damped frequency")
    axes[2].set(xlabel="roll angle [deg]", ylabel="real part [1/s]", title="real part")
    axes[0].legend(loc="best", fontsize="small")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle(title)
    fmt = path.suffix.lstrip(".") or "png"
    atomic_write(path, lambda fh: fig.savefig(fh, format=fmt, dpi=120))
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model", default="benchmark", help="shipped set name or file")
    parser.add_argument("--speed", type=float, required=True, help="forward speed [m/s]")
    parser.add_argument("--rolls", default="0:0.6:31", help="START:STOP:N roll angles [rad]")
    parser.add_argument("--degrees", action="store_true", help="--rolls are in degrees")
    parser.add_argument("--rider", help="rider fidelity: rigid, upper_body, biomechanical")
    parser.add_argument("--tyre", help="rigid, linear or magic_formula")
    parser.add_argument("--out", help="figure (png, svg, pdf)")
    args = parser.parse_args(argv)
    try:
        rolls = parse_rolls(args.rolls, args.degrees)
        out = check_writable(args.out) if args.out else None
        vehicle = build_vehicle(args.model, rider=args.rider, tyre=args.tyre)
        rd = ReducedDynamics(vehicle)
        sweep = turn_eigenvalues(rd, args.speed, rolls)
    except (ValueError, ParameterError) as exc:
        print(f"turning_damping: {exc}", file=sys.stderr)
        return 2
    modes = oscillatory_modes(sweep)
    title = (
        f"{vehicle.name} (rider {vehicle.fidelity}, tyres {vehicle.tyre}): steady turns at"
        f" {args.speed:g} m/s"
    )
    print(title)
    print(table(rd, sweep, modes))
    print(
        "zeta = -Re/|lambda|, f = |Im|/2pi"
        + (
            ", lat = share of roll + steer in the mode's kinetic energy"
            if len(rd.lin_q) > 2
            else ""
        )
    )
    if out is not None:
        plot(sweep, modes, out, title)
        print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
