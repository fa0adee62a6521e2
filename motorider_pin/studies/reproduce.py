"""Reproduce the seed paper's analyses into a folder with an index.html.

* Eigenvalues against speed (0-80 m/s) for each rider fidelity, rigid rolling and linear
  tyres (the paper's Fig. 7 discussion: weave, wobble, capsize).
* Manoeuvres (Fig. 8-10 analogues): cornering with counter-steer and a lane change on rigid
  rolling; the pelvis disturbance at 60 m/s with tyres for every rider, with whether the
  oscillation after it grows or decays and why (the closed loop's spectrum).
* A table of peak steer torque, maximum roll and steer angle against the paper's 39 N m,
  41 deg, 3 deg and the studies it cites (Moreno: 49 deg, 1.3 deg, 40 N m; Barbagallo:
  37 deg).
"""

from __future__ import annotations

import html
import itertools
import json
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np

from motorider_pin.control.gains import ControlGains, default_gains_path
from motorider_pin.control.loops import active_loops
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.io import atomic_write, write_json
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.simulation.maneuvers import MANEUVERS
from motorider_pin.simulation.reference import simulate
from motorider_pin.simulation.seat import seat_pair_map
from motorider_pin.stability.eigen_sweep import eigen_sweep
from motorider_pin.studies.tune import activation_lags, closed_loop, spectrum
from motorider_pin.viz.plots import (
    comparison_labels,
    lateral_labels,
    plot_eigen_sweep,
    plot_fidelity_comparison,
    plot_run,
)

__all__ = ["PAPER", "envelope_growth_rate", "pelvis_disturbance_case", "reproduce_seed"]

#: The seed paper's and its cited studies' manoeuvre figures.
PAPER = {
    "this paper": {"peak steer torque [N m]": 39.0, "max roll [deg]": 41.0, "max steer [deg]": 3.0},
    "Moreno [38]": {
        "peak steer torque [N m]": 40.0,
        "max roll [deg]": 49.0,
        "max steer [deg]": 1.3,
    },
    "Barbagallo [39]": {"max roll [deg]": 37.0},
}


#: Forward speed of the paper's pelvis disturbance [m/s].
PELVIS_SPEED = 60.0

#: Window of the envelope (window maxima) whose growth rate the table reports [s].
ENVELOPE_WINDOW = 0.5


def envelope_growth_rate(t: np.ndarray, x: np.ndarray, start: float,
                         window: float = ENVELOPE_WINDOW, floor: float = 1e-6) -> float | None:
    """Exponential growth rate [1/s] of the envelope of ``x`` after ``start`` [s].

    The envelope is the largest ``|x|`` in each complete window of ``window`` seconds
    from ``start``; the rate is the least-squares slope of its logarithm against the
    windows' mid-times (negative: decaying). Only the leading windows whose envelope is
    above ``floor`` (in ``x``'s unit; below it is the integrator's noise) count; None if
    fewer than two do (no response).
    """
    edges = np.arange(start, t[-1] + 1e-9, window)
    env = np.array([np.abs(x[(t >= a) & (t < b)]).max(initial=0.0)
                    for a, b in itertools.pairwise(edges)])
    n = int(np.argmin(np.append(env > floor, False)))  # leading windows above the floor
    if n < 2:
        return None
    mid = 0.5 * (edges[:n] + edges[1 : n + 1])
    return float(np.polyfit(mid, np.log(env[:n]), 1)[0])


def pelvis_disturbance_case(rider: str, tyre: str, duration: float, out: Path) -> dict:
    """The paper's pelvis disturbance at :data:`PELVIS_SPEED` on the seed motorcycle with
    ``rider`` and ``tyre``, with the shipped gains: the run
    (``out/run_pelvis_disturbance_<rider>_<tyre>.npz`` and ``.png``) and its table row:
    status, peaks, the envelope growth rates of steer and roll after the pulse
    (:func:`envelope_growth_rate`), the closed loop's
    largest real part at that speed (:func:`~motorider_pin.studies.tune.spectrum`, the
    gains file's ``spectrum``) and whether and why the oscillation grows or decays."""
    vehicle = build_vehicle("seed-motorcycle", rider=rider, tyre=tyre)
    path = default_gains_path(vehicle)
    gains = ControlGains.from_file(path)
    rd = ReducedDynamics(vehicle)
    maneuver = MANEUVERS["pelvis_disturbance"]()
    speed = PELVIS_SPEED
    run = simulate(rd, maneuver, speed, duration, gains=gains)
    stem = f"run_pelvis_disturbance_{rider}_{tyre}"
    run.save(out / f"{stem}.npz")
    plot_run(run, out / f"{stem}.png",
             title=f"pelvis disturbance at {speed:g} m/s, {rider} rider, {tyre} tyres")
    at = gains.at(speed)
    loops = tuple(lp.name for lp, _ in active_loops(vehicle.q_names)
                  if any(getattr(at, g) != 0.0 for g in lp.gain_names))
    max_re = spectrum(rd, speed, at, loops)
    force = run.signals["pelvis_seat_force"]
    pulse_end = float(run.t[force != 0.0].max())
    i_roll, i_steer = vehicle.index("roll"), vehicle.index("steer")
    rates = {c: envelope_growth_rate(run.t, run.q[:, i], pulse_end)
             for c, i in (("steer", i_steer), ("roll", i_roll))}
    why = f"closed loop {'un' if max_re > 0 else ''}stable at {speed:g} m/s (max Re " \
          f"{max_re:+.3g} 1/s, {path.name})"
    speeds = gains.schedule[0] if gains.schedule else ()
    if speeds and speed > max(speeds):
        why += f"; {speed:g} m/s is above the gains' schedule (held at {max(speeds):g} m/s)"
    frequency = None
    if rates["steer"] is None:
        verdict = "no response"
        if not np.any(np.asarray(seat_pair_map(rd)(vehicle.q0))):
            why = ("the rider is welded to the frame: the pelvis-seat pair acts within one "
                   f"rigid body and cancels (zero generalised force); {why}")
    else:
        verdict = "grows" if run.outcome == "diverged" or rates["steer"] > 0 else "decays"
        # The steer oscillation's frequency, and the least damped closed-loop mode within
        # 1 Hz of it (the one that lasts).
        after = run.t > pulse_end
        x = run.q[after, i_steer] - run.q[after, i_steer].mean()
        spec = np.abs(np.fft.rfft(x * np.hanning(x.size)))
        frequency = float(np.fft.rfftfreq(x.size, run.t[1] - run.t[0])[spec.argmax()])
        modes = []
        for lag in activation_lags():
            lam = np.linalg.eigvals(closed_loop(rd, speed, at, loops, True, lag)[0])
            near = lam[np.abs(lam.imag / (2 * np.pi) - frequency) < 1.0]
            modes.append(near[np.argmax(near.real)] if near.size else
                         lam[np.argmin(np.abs(lam.imag / (2 * np.pi) - frequency))])
        why = (f"the {frequency:.2g} Hz steer oscillation: its least damped closed-loop mode "
               + " / ".join(f"{m.real:+.2f} 1/s at {m.imag / (2 * np.pi):.2f} Hz"
                            for m in modes)
               + " (fast / slow activation lag); " + why)
    return {
        "maneuver": "pelvis_disturbance", "rider": rider, "tyre": tyre, "speed": speed,
        "status": run.status,
        "max |pelvis-seat force| [N]": float(np.abs(force).max()),
        "max roll [deg]": float(np.degrees(np.abs(run.q[:, i_roll]).max())),
        "max steer [deg]": float(np.degrees(np.abs(run.q[:, i_steer]).max())),
        "steer growth rate [1/s]": rates["steer"], "roll growth rate [1/s]": rates["roll"],
        "steer oscillation [Hz]": frequency,
        "closed-loop max Re at 60 m/s [1/s]": max_re, "oscillation": verdict, "why": why,
        "plot": f"{stem}.png",
    }


def _mode_summary(sweep) -> dict[str, dict]:
    """Every named lateral mode of a sweep (weave, wobble, capsize and the rider modes that
    take part): its frequency range [Hz], largest real part [1/s] and stability crossings."""
    summary = {}
    for label in lateral_labels(sweep):
        j = sweep.column(label)
        f = sweep.frequencies_hz[:, j]
        summary[label] = {
            "frequency_hz_range": [float(f.min()), float(f.max())],
            "max_real_part": float(sweep.eigenvalues[:, j].real.max()),
            "stability_crossings": [
                {"speed": c["speed"], "to": c["to"]}
                for c in sweep.stability_crossings
                if c["mode"] == label
            ],
        }
    return summary


def _eigen_sweeps(out: Path, n_speeds: int, progress: Callable[[str], None]):
    """The eigen-sweeps of every rider fidelity on rigid rolling and linear tyres, plotted
    into ``out``: the table rows and the sweeps by tyre and rider."""
    eig_rows = []
    sweeps_by_tyre: dict[str, dict] = {}
    for tyre in ("rigid", "linear"):
        for rider in ("rigid", "upper_body", "biomechanical"):
            progress(f"eigen-sweep: {rider} rider, {tyre} tyres")
            rd = ReducedDynamics(build_vehicle("seed-motorcycle", rider=rider, tyre=tyre))
            speeds = np.linspace(0.0 if tyre == "rigid" else 2.0, 80.0, n_speeds)
            sweep = eigen_sweep(rd, speeds)
            sweeps_by_tyre.setdefault(tyre, {})[rider] = sweep
            stem = f"eigen_{rider}_{tyre}"
            plot_eigen_sweep(
                sweep, out / f"{stem}.png", title=f"seed-motorcycle, {rider} rider, {tyre} tyres"
            )
            eig_rows.append(
                (rider, tyre, len(sweep.states), _mode_summary(sweep), sweep.critical_speeds,
                 f"{stem}.png")
            )
    return eig_rows, sweeps_by_tyre


def _rigid_maneuvers(out: Path, fidelities: tuple[str, ...], duration: float,
                     progress: Callable[[str], None]) -> list[dict]:
    """The corner and the lane change at 20 m/s on rigid rolling for each fidelity with
    shipped gains (runs and plots into ``out``): one table row per run."""
    runs = []
    cases = [
        ("corner", 20.0, MANEUVERS["corner"](math.radians(41.0))),
        ("lane_change", 20.0, MANEUVERS["lane_change"]()),
    ]
    for rider in fidelities:
        if rider == "biomechanical":
            continue
        vehicle = build_vehicle("seed-motorcycle", rider=rider)
        path = default_gains_path(vehicle)
        if not path.is_file():
            progress(f"skip {rider}: no shipped gains ({path.name})")
            continue
        gains = ControlGains.from_file(path)
        rd = ReducedDynamics(vehicle)
        for name, speed, maneuver in cases:
            progress(f"simulate: {name} at {speed:g} m/s, {rider} rider")
            run = simulate(rd, maneuver, speed, duration, gains=gains.at(speed))
            stem = f"run_{name}_{rider}"
            run.save(out / f"{stem}.npz")
            plot_run(
                run,
                out / f"{stem}.png",
                title=f"{name} at {speed:g} m/s, {rider} rider (neural command)",
            )
            i_roll, i_steer = vehicle.index("roll"), vehicle.index("steer")
            runs.append(
                {
                    "maneuver": name,
                    "rider": rider,
                    "speed": speed,
                    "status": run.status,
                    # The torque at the handlebar (through the grips with hands on them).
                    "peak steer torque [N m]": float(np.abs(run.signals.get(
                        "handlebar_torque", run.signals["steer_delivered"])).max()),
                    "peak muscle steer-equivalent torque [N m]": float(
                        np.abs(run.signals["steer_delivered"]).max()),
                    "max roll [deg]": float(np.degrees(np.abs(run.q[:, i_roll]).max())),
                    "max steer [deg]": float(np.degrees(np.abs(run.q[:, i_steer]).max())),
                    "plot": f"{stem}.png",
                }
            )
    return runs


def _cell(value) -> str:
    text = f"{value:.2f}" if isinstance(value, float) else str(value or "")
    return f"<td>{html.escape(text)}</td>"


def _table(rows, cols) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in cols)
    body = "".join("<tr>" + "".join(_cell(r.get(c)) for c in cols) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _maneuver_sections(runs: list[dict], disturbance_rows: list[dict]) -> list[str]:
    """The page's manoeuvre tables (against the paper; the pelvis disturbance) and plots."""
    sections: list[str] = []
    cols = [
        "maneuver",
        "rider",
        "speed",
        "peak steer torque [N m]",
        "peak muscle steer-equivalent torque [N m]",
        "max roll [deg]",
        "max steer [deg]",
        "status",
    ]
    paper_rows = [{"maneuver": k, **v} for k, v in PAPER.items()]
    sections.append("<h2>Manoeuvres against the paper</h2>" + _table(runs + paper_rows, cols))
    sections.append(
        "<p>Differences: the paper does not state the cornering speed or radius, its "
        "controller gains, the rider's mass distribution beyond Table 2 or any tyre data; "
        "here the corner is a 41&deg; roll target at 20 m/s with gains from "
        "<code>motorider tune</code>, the motorcycle rolls on rigid wheels, and the arms "
        "hold the bars through Table 2's K_a. The steer torque is the torque at the handlebar "
        "(through the grips' reactions where the hands hold them; the muscles' "
        "steer-equivalent torque beside it). It depends mostly on "
        "speed, roll rate and the arms' stiffness, so it differs from the paper's 39 N m.</p>"
    )
    dcols = ["rider", "tyre", "status", "max |pelvis-seat force| [N]", "max roll [deg]",
             "max steer [deg]", "steer growth rate [1/s]", "roll growth rate [1/s]",
             "steer oscillation [Hz]", "closed-loop max Re at 60 m/s [1/s]", "oscillation", "why"]
    sections.append(
        "<h2>Pelvis disturbance at 60 m/s, with tyres</h2>"
        "<p>The paper's disturbance (a 200 N, 0.2 s lateral force pulse between the rider's "
        "pelvis and the seat from 1 s, an internal pair through the two bodies' point "
        "Jacobians) with the shipped gains. Growth rates: least-squares slope of the log "
        f"of the {ENVELOPE_WINDOW:g} s window maxima of |steer| and |roll| after the pulse "
        "(negative: the oscillation decays). The closed-loop max real part is the "
        "linearisation's (straight running, over the activation lags; the <code>spectrum"
        "</code> block of the gains file holds it at the scheduled speeds).</p>"
        + _table(disturbance_rows, dcols)
    )
    for r in runs + disturbance_rows:
        sections.append(
            f"<h3>{html.escape(r['maneuver'])}, {html.escape(r['rider'])} rider"
            f"{', ' + html.escape(r['tyre']) + ' tyres' if 'tyre' in r else ''}</h3>"
            f"<img src='{r['plot']}' width='900'>"
        )
    return sections


def _eigen_sections(out: Path, eig_rows, sweeps_by_tyre: dict[str, dict]) -> list[str]:
    """The page's eigenvalue part: the fidelity comparison with linear tyres (plotted into
    ``out``) and each sweep's mode table and plot."""
    sections = ["<h2>Eigenvalues against speed</h2>"]
    if "linear" in sweeps_by_tyre:
        sweeps = sweeps_by_tyre["linear"]
        labels = comparison_labels(sweeps)
        plot_fidelity_comparison(
            sweeps,
            out / "fidelity_comparison.png",
            labels=labels,
            title="seed motorcycle, linear tyres: lateral modes of each rider fidelity",
        )
        sections.append(
            "<h3>Lateral modes of the three fidelities, linear tyres</h3>"
            "<img src='fidelity_comparison.png' width='900'>"
        )
    for rider, tyre, n, summary, crit, png in eig_rows:
        rows = "".join(
            f"<tr><td>{html.escape(label)}</td>"
            f"<td>{m['frequency_hz_range'][0]:.2f}-{m['frequency_hz_range'][1]:.2f}</td>"
            f"<td>{m['max_real_part']:.3g}</td><td>"
            + html.escape(
                ", ".join(f"{c['speed']:.2f} m/s to {c['to']}" for c in m["stability_crossings"])
                or "none"
            )
            + "</td></tr>"
            for label, m in summary.items()
        )
        sections.append(
            f"<h3>{rider} rider, {tyre} tyres ({n} states)</h3>"
            "<table><tr><th>mode</th><th>frequency [Hz]</th><th>max Re [1/s]</th>"
            f"<th>stability crossings</th></tr>{rows}</table>"
            f"<pre>{html.escape(json.dumps({'critical_speeds': crit}))}</pre>"
            f"<img src='{png}' width='900'>"
        )
    return sections


def reproduce_seed(
    out: Path,
    fidelities: tuple[str, ...] = ("rigid", "upper_body"),
    quick: bool = False,
    progress: Callable[[str], None] = print,
) -> Path:
    """Run the analyses and write ``out/index.html`` (returns its path).

    Parameters
    ----------
    out : Path
        Folder (created if missing).
    fidelities : tuple of str
        Rider fidelities of the corner and lane change on rigid rolling (the eigen-sweeps
        always cover all three; the biomechanical rider is left out here, its runs take
        long). The paper's pelvis disturbance at 60 m/s runs with linear and Magic Formula
        tyres for all three riders (:func:`pelvis_disturbance_case`; quick mode: linear
        tyres, rigid and upper-body riders).
    quick : bool
        Fewer speeds and shorter manoeuvres (for smoke tests).
    """
    out.mkdir(parents=True, exist_ok=True)
    eig_rows, sweeps_by_tyre = _eigen_sweeps(out, 41 if quick else 161, progress)
    duration = 3.0 if quick else 6.0  # of the manoeuvres [s]
    runs = _rigid_maneuvers(out, fidelities, duration, progress)
    # The paper's pelvis disturbance at 60 m/s, with tyres, for every rider.
    disturbance_rows = []
    riders = ("rigid", "upper_body") if quick else ("rigid", "upper_body", "biomechanical")
    for tyre in ("linear",) if quick else ("linear", "magic_formula"):
        for rider in riders:
            progress(f"simulate: pelvis disturbance at 60 m/s, {rider} rider, {tyre} tyres")
            disturbance_rows.append(pelvis_disturbance_case(rider, tyre, duration, out))
    write_json(
        out / "summary.json",
        {
            "eigen": [
                {"rider": r, "tyre": t, "states": n, "modes": s, "critical_speeds": c}
                for r, t, n, s, c, _ in eig_rows
            ],
            "maneuvers": runs,
            "pelvis_disturbance": disturbance_rows,
            "paper": PAPER,
        },
    )
    sections = _maneuver_sections(runs, disturbance_rows)
    sections += _eigen_sections(out, eig_rows, sweeps_by_tyre)
    page = (
        "<!doctype html><html><head><meta charset='utf-8'><title>motorider_pin: seed "
        "paper reproduction</title><style>body{font-family:sans-serif;max-width:1000px;"
        "margin:auto} table{border-collapse:collapse} td,th{border:1px solid #aaa;"
        "padding:3px 6px}</style></head><body><h1>Seed paper reproduction</h1>"
        + "".join(sections)
        + "</body></html>"
    )
    index = out / "index.html"
    atomic_write(index, lambda fh: fh.write(page.encode("utf-8")))
    return index
