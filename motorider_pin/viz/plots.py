"""Matplotlib figures: eigenvalues against speed and root loci, labelled by mode; mode shapes
as phasors; the named modes of several models compared; run time histories.

The figures are :class:`matplotlib.figure.Figure` objects made without pyplot (no backend is
chosen, no global figure state); ``plot_eigen_sweep``, ``plot_run`` and
``plot_fidelity_comparison`` also draw into given axes (``ax=``), and a ``path`` writes the
figure atomically, in the format its suffix names (``.png``, ``.svg``, ...).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np
import yaml
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from motorider_pin.io import atomic_write
from motorider_pin.stability.eigen_sweep import EigenSweep

__all__ = [
    "ModeShape",
    "branch_styles",
    "comparison_labels",
    "lateral_labels",
    "legend_groups",
    "mode_shapes",
    "plot_eigen_sweep",
    "plot_fidelity_comparison",
    "plot_mode_shapes",
    "plot_run",
]

_COLOURS = {"weave": "C0", "capsize": "C1", "castor": "C2", "wobble": "C3"}


def _save(fig: Figure, path: str | Path | None, dpi: int) -> Figure:
    """Write the figure atomically when a path is given (format from the suffix)."""
    if path is not None:
        fmt = Path(path).suffix.lstrip(".") or "png"
        atomic_write(path, lambda fh: fig.savefig(fh, format=fmt, dpi=dpi))
    return fig


def _axes(ax, n: int, figsize: tuple[float, float], grid: tuple[int, int] | None = None):
    """``(figure, axes)``: the given axes (at least ``n``), else a new figure's grid of them
    (``grid`` rows and columns, one row of ``n`` by default)."""
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig, list(fig.subplots(*(grid or (1, n)), squeeze=False).ravel())
    axes = list(np.ravel(ax))
    if len(axes) < n:
        raise ValueError(f"ax: {n} axes needed, got {len(axes)}")
    return axes[0].figure, axes


def plot_eigen_sweep(
    sweep: EigenSweep, path: str | Path | None = None, title: str = "", ax=None
) -> Figure:
    """Real part [1/s] and frequency [Hz] against speed [m/s], and the root locus, by mode label.

    Parameters
    ----------
    sweep : EigenSweep
    path : str or Path, optional
        Output file, written atomically; the format follows the suffix.
    title : str
        Figure title.
    ax : sequence of three matplotlib Axes, optional
        Where to draw (real part, frequency, root locus); a new figure by default.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _axes(ax, 3, figsize=(15, 4.5))
    group = legend_groups(sweep.labels)
    styles = branch_styles([group[label] for label in sweep.labels])
    size = {g: sum(1 for n in dict.fromkeys(sweep.labels) if group[n] == g) for g in styles}
    seen: set[str] = set()
    for j, label in enumerate(sweep.labels):
        g = group[label]
        colour, ls = styles[g]
        lam = sweep.eigenvalues[:, j]
        many = f"{size[g]} branch" + ("es" if size[g] > 1 else "")
        name = None if g in seen else (g if g == label else f"{g} ({many})")
        seen.add(g)
        thin = g != label  # a grouped family: drawn lighter, so the machine's modes stand out
        kw = {"color": colour, "ls": ls, "lw": 0.8 if thin else 1.3, "marker": ".", "ms": 2,
              "alpha": 0.6 if thin else 1.0}
        axes[0].plot(sweep.speeds, lam.real, label=name, **kw)
        axes[1].plot(sweep.speeds, np.abs(lam.imag) / (2 * np.pi), **kw)
        axes[2].plot(lam.real, lam.imag, **kw)
    for a, b in sweep.stable_speed_ranges:
        axes[0].axvspan(
            a,
            b,
            color="0.9",
            zorder=0,
            label="self-stable" if a == sweep.stable_speed_ranges[0][0] else None,
        )
    for v in sweep.critical_speeds.values():
        axes[0].axvline(v, color="0.6", lw=0.8, ls="--")
    _scale_real_axes(sweep, axes)
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set(xlabel="speed [m/s]", ylabel="real part [1/s]", title="real part")
    axes[1].set(xlabel="speed [m/s]", ylabel="frequency [Hz]", title="damped frequency")
    axes[2].axvline(0.0, color="k", lw=0.8)
    axes[2].set(xlabel="real part [1/s]", ylabel="imaginary part [rad/s]", title="root locus")
    # One legend entry per named branch, beside the panels, in columns of at most 24.
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(
        handles,
        names,
        loc="outside right upper",
        fontsize="x-small" if len(names) > 12 else "small",
        ncol=1 + (len(names) - 1) // 24,
        title="mode",
    )
    for ax in axes:
        ax.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    return _save(fig, path, 120)


def _scale_real_axes(sweep: EigenSweep, axes) -> None:
    """Scale the real-part axes to the slow modes; fast, well-damped ones are noted, not
    drawn."""
    re = sweep.eigenvalues.real
    slow = re[:, (np.abs(sweep.eigenvalues) < 60.0).any(axis=0)]
    lo = min(float(slow.min()) if slow.size else -10.0, -1.0)
    hi = max(float(re.max()), 1.0)
    margin = 0.05 * (hi - lo)
    axes[0].set_ylim(lo - margin, hi + margin)
    axes[2].set_xlim(lo - margin, hi + margin)
    hidden = int((re.min(axis=0) < lo - margin).sum())
    if hidden:
        axes[0].text(0.01, 0.01, f"{hidden} faster modes below the axis", fontsize="small",
                     transform=axes[0].transAxes, color="0.4")


_LINE_CYCLE = ("-", "--", "-.", ":")
#: More distinct branch names than this and the rider's branches share a legend entry per
#: body part (a biomechanical rider has over 30 names).
MAX_LEGEND_NAMES = 12


def legend_groups(labels: Sequence[str]) -> dict[str, str]:
    """The legend entry of each branch name: the name itself, or, when there are more than
    :data:`MAX_LEGEND_NAMES` distinct names, the rider's branches grouped by body part
    (``rider legs 7`` and ``rider legs`` under ``rider legs``, ``rider head/castor 2`` under
    ``rider head``); the machine's modes keep their own entries."""
    names = list(dict.fromkeys(labels))
    if len(names) <= MAX_LEGEND_NAMES:
        return {n: n for n in names}
    return {n: re.sub(r" \d+$", "", n).split("/")[0] if n.startswith("rider") else n
            for n in names}



def branch_styles(labels: Sequence[str]) -> dict[str, tuple[str, object]]:
    """A (colour, line style) per distinct mode name: weave, capsize, castor and wobble
    keep fixed solid colours; every other branch gets its own combination of the tab20
    colours and four line styles (80 combinations, enough for 48-state models)."""
    palette = [c for k, c in enumerate(matplotlib.colormaps["tab20"].colors)
               if k not in (0, 2, 4, 6)]
    out: dict[str, tuple[str, object]] = {}
    k = 0
    for label in dict.fromkeys(labels):
        if label in _COLOURS:
            out[label] = (_COLOURS[label], "-")
            continue
        out[label] = (palette[k % len(palette)], _LINE_CYCLE[(k // len(palette)) % 4])
        k += 1
    return out


def _run_panels(run) -> list[tuple[str, list[tuple[str, np.ndarray | None]]]]:
    """plot_run's panels: ``(y label, [(label, values or None)])`` in N m, deg, deg/s, m, m/s, N."""
    names = list(run.q_names)
    deg = np.degrees
    # The torque a rider feels: at the handlebar, through the grips' reactions; with hands on
    # the grips the muscles' steer-equivalent torque is a second, labelled line.
    bar, delivered = run.signals.get("handlebar_torque"), run.signals.get("steer_delivered")
    through_grips = bar is not None and delivered is not None and not np.array_equal(bar, delivered)
    panels = [
        (
            "steer torque [N m]",
            [
                ("at the handlebar" if through_grips else "delivered",
                 bar if through_grips else delivered),
                ("muscle steer-equivalent", delivered if through_grips else None),
                ("demand", run.signals.get("steer_demand")),
            ],
        ),
        ("steer angle [deg]", [("steer", deg(run.q[:, names.index("steer")]))]),
        (
            "roll angle [deg]",
            [
                ("roll", deg(run.q[:, names.index("roll")])),
                ("reference", deg(run.signals["roll_reference"]))
                if "roll_reference" in run.signals
                else ("", None),
            ],
        ),
        ("roll rate [deg/s]", [("roll rate", deg(run.v[:, names.index("roll")]))]),
    ]
    if "pelvis_y" in names:
        panels.append(
            ("rider lateral motion [m]", [("pelvis_y", run.q[:, names.index("pelvis_y")])])
        )
    knees = [c for c in ("hip_left", "hip_right") if c in names]
    if knees:
        panels.append(
            (
                "knee lateral motion (hip angle) [deg]",
                [(c, deg(run.q[:, names.index(c)])) for c in knees],
            )
        )
    for lean in ("rider_lean", "waist_lean"):
        if lean in names:
            panels.append(("rider lean [deg]", [(lean, deg(run.q[:, names.index(lean)]))]))
    sig = run.signals
    ref = sig.get("speed_reference")
    if ref is not None and np.ptp(ref) > 0.0:  # braking, accelerating
        panels.append(("forward speed [m/s]",
                       [("speed", sig.get("forward_speed")), ("reference", ref)]))
    ends = [e for e in ("rear", "front") if f"{e}_normal_load" in sig]
    if ends:
        panels.append(("contact forces [N]",
                       [(f"{e} {kind}", sig.get(f"{e}_{kind}_force" if kind != "normal" else
                                                 f"{e}_normal_load"))
                        for e in ends for kind in ("normal", "longitudinal", "lateral")]))
    road = yaml.safe_load(run.road) if getattr(run, "road", "") else {}
    if road.get("profile") or road.get("random"):  # a road surface under the wheels
        panels.append(("road height under the wheel [m]",
                       [(e, sig.get(f"{e}_contact_z")) for e in ends]))
    return panels


def plot_run(run, path: str | Path | None = None, title: str = "", ax=None) -> Figure:
    """Time histories like the seed paper's Fig. 8-10: steer torque [N m] and angle [deg],
    roll angle [deg] and rate [deg/s], rider lateral motion [m] and knee (hip) motion [deg];
    then the forward speed and its reference [m/s] when the reference changes (braking,
    accelerating), each wheel's contact forces (normal, longitudinal, lateral) [N] and, on a
    road profile, the road's height under each wheel [m].

    ``run`` is a :class:`motorider_pin.simulation.result.Run`; panels for coordinates the model
    lacks are left out. ``path``: written atomically, format from the suffix; ``ax``: a sequence
    of at least as many axes as panels (a new figure by default, two panels a row). Returns the
    figure.
    """
    panels = _run_panels(run)
    t = run.t
    nrow = (len(panels) + 1) // 2
    fig, axes = _axes(ax, len(panels), figsize=(12, 2.8 * nrow), grid=(nrow, 2))
    for panel, (ylabel, series) in zip(axes, panels, strict=False):
        for label, y in series:
            if y is not None and len(y):
                panel.plot(t[: len(y)], y, label=label)
        panel.set(xlabel="time [s]", ylabel=ylabel)
        panel.grid(True, alpha=0.3)
        if len([s for s in series if s[1] is not None]) > 1:
            panel.legend(fontsize="small")
    for extra in axes[len(panels) :] if ax is None else ():
        extra.set_visible(False)
    fig.suptitle(title + ("" if run.completed else f"  [{run.status}]"))
    return _save(fig, path, 110)


# ---------------------------------------------------------------------------- mode shapes
#: Coordinates whose normalised amplitude is below this are drawn thin, grey and unnamed.
MINOR_AMPLITUDE = 0.05


@dataclass(frozen=True)
class ModeShape:
    """One mode's shape at one speed, as the complex amplitude of each coordinate.

    Attributes
    ----------
    label : str
        Mode label (``weave``, ``wobble``, ...).
    speed : float
        Forward speed of the eigen-decomposition [m/s] (the sweep's speed nearest the request).
    eigenvalue : complex
        The mode's eigenvalue [1/s]; of a complex pair, the member with positive imaginary part.
    coordinates : tuple of str
        Coordinate names (the sweep's states that have a ``<name>_rate`` state).
    amplitudes : numpy.ndarray, shape (n_coordinates,), complex
        Position part of the eigenvector, divided by its entry of largest modulus: that entry
        is 1 (modulus 1, phase 0) and every modulus is at most 1. Angles [rad] and
        translations [m] share the scale.
    """

    label: str
    speed: float
    eigenvalue: complex
    coordinates: tuple[str, ...]
    amplitudes: np.ndarray


def _coordinate_rows(sweep: EigenSweep) -> list[int]:
    """Rows of the eigenvectors holding coordinates: states with a ``<name>_rate`` state."""
    states = list(sweep.states)
    return [i for i, s in enumerate(states) if f"{s}_rate" in states]


def _check_labels(sweep: EigenSweep, labels: Sequence[str], what: str = "") -> None:
    unknown = [lab for lab in labels if lab not in sweep.labels]
    if unknown:
        known = ", ".join(dict.fromkeys(sweep.labels))
        raise ValueError(
            f"no mode labelled {', '.join(repr(u) for u in unknown)}{what} (labels: {known})"
        )


def _default_labels(sweep: EigenSweep) -> list[str]:
    """Distinct labels, first seen first, without rider modes and numbered repeats."""
    distinct = list(dict.fromkeys(sweep.labels))
    named = [
        lab for lab in distinct if not lab.startswith("rider") and not re.search(r" \d+$", lab)
    ]
    return named or distinct


def mode_shapes(
    sweep: EigenSweep, speed: float, labels: Sequence[str] | None = None
) -> dict[str, ModeShape]:
    """The shapes of labelled modes at the sweep's speed nearest ``speed``.

    Parameters
    ----------
    sweep : EigenSweep
        A tracked, labelled sweep (:func:`motorider_pin.eigen_sweep`).
    speed : float
        Requested forward speed [m/s]; the nearest speed of the sweep is used.
    labels : sequence of str, optional
        Mode labels; by default every distinct label except rider modes and numbered
        repeats (``weave 2``).

    Returns
    -------
    dict of str to ModeShape
        In the order of ``labels``. Of the columns sharing a label (a complex pair), the one
        :meth:`EigenSweep.column` picks at that speed (positive imaginary part, else the
        least stable).

    Raises
    ------
    ValueError
        If ``speed`` is not finite, a label is not in the sweep, or the sweep has no
        coordinate states.
    """
    if not np.isfinite(speed):
        raise ValueError(f"speed must be finite, got {speed!r}")
    labels = list(_default_labels(sweep) if labels is None else labels)
    if not labels:
        raise ValueError("no mode labels given")
    _check_labels(sweep, labels)
    rows = _coordinate_rows(sweep)
    if not rows:
        raise ValueError(f"the sweep has no coordinate states (states: {', '.join(sweep.states)})")
    k = int(np.argmin(np.abs(sweep.speeds - speed)))
    coords = tuple(sweep.states[i] for i in rows)
    out = {}
    for label in labels:
        j = sweep.column(label, float(sweep.speeds[k]))
        amp = sweep.eigenvectors[k, rows, j]
        pivot = amp[np.argmax(np.abs(amp))]
        amp = amp / pivot if abs(pivot) > 0 else amp
        out[label] = ModeShape(
            label, float(sweep.speeds[k]), complex(sweep.eigenvalues[k, j]), coords, amp
        )
    return out


def plot_mode_shapes(
    sweep: EigenSweep,
    speed: float,
    path: str | Path,
    labels: Sequence[str] | None = None,
    title: str = "",
) -> dict[str, ModeShape]:
    """Compass plots of mode shapes: each coordinate's complex amplitude as a phasor.

    One polar panel per mode at the sweep's speed nearest ``speed`` [m/s]: an arrow per
    coordinate, of length its modulus and at its phase relative to the largest coordinate
    (length 1, phase 0); coordinates below :data:`MINOR_AMPLITUDE` are drawn thin and grey.
    Rates, tyre forces and the lateral velocity and yaw rate of tyre models are not
    coordinates and are not drawn. The figure is written atomically; the format follows the
    suffix (``.png``, ``.svg``, ...).

    Parameters
    ----------
    sweep : EigenSweep
        A tracked, labelled sweep.
    speed : float
        Forward speed [m/s].
    path : str or Path
        Output file.
    labels : sequence of str, optional
        Modes to draw (default: see :func:`mode_shapes`).
    title : str
        Figure title.

    Returns
    -------
    dict of str to ModeShape
        The data drawn, by label.

    Raises
    ------
    ValueError
        If a label is not in the sweep or ``speed`` is not finite (nothing is written).
    """
    shapes = mode_shapes(sweep, speed, labels)
    fig, axes, legend_axes = _mode_shape_grid(shapes)
    coords = next(iter(shapes.values())).coordinates
    # Up to ten coordinates: one colour each, the same in every panel; more: by rank in a panel.
    fixed = {c: f"C{i}" for i, c in enumerate(coords)} if len(coords) <= 10 else None
    for ax, lax, shape in zip(axes, legend_axes, shapes.values(), strict=False):
        handles = _draw_phasors(ax, shape, fixed)
        _phasor_panel(ax, shape)
        lax.legend(handles=handles, loc="upper center", fontsize="x-small", ncol=2, frameon=False)
    for ax in axes[len(shapes) :]:
        ax.set_visible(False)
    v = next(iter(shapes.values())).speed
    fig.suptitle(
        (title + "\n" if title else "")
        + f"mode shapes at {v:g} m/s: coordinate amplitudes relative to the largest "
        "(angles [rad], translations [m])",
        fontsize="medium",
    )
    _save(fig, path, 120)
    return shapes


def _mode_shape_grid(shapes: Mapping[str, ModeShape]) -> tuple[Figure, list, list]:
    """``(figure, polar axes, legend axes)``: four compass panels a row, legend axes under each."""
    # The legends sit in bare axes of their own, so that the layout engine makes room for them.
    n = len(shapes)
    ncol = min(n, 4)
    nrow = (n + ncol - 1) // ncol
    rows = max(
        (len(s.amplitudes) - (np.abs(s.amplitudes) < MINOR_AMPLITUDE).sum())
        for s in shapes.values()
    )
    legend_height = 0.45 + 0.16 * ((min(rows, 16) + 2) // 2)  # [in]: two names a line
    fig = Figure(figsize=(4.2 * ncol, (4.3 + legend_height) * nrow), layout="constrained")
    grid = fig.add_gridspec(2 * nrow, ncol, height_ratios=[4.0, legend_height] * nrow)
    axes = np.array(
        [
            [fig.add_subplot(grid[2 * r, c], projection="polar") for c in range(ncol)]
            for r in range(nrow)
        ]
    )
    legend_axes = np.array(
        [[fig.add_subplot(grid[2 * r + 1, c]) for c in range(ncol)] for r in range(nrow)]
    )
    for lax in legend_axes.ravel():
        lax.set_axis_off()
    return fig, list(axes.ravel()), list(legend_axes.ravel())


def _draw_phasors(ax, shape: ModeShape, fixed: Mapping[str, str] | None) -> list[Line2D]:
    """Draw an arrow per coordinate (modulus, phase [rad]); return the legend handles."""
    ranked = matplotlib.colormaps["tab20"].colors
    handles = []
    order = np.argsort(-np.abs(shape.amplitudes), kind="stable")
    for rank, i in enumerate(order):
        a, name = shape.amplitudes[i], shape.coordinates[i]
        major = abs(a) >= MINOR_AMPLITUDE
        colour = ranked[rank % len(ranked)] if fixed is None else fixed[name]
        colour = colour if major else "0.7"
        ax.annotate(
            "",
            xy=(float(np.angle(a)), float(abs(a))),
            xytext=(0.0, 0.0),
            arrowprops={
                "arrowstyle": "-|>",
                "color": colour,
                "lw": 1.8 if major else 0.8,
                "shrinkA": 0,
                "shrinkB": 0,
            },
        )
        if major:
            handles.append(
                Line2D(
                    [],
                    [],
                    color=colour,
                    lw=1.8,
                    label=f"{name} {abs(a):.2f} ∠{round(np.degrees(np.angle(a))) + 0:+d}°",
                )
            )
    minor = len(order) - len(handles)
    if minor:
        handles.append(
            Line2D([], [], color="0.7", lw=0.8, label=f"{minor} below {MINOR_AMPLITUDE:g}")
        )
    return handles


def _phasor_panel(ax, shape: ModeShape) -> None:
    """Unlabelled rings up to 1.05, grid; title: eigenvalue [1/s] and damped frequency [Hz]."""
    ax.set_ylim(0.0, 1.05)
    ax.set_yticks([0.25, 0.5, 0.75, 1.0])
    ax.set_yticklabels([])
    ax.grid(True, alpha=0.3)
    lam = shape.eigenvalue
    freq = abs(lam.imag) / (2 * np.pi)
    head = f"{shape.label}: λ = {lam.real:.3g}" + (
        f" ± {abs(lam.imag):.3g}j 1/s, {freq:.3g} Hz" if freq > 0 else " 1/s"
    )
    ax.set_title(head, fontsize="medium", pad=12)


# ---------------------------------------------------------------------------- comparison
_LINESTYLES = ("-", "--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 1)))


def lateral_labels(
    sweep: EigenSweep, min_share: float = 0.25, max_rate: float = np.inf
) -> list[str]:
    """Distinct names of the modes with lateral content: those whose roll, steer,
    yaw/lateral and tyre groups hold at least ``min_share`` of the energy, averaged over the
    sweep (weave, wobble, capsize, castor, tyre relaxation and the rider modes that take
    part), in order of mean frequency; ``max_rate`` [1/s] keeps only modes whose mean
    ``|lambda|`` is below it (the slow ones)."""
    from motorider_pin.stability.modes import LATERAL_GROUPS

    if sweep.shares is None:
        return [lab for lab in dict.fromkeys(sweep.labels) if not lab.startswith("rider")]
    rows = [i for i, g in enumerate(sweep.groups) if g in LATERAL_GROUPS]
    share = sweep.shares[:, rows, :].sum(axis=1).mean(axis=0)
    freq = sweep.frequencies_hz.mean(axis=0)
    rate = np.abs(sweep.eigenvalues).mean(axis=0)
    out: dict[str, float] = {}
    for j, label in enumerate(sweep.labels):
        if share[j] >= min_share and rate[j] < max_rate and label not in out:
            out[label] = float(freq[j])
    return sorted(out, key=out.get)


def comparison_labels(sweeps: Mapping[str, EigenSweep]) -> list[str]:
    """The modes a fidelity comparison shows: weave, wobble, capsize and the slow lateral
    modes (:func:`lateral_labels`, >= 50 % lateral energy, mean ``|lambda|`` < 60 1/s) the
    riders take part in, each once, present in at least one sweep."""
    return list(
        dict.fromkeys(
            lab
            for sw in sweeps.values()
            for lab in ["weave", "wobble", "capsize", *lateral_labels(sw, 0.5, 60.0)]
            if lab in sw.labels
        )
    )


def plot_fidelity_comparison(
    sweeps: Mapping[str, EigenSweep],
    path: str | Path | None,
    labels: Sequence[str] = ("weave", "wobble", "capsize"),
    title: str = "",
    ax=None,
) -> dict[str, dict[str, np.ndarray]]:
    """Real part [1/s] and frequency [Hz] against speed [m/s] of named modes, several models.

    Colour follows the mode (as in :func:`plot_eigen_sweep`), line style the model; the
    zero line and each model's stability crossings of those modes are marked (triangle up:
    becomes unstable, down: becomes stable). A mode a model
    does not have is left out for that model and named in the legend. The figure is written
    atomically; the format follows the suffix (``.png``, ``.svg``, ...).

    Parameters
    ----------
    sweeps : mapping of str to EigenSweep
        Model name (e.g. the rider fidelity) to its sweep; at most six.
    path : str or Path or None
        Output file (None: not written).
    labels : sequence of str
        Mode labels, matched exactly (``weave`` is not ``weave 2``).
    title : str
        Figure title.
    ax : sequence of two matplotlib Axes, optional
        Where to draw (real part, frequency); a new figure by default. ``path`` may then be
        None; the figure is ``ax[0].figure``.

    Returns
    -------
    dict of str to dict of str to numpy.ndarray
        ``data[model][label]``: the eigenvalues drawn [1/s], shape (n_speeds, k), the
        columns carrying that label (both members of a complex pair).

    Raises
    ------
    ValueError
        If there is no sweep or more than six, no labels, or a label is in none of the
        sweeps (nothing is written).
    """
    labels = _comparison_labels_checked(sweeps, labels)
    colours = {lab: c for lab, (c, _) in branch_styles(labels).items()}
    fig, axes = _axes(ax, 2, figsize=(13, 4.8))
    data: dict[str, dict[str, np.ndarray]] = {}
    missing: list[str] = []
    for (model, sweep), ls in zip(sweeps.items(), _LINESTYLES, strict=False):
        data[model] = {}
        for label in labels:
            cols = [j for j, lab in enumerate(sweep.labels) if lab == label]
            if not cols:
                missing.append(f"{label} ({model})")
                continue
            data[model][label] = sweep.eigenvalues[:, cols]
            _draw_branches(axes, sweep, label, data[model][label], colours[label], ls)
    _comparison_legends(fig, sweeps, labels, colours, missing)
    _comparison_axes(axes, data)
    if title:
        fig.suptitle(title)
    _save(fig, path, 120)
    return data


def _comparison_labels_checked(
    sweeps: Mapping[str, EigenSweep], labels: Sequence[str]
) -> list[str]:
    """The labels as a list; ValueError unless 1-6 sweeps, some labels, each in some sweep."""
    if not sweeps:
        raise ValueError("no sweeps to compare")
    if len(sweeps) > len(_LINESTYLES):
        raise ValueError(f"at most {len(_LINESTYLES)} models in one comparison, got {len(sweeps)}")
    labels = list(labels)
    if not labels:
        raise ValueError("no mode labels given")
    nowhere = [lab for lab in labels if not any(lab in s.labels for s in sweeps.values())]
    if nowhere:
        known = ", ".join(dict.fromkeys(lab for s in sweeps.values() for lab in s.labels))
        raise ValueError(
            f"no mode labelled {', '.join(repr(u) for u in nowhere)} in any of "
            f"{', '.join(sweeps)} (labels: {known})"
        )
    return labels


def _draw_branches(axes, sweep: EigenSweep, label: str, lam: np.ndarray, colour, ls) -> None:
    """Draw a mode's real part [1/s], frequency [Hz] and crossings against speed [m/s]."""
    for c in range(lam.shape[1]):
        axes[0].plot(sweep.speeds, lam[:, c].real, ls=ls, lw=1.6, color=colour)
        axes[1].plot(
            sweep.speeds, np.abs(lam[:, c].imag) / (2 * np.pi), ls=ls, lw=1.6, color=colour
        )
    for crossing in sweep.stability_crossings:
        if crossing["mode"] == label:
            axes[0].plot(
                crossing["speed"],
                0.0,
                marker="^" if crossing["to"] == "unstable" else "v",
                color=colour,
                ms=7,
                mec="k",
                mew=0.5,
                zorder=5,
            )


def _comparison_legends(
    fig: Figure,
    sweeps: Mapping[str, EigenSweep],
    labels: Sequence[str],
    colours: Mapping[str, str],
    missing: Sequence[str],
) -> None:
    """Legends of the modes (colour) and models (line style); the absent modes named below."""
    mode_handles = [Line2D([], [], color=colours[lab], lw=2, label=lab) for lab in labels]
    model_handles = [
        Line2D([], [], color="0.3", ls=ls, lw=1.6, label=model)
        for model, ls in zip(sweeps, _LINESTYLES, strict=False)
    ]
    # Legends beside the panels (matplotlib >= 3.7 "outside"), clear of the curves.
    fig.legend(
        handles=mode_handles,
        loc="outside right upper",
        fontsize="small" if len(mode_handles) <= 10 else "x-small",
        ncol=1 + (len(mode_handles) - 1) // 16,
        title="mode",
    )
    fig.legend(handles=model_handles, loc="outside right lower", fontsize="small", title="model")
    if missing:
        # Below the panels, a few per line, so that long lists stay readable.
        lines = [", ".join(missing[k : k + 4]) for k in range(0, len(missing), 4)]
        fig.supxlabel("absent: " + "\n".join(lines), fontsize="x-small", color="0.4")


def _comparison_axes(axes, data: Mapping[str, Mapping[str, np.ndarray]]) -> None:
    """Limits (real parts above -60 1/s), zero line, labels [1/s, Hz, m/s] and grids."""
    # Real parts: scaled to the slow modes (as in plot_eigen_sweep); the crossings matter.
    drawn = [lam for model in data.values() for lam in model.values()]
    if drawn:
        real = np.concatenate([lam.real.ravel() for lam in drawn])
        lo, hi = max(float(real.min()), -60.0), max(float(real.max()), 1.0)
        margin = 0.05 * (hi - lo)
        axes[0].set_ylim(min(lo, -1.0) - margin, hi + margin)
    axes[0].axhline(0.0, color="k", lw=0.8)
    axes[0].set(xlabel="speed [m/s]", ylabel="real part [1/s]", title="real part")
    axes[1].set(xlabel="speed [m/s]", ylabel="frequency [Hz]", title="damped frequency")
    for ax in axes:
        ax.grid(True, alpha=0.3)
