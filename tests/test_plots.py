"""Figures: mode-shape phasors and the comparison of named modes across models.

Fast: the benchmark bicycle on a 21-speed sweep. The mode-shape data are checked against an
independent eigen-decomposition of the linearised model, not only against the sweep.
"""

from __future__ import annotations

import dataclasses
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import motorider_pin as mr
from motorider_pin.viz.plots import (
    MINOR_AMPLITUDE,
    ModeShape,
    mode_shapes,
    plot_fidelity_comparison,
    plot_mode_shapes,
)


@pytest.fixture(scope="module")
def sweep(benchmark_reduced):
    return mr.eigen_sweep(benchmark_reduced, np.linspace(0.0, 10.0, 21))


@pytest.fixture(scope="module")
def weave_at_5(reference_data) -> complex:
    """The published benchmark weave eigenvalue at 5 m/s [1/s] (Meijaard et al. 2007)."""
    data = json.loads((reference_data / "meijaard2007_benchmark.json").read_text())
    row = next(r for r in data["eigenvalues"] if r["v"] == 5)
    return complex(*row["weave"][0])


@pytest.fixture(scope="module")
def trail_sweep():
    rd = mr.ReducedDynamics(mr.build_vehicle("benchmark", overrides={"c": 0.1}))
    return mr.eigen_sweep(rd, np.linspace(0.0, 10.0, 21))


def is_png(path) -> bool:
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def is_svg(path) -> bool:
    root = ET.parse(path).getroot()  # raises on invalid XML
    return root.tag.rpartition("}")[2] == "svg"


# ---------------------------------------------------------------------------- mode shapes
def test_mode_shapes_written_as_png_and_svg(tmp_path, sweep):
    png, svg = tmp_path / "shapes.png", tmp_path / "shapes.svg"
    shapes = plot_mode_shapes(sweep, 5.0, png, title="benchmark")
    again = plot_mode_shapes(sweep, 5.0, svg, labels=["weave"])
    assert is_png(png) and png.stat().st_size > 10_000
    assert is_svg(svg)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shapes.png", "shapes.svg"]  # no temp
    # Default labels: the vehicle's modes, in the sweep's order; all of them ModeShape.
    assert list(shapes) == list(dict.fromkeys(sweep.labels)) == ["castor", "capsize", "weave"]
    assert all(isinstance(s, ModeShape) for s in shapes.values())
    np.testing.assert_array_equal(again["weave"].amplitudes, shapes["weave"].amplitudes)


def test_mode_shape_phasors_normalised(tmp_path, sweep, weave_at_5):
    shapes = plot_mode_shapes(sweep, 4.8, tmp_path / "s.png")  # nearest sweep speed: 5.0
    for shape in shapes.values():
        assert shape.speed == 5.0
        assert shape.coordinates == ("roll", "steer")  # rates are not coordinates
        mod = np.abs(shape.amplitudes)
        k = int(np.argmax(mod))
        assert shape.amplitudes[k] == pytest.approx(1.0, abs=1e-14)  # modulus 1, phase 0
        assert mod.max() == pytest.approx(1.0, abs=1e-14) and np.all(mod <= 1.0 + 1e-14)
    weave = shapes["weave"]
    assert weave.eigenvalue == pytest.approx(weave_at_5, abs=1e-9)
    assert weave.eigenvalue.imag > 0  # of the pair, the member with positive frequency
    # Bicycle weave: roll and steer both take part.
    assert np.abs(weave.amplitudes).min() > MINOR_AMPLITUDE


def test_mode_shapes_match_an_independent_eigenvector(sweep, benchmark_reduced):
    """Phasors = position part of the linear model's eigenvector, scaled by its largest entry."""
    lm = benchmark_reduced.linearise(5.0)
    lam, vec = np.linalg.eig(lm.A)
    coords = [i for i, s in enumerate(lm.states) if f"{s}_rate" in lm.states]
    for shape in mode_shapes(sweep, 5.0).values():
        j = int(np.argmin(np.abs(lam - shape.eigenvalue)))
        assert lam[j] == pytest.approx(shape.eigenvalue, abs=1e-9)
        ref = vec[coords, j]
        ref = ref / ref[np.argmax(np.abs(ref))]
        np.testing.assert_allclose(shape.amplitudes, ref, atol=1e-8)


@pytest.mark.parametrize(
    ("labels", "speed", "pattern"),
    [
        (["wobble"], 5.0, r"no mode labelled 'wobble' \(labels: castor, capsize, weave\)"),
        (["weave", "bounce", "hop"], 5.0, "no mode labelled 'bounce', 'hop'"),
        ([], 5.0, "no mode labels"),
        (["weave"], float("nan"), "speed must be finite"),
    ],
)
def test_mode_shapes_bad_input(tmp_path, sweep, labels, speed, pattern):
    out = tmp_path / "bad.png"
    with pytest.raises(ValueError, match=pattern):
        plot_mode_shapes(sweep, speed, out, labels=labels)
    assert not out.exists() and not list(tmp_path.iterdir())


# ---------------------------------------------------------------------------- comparison
def test_fidelity_comparison_written(tmp_path, sweep, trail_sweep):
    sweeps = {"c = 0.08 m": sweep, "c = 0.1 m": trail_sweep}
    png, svg = tmp_path / "cmp.png", tmp_path / "cmp.svg"
    data = plot_fidelity_comparison(sweeps, png, labels=("weave", "capsize"), title="trail")
    plot_fidelity_comparison(sweeps, svg, labels=("weave", "capsize"))
    assert is_png(png) and is_svg(svg)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cmp.png", "cmp.svg"]
    # The data drawn: every column with that label (both members of the weave pair).
    for model, sw in sweeps.items():
        assert set(data[model]) == {"weave", "capsize"}
        cols = [j for j, lab in enumerate(sw.labels) if lab == "weave"]
        assert data[model]["weave"].shape == (21, 2)
        np.testing.assert_array_equal(data[model]["weave"], sw.eigenvalues[:, cols])


def test_fidelity_comparison_mode_absent_from_one_model(tmp_path, sweep):
    """A mode one model lacks is left out for that model; the others still get it."""
    renamed = dataclasses.replace(
        sweep, labels=tuple("wobble" if lab == "castor" else lab for lab in sweep.labels)
    )
    data = plot_fidelity_comparison(
        {"a": sweep, "b": renamed}, tmp_path / "c.png", labels=("weave", "wobble", "capsize")
    )
    assert set(data["a"]) == {"weave", "capsize"}
    assert set(data["b"]) == {"weave", "wobble", "capsize"}


@pytest.mark.parametrize(
    ("n_models", "labels", "pattern"),
    [
        (2, ("weave", "wobble"), r"no mode labelled 'wobble' in any of m0, m1 \(labels: castor"),
        (0, ("weave",), "no sweeps"),
        (7, ("weave",), "at most 6 models"),
        (1, (), "no mode labels"),
    ],
)
def test_fidelity_comparison_bad_input(tmp_path, sweep, n_models, labels, pattern):
    out = tmp_path / "bad.svg"
    with pytest.raises(ValueError, match=pattern):
        plot_fidelity_comparison({f"m{k}": sweep for k in range(n_models)}, out, labels=labels)
    assert not list(tmp_path.iterdir())


def test_sweep_plots_itself(tmp_path, sweep):
    import matplotlib.pyplot as plt

    fig = sweep.plot(path=tmp_path / "s.png", title="benchmark")
    assert (tmp_path / "s.png").stat().st_size > 10_000
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"weave", "capsize", "castor"} <= set(names)
    # Into given axes: the real part's lines are the sweep's branches.
    _, axes = plt.subplots(1, 3)
    sweep.plot(ax=axes)
    re_lines = axes[0].get_lines()
    drawn = {tuple(np.round(line.get_ydata(), 12)) for line in re_lines}
    for j in range(sweep.eigenvalues.shape[1]):
        assert tuple(np.round(sweep.eigenvalues[:, j].real, 12)) in drawn
    plt.close("all")


def test_legend_groups_the_riders_modes_only_when_there_are_many():
    from motorider_pin.viz.plots import MAX_LEGEND_NAMES, legend_groups

    few = ["weave", "capsize", "rider legs", "rider legs 2"]
    assert legend_groups(few) == {n: n for n in few}
    many = ["weave", "weave 2", "capsize", "wobble", "rider head/castor 2",
            "rider lower body/weave", "rider legs",
            *(f"rider legs {k}" for k in range(2, MAX_LEGEND_NAMES))]
    groups = legend_groups(many)
    assert groups["weave 2"] == "weave 2" and groups["wobble"] == "wobble"
    assert groups["rider head/castor 2"] == "rider head"
    assert groups["rider lower body/weave"] == "rider lower body"
    assert {groups[f"rider legs {k}"] for k in range(2, MAX_LEGEND_NAMES)} == {"rider legs"}


def test_biomechanical_sweep_legend_is_short(tmp_path):
    bio = mr.eigen_sweep(mr.ReducedDynamics(mr.build_vehicle("seed-motorcycle",
                                                            rider="biomechanical")),
                         np.linspace(1.0, 80.0, 5))
    assert len(set(bio.labels)) > 30
    fig = bio.plot()
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert len(names) <= 20 and "weave" in names
    assert any(n.startswith("rider legs (") for n in names)
    import matplotlib.pyplot as plt

    plt.close("all")


def test_run_plots_itself(tmp_path):
    veh = mr.build_vehicle("seed-motorcycle", rider="rigid")
    run = mr.simulate(mr.ReducedDynamics(veh), mr.MANEUVERS["passive"](), 20.0, 0.2, jit="off")
    fig = run.plot(path=tmp_path / "run.png", title="passive")
    assert (tmp_path / "run.png").stat().st_size > 10_000
    roll = next(a for a in fig.axes if a.get_ylabel() == "roll angle [deg]")
    np.testing.assert_allclose(roll.get_lines()[0].get_ydata(),
                               np.degrees(run.q[:, list(run.q_names).index("roll")]))
    import matplotlib.pyplot as plt

    plt.close("all")


def test_run_plot_steer_torque_is_the_torque_at_the_handlebar():
    """With hands on the grips the steer-torque panel's first line is the handlebar torque
    (through the grips' reactions), the muscles' steer-equivalent torque a second, labelled
    line; without grips (same signals) only the delivered torque is drawn."""
    import types

    import matplotlib.pyplot as plt

    from motorider_pin.viz.plots import plot_run

    t = np.linspace(0.0, 1.0, 11)
    names = ("x", "y", "z", "yaw", "roll", "pitch", "rear_wheel", "steer", "front_wheel")
    q = np.zeros((t.size, len(names)))

    def run(bar):
        sig = {"steer_delivered": 3.0 * t, "steer_demand": 4.0 * t, "handlebar_torque": bar}
        return types.SimpleNamespace(q_names=names, t=t, q=q, v=q, signals=sig, road="",
                                     completed=True, status="completed")

    fig = plot_run(run(1.5 * t))
    panel = next(a for a in fig.axes if a.get_ylabel() == "steer torque [N m]")
    lines = {ln.get_label(): ln.get_ydata() for ln in panel.get_lines()}
    np.testing.assert_array_equal(lines["at the handlebar"], 1.5 * t)
    np.testing.assert_array_equal(lines["muscle steer-equivalent"], 3.0 * t)
    fig = plot_run(run(3.0 * t))  # no grips: the handlebar torque is the delivered torque
    panel = next(a for a in fig.axes if a.get_ylabel() == "steer torque [N m]")
    assert [ln.get_label() for ln in panel.get_lines()] == ["delivered", "demand"]
    plt.close("all")
