"""The .tir reader and the MF 5.2 / 6.1 Magic Formula: a public file loads; malformed files
are refused naming file, line and key; the equations obey the invariants of the MF."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from conftest import DATA, FD_ATOL, FD_RTOL, central_difference

from motorider_pin.cli.main import main
from motorider_pin.dynamics.reduced import ReducedDynamics
from motorider_pin.errors import UsageError
from motorider_pin.model.vehicle import build_vehicle
from motorider_pin.params import ParameterError, load_parameter_set, vehicle_parameters
from motorider_pin.tyres.magic_formula import MagicFormula, load_magic_formula
from motorider_pin.tyres.tir import TirError, read_tir

PUBLIC = DATA / "MagicFormula61_Parameters.tir"
TEXT = PUBLIC.read_text(encoding="utf-8")


def variant(tmp_path, *edits: tuple[str, str], name: str = "t.tir", text: str = TEXT):
    """A copy of the public file with ``KEY = value`` lines replaced (value None: line
    removed; key new: appended to its section header line)."""
    lines = text.splitlines()
    for key, value in edits:
        pat = re.compile(rf"^{key}\s*=")
        idx = [i for i, ln in enumerate(lines) if pat.match(ln)]
        if value is None:
            lines = [ln for i, ln in enumerate(lines) if i not in idx]
        elif idx:
            lines[idx[0]] = f"{key} = {value}"
        else:
            head = lines.index("[LATERAL_COEFFICIENTS]")
            lines.insert(head + 1, f"{key} = {value}")
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


# Shifts and asymmetric terms set to zero: the pure MF is then odd in (alpha, gamma).
SYMMETRIC = tuple(
    (k, "0")
    for k in (
        "PHY1",
        "PHY2",
        "PVY1",
        "PVY2",
        "PEY3",
        "QHZ1",
        "QHZ2",
        "QDZ6",
        "QDZ7",
        "QEZ4",
        "PHX1",
        "PHX2",
        "PVX1",
        "PVX2",
        "QSX1",
        "QSX3",
        "QSX4",
        "QSX13",
        "RHY1",
        "RHY2",
        "RHX1",
        "RVY1",
        "RVY2",
        "RBY3",
        "QBZ4",
        "QDZ3",
    )
)


@pytest.fixture(scope="module")
def mf61():
    return load_magic_formula(PUBLIC)


# ---------------------------------------------------------------------------------- reader
def test_public_file_loads_in_si(mf61):
    t = mf61.tir
    assert t.version == "6.1"
    assert t.params["FNOMIN"] == 6752.0 and t.params["UNLOADED_RADIUS"] == 0.3943
    assert t.params["NOMPRES"] == 260000.0 and t.units["LENGTH"] == "meter"
    assert t.params["PKY1"] == -28.3155 and t.params["QDZ8"] == -0.34545
    assert t.strings["TYRESIDE"] == "RIGHT"
    assert t.params["MASS"] == 17.451  # [INERTIA] MASS, not the [UNITS] entry
    assert t.sections["LATERAL_COEFFICIENTS"][1][0] == "PCY1"
    assert (
        t.lines["PCY1"]
        == TEXT.splitlines().index(next(ln for ln in TEXT.splitlines() if ln.startswith("PCY1")))
        + 1
    )


def test_units_convert_dimensional_entries_to_si(tmp_path):
    text = TEXT.replace("LENGTH                   =    'meter'", "LENGTH = 'mm'").replace(
        "FORCE                    =    'newton'", "FORCE = 'kN'"
    )
    path = variant(
        tmp_path,
        ("UNLOADED_RADIUS", "394.3"),
        ("FNOMIN", "6.752"),
        ("VERTICAL_STIFFNESS", "0.3149312969"),
        text=text,
    )
    t = read_tir(path)
    assert t.params["UNLOADED_RADIUS"] == pytest.approx(0.3943, rel=1e-15)
    assert t.params["FNOMIN"] == pytest.approx(6752.0, rel=1e-15)
    assert t.params["VERTICAL_STIFFNESS"] == pytest.approx(314931.2969, rel=1e-15)  # kN/mm
    # pressure follows force / length^2 (kN/mm^2 = 1e9 Pa) without a PRESSURE unit
    assert t.params["NOMPRES"] == pytest.approx(260000.0 * 1e9, rel=1e-15)
    assert t.params["PKY1"] == -28.3155  # dimensionless coefficients are kept


def _lineno(text: str, start: str) -> int:
    return next(i for i, ln in enumerate(text.splitlines(), 1) if ln.startswith(start))


@pytest.mark.parametrize(
    ("edit", "key", "what"),
    [
        (("PDY1", "1.0x"), "PDY1", "not a number"),
        (("PDY2", "'abc'"), None, None),  # a string where a number is needed: see below
        (("FITTYP", "62"), "FITTYP", "unknown Magic Formula version"),
        (("FITTYP", None), "FITTYP", "missing"),
        (("PKY1", None), "PKY1", "missing"),
        (("PKY1", "28.3"), "PKY1", "convention"),
        (("FNOMIN", "-1"), "FNOMIN", "must be positive"),
    ],
)
def test_malformed_file_one_line_error_names_file_line_key(tmp_path, edit, key, what):
    path = variant(tmp_path, edit)
    if key is None:  # PDY2 = 'abc' reads, and the model refuses it
        assert read_tir(path).strings["PDY2"] == "abc"
        return
    with pytest.raises(TirError) as err:
        load_magic_formula(path)
    msg = str(err.value)
    assert "\n" not in msg and isinstance(err.value, UsageError)
    assert msg.startswith(f"{path}:") and key in msg and what in msg
    line = int(msg.split(":")[1])
    text = path.read_text()
    if edit[1] is None:  # a missing key: the header of its section, or the file's end
        lines = text.splitlines()
        assert lines[line - 1].startswith("[") or line == len(lines)
    else:
        assert text.splitlines()[line - 1].startswith(f"{key} =")


@pytest.mark.parametrize(
    ("append", "pattern"),
    [
        ("PCY1 = 1.5", r":(\d+): key PCY1 is given twice \(first on line \d+\)"),
        ("this is not an entry", r":(\d+): \[LATERAL_COEFFICIENTS\] 'this is not an entry'"),
        ("PXX9 = 1 2", r":(\d+): key PXX9: value '1 2' is not a number"),
    ],
)
def test_bad_lines(tmp_path, append, pattern):
    text = TEXT.replace("[LATERAL_COEFFICIENTS]", "[LATERAL_COEFFICIENTS]\n" + append)
    path = tmp_path / "bad.tir"
    path.write_text(text)
    with pytest.raises(TirError, match=pattern) as err:
        read_tir(path)
    line = int(re.search(pattern, str(err.value)).group(1))
    assert text.splitlines()[line - 1].split()[0] == append.split()[0]


def test_unknown_unit_and_entry_before_section(tmp_path):
    path = tmp_path / "u.tir"
    path.write_text(TEXT.replace("'newton'", "'poundal'"))
    n = _lineno(TEXT, "FORCE ")
    with pytest.raises(TirError, match=rf"u.tir:{n}: key FORCE: unknown unit 'poundal'"):
        read_tir(path)
    path.write_text("FITTYP = 61\n" + TEXT)
    with pytest.raises(TirError, match=r"u.tir:1: 'FITTYP = 61' comes before any \[SECTION\]"):
        read_tir(path)


def test_missing_coefficient_for_chosen_evaluation(tmp_path):
    mf = load_magic_formula(variant(tmp_path, ("PCX1", None)))
    mf.lateral_force(0.1, 0.0, 4000.0)  # Fy does not need PCX1
    head = _lineno(TEXT, "[LONGITUDINAL_COEFFICIENTS]")
    with pytest.raises(
        TirError,
        match=rf"t.tir:{head}: key PCX1 is missing from "
        r"\[LONGITUDINAL_COEFFICIENTS\], needed for the longitudinal force",
    ):
        mf.longitudinal_force(0.1, 0.0, 4000.0)
    mf = load_magic_formula(variant(tmp_path, ("LATERAL_STIFFNESS", None)))
    with pytest.raises(TirError, match=r"key PTY1 is missing .*a positive LATERAL_STIFFNESS"):
        mf.relaxation_length(4000.0)
    # an MF 6.1 file without carcass stiffness but with MF-Swift's PTY1, PTY2 uses those
    mf = load_magic_formula(
        variant(tmp_path, ("LATERAL_STIFFNESS", None), ("PTY1", "2.0"), ("PTY2", "1.5"))
    )
    assert float(mf.relaxation_length(3000.0)) > 0.0
    mf = load_magic_formula(variant(tmp_path, ("FITTYP", "52"), ("PTY1", "0"), ("PTY2", "1")))
    with pytest.raises(TirError, match=r"t.tir:\d+: key PTY1 is 0: the relaxation length is"):
        mf.relaxation_length(3000.0)


# ---------------------------------------------------------------------------------- equations
def _kya_61(t, Fz):
    """Cornering stiffness by the MF 6.1 formula at zero camber and nominal pressure."""
    p, Fz0 = t.params, t.params["FNOMIN"]
    return -p["PKY1"] * Fz0 * math.sin(p["PKY4"] * math.atan(Fz / (p["PKY2"] * Fz0)))


@pytest.mark.parametrize("Fz", [1500.0, 4000.0, 6752.0, 9000.0])
def test_slope_at_zero_is_the_cornering_stiffness_formula(tmp_path, Fz):
    mf = load_magic_formula(variant(tmp_path, *SYMMETRIC))
    a = ca.SX.sym("a")
    slope = float(ca.Function("d", [a], [ca.jacobian(mf.lateral_force(a, 0.0, Fz), a)])(0.0))
    assert slope == pytest.approx(_kya_61(mf.tir, Fz), rel=1e-9)
    assert float(mf.cornering_stiffness(Fz)) == pytest.approx(_kya_61(mf.tir, Fz), rel=1e-12)


def test_mf52_slope_formula(tmp_path):
    mf = load_magic_formula(variant(tmp_path, ("FITTYP", "52"), *SYMMETRIC))
    assert mf.version == "5.2"
    t, Fz, a = mf.tir.params, 3000.0, ca.SX.sym("a")
    kya = -t["PKY1"] * t["FNOMIN"] * math.sin(2 * math.atan(Fz / (t["PKY2"] * t["FNOMIN"])))
    slope = float(ca.Function("d", [a], [ca.jacobian(mf.lateral_force(a, 0.0, Fz), a)])(0.0))
    assert slope == pytest.approx(kya, rel=1e-9)


@pytest.mark.parametrize("Fz", [2000.0, 6752.0])
def test_peak_is_mu_times_load(tmp_path, Fz):
    mf = load_magic_formula(variant(tmp_path, *SYMMETRIC))
    t = mf.tir.params
    dfz = (Fz - t["FNOMIN"]) / t["FNOMIN"]
    mu = t["PDY1"] + t["PDY2"] * dfz
    alpha = np.linspace(0.0, 0.6, 600_001)
    Fy = mf.lateral_force(alpha, 0.0, Fz)
    assert Fy.max() == pytest.approx(mu * Fz, rel=1e-9)  # Cy > 1: the peak is reached


def test_odd_symmetry_without_shifts(tmp_path):
    mf = load_magic_formula(variant(tmp_path, *SYMMETRIC))
    a = np.linspace(-0.5, 0.5, 41)[:, None]
    g = np.array([-1.0, -0.3, 0.0, 0.4, 1.05])[None, :]  # up to 60 deg of camber
    for kappa in (0.0, np.full((41, 5), 0.07)):
        p, m = mf.evaluate(a, g, 3500.0, kappa), mf.evaluate(-a, -g, 3500.0, kappa)
        for key in ("Fy", "Mz", "Mx"):
            np.testing.assert_allclose(p[key], -m[key], rtol=1e-12, atol=1e-9)


def test_signs_in_our_convention(mf61):
    """Side slip and camber push the tyre to its left (positive Fy); the trail aligns."""
    o = mf61.evaluate(0.02, 0.0, 4000.0)
    assert o["Fy"] > 0.0 and o["Mz"] < 0.0 and o["trail"] > 0.0
    assert mf61.evaluate(0.0, 0.2, 4000.0)["Fy"] > mf61.evaluate(0.0, 0.0, 4000.0)["Fy"]
    assert mf61.camber_stiffness(4000.0) > 0.0 and mf61.cornering_stiffness(4000.0) > 0.0
    # braking (kappa < 0) gives a rearward force
    assert (
        mf61.longitudinal_force(-0.05, 0.0, 4000.0)
        < 0.0
        < mf61.longitudinal_force(0.05, 0.0, 4000.0)
    )


def test_combined_slip_weights_are_one_without_the_other_slip(mf61):
    a, g = np.linspace(-0.3, 0.3, 13), 0.1
    zero = np.zeros_like(a)  # an array: the combined-slip path, not the pure shortcut
    comb, pure = mf61.evaluate(a, g, 4000.0, zero), mf61.evaluate(a, g, 4000.0)
    np.testing.assert_allclose(comb["Gyk"], 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(comb["Fy"], pure["Fy"], rtol=1e-14, atol=1e-10)
    np.testing.assert_allclose(comb["Mz"], pure["Mz"], rtol=1e-12, atol=1e-10)
    k = np.linspace(-0.3, 0.3, 13)
    o = mf61.evaluate(np.zeros_like(k), 0.0, 4000.0, k)
    np.testing.assert_allclose(o["Gxa"], 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(o["Fx"], o["Fx0"], rtol=1e-15)
    # with both slips the weights reduce the forces
    o = mf61.evaluate(0.1, 0.0, 4000.0, -0.1)
    assert 0.0 < o["Gyk"] < 1.0 and 0.0 < o["Gxa"] < 1.0


def _scaled(mf, fn):
    """fn of x = (alpha, gamma, Fz/Fz0 - 1, kappa), outputs / Fz0: order-one values."""
    F0 = mf.nominal_load

    def f(x, lib=np):
        o = mf.evaluate(x[0], x[1], F0 * (1 + x[2]), x[3])
        return [o[k] / F0 for k in fn]

    return f


@pytest.mark.parametrize(
    "x0", [[0.03, 0.2, -0.2, 0.04], [-0.1, -0.9, 0.3, -0.08], [0.2, 1.0, 0.1, 0.15]]
)
def test_casadi_derivatives_match_finite_differences(mf61, x0):
    keys = ("Fx", "Fy", "Mz", "Mx")
    f = _scaled(mf61, keys)
    x = ca.SX.sym("x", 4)
    F = ca.Function("f", [x], [ca.vertcat(*f([x[0], x[1], x[2], x[3]]))])
    J = ca.Function("J", [x], [ca.jacobian(F(x), x)])
    x0 = np.array(x0)
    exact = np.array(J(x0))
    fd = central_difference(lambda v: np.array(f(v)), x0)
    np.testing.assert_allclose(exact, fd, rtol=FD_RTOL, atol=FD_ATOL)
    np.testing.assert_allclose(F(x0).full().ravel(), np.array(f(x0)), rtol=1e-13, atol=1e-15)


def test_casadi_and_numpy_agree_on_a_grid_to_large_camber(mf61):
    a, g, k, fz = (ca.SX.sym(n) for n in ("a", "g", "k", "fz"))
    o = mf61.evaluate(a, g, fz, k)
    keys = ("Fx", "Fy", "Mz", "Mx", "trail", "Mzr")
    F = ca.Function("mf", [a, g, fz, k], [o[key] for key in keys])
    A, G, K, Z = np.meshgrid(
        np.linspace(-0.4, 0.4, 9),
        np.radians(np.linspace(-60, 60, 9)),
        [-0.2, 0.0, 0.1],
        [800.0, 4000.0, 9000.0],
        indexing="ij",
    )
    A, G, K, Z = (v.ravel() for v in (A, G, K, Z))
    sym = F(A, G, Z, K)
    num = mf61.evaluate(A, G, Z, K)
    for key, s in zip(keys, sym, strict=True):
        assert np.all(np.isfinite(num[key]))
        np.testing.assert_allclose(s.full().ravel(), num[key], rtol=1e-12, atol=1e-9)


def test_pure_slip_function_is_differentiable_at_zero_slip(mf61):
    """The linearisation point (alpha = gamma = 0) has finite exact derivatives."""
    a, g = ca.SX.sym("a"), ca.SX.sym("g")
    o = mf61.evaluate(a, g, 4000.0)
    J = ca.Function(
        "J", [a, g], [ca.jacobian(ca.vertcat(o["Fy"], o["Mz"], o["Mx"]), ca.vertcat(a, g))]
    )
    assert np.all(np.isfinite(np.array(J(0.0, 0.0))))


def test_relaxation_length_depends_on_load(tmp_path, mf61):
    t = mf61.tir.params
    for Fz in (1000.0, 4000.0, 9000.0):
        dfz = (Fz - t["FNOMIN"]) / t["FNOMIN"]
        Cy = t["LATERAL_STIFFNESS"] * (1 + t["PCFY1"] * dfz + t["PCFY2"] * dfz**2)
        kya = float(mf61.cornering_stiffness(Fz))
        assert float(mf61.relaxation_length(Fz)) == pytest.approx(kya / Cy, rel=1e-12)
    assert mf61.relaxation_length(1000.0) < mf61.relaxation_length(4000.0)
    # MF 5.2 files: the transient parameters PTY1, PTY2
    mf = load_magic_formula(variant(tmp_path, ("FITTYP", "52"), ("PTY1", "2.0"), ("PTY2", "1.5")))
    Fz = 3000.0
    ref = 2.0 * math.sin(2 * math.atan(Fz / (1.5 * t["FNOMIN"]))) * t["UNLOADED_RADIUS"]
    assert float(mf.relaxation_length(Fz)) == pytest.approx(ref, rel=1e-12)
    assert float(mf61.longitudinal_relaxation_length(Fz)) > 0.0


def test_is_a_pure_function_of_its_inputs(mf61):
    """Same inputs, same outputs; load enters only through Fz (dynamic loads welcome)."""
    a = mf61.lateral_force(0.05, 0.1, np.array([2000.0, 4000.0]))
    b = [mf61.lateral_force(0.05, 0.1, f) for f in (2000.0, 4000.0)]
    np.testing.assert_allclose(a, b, rtol=1e-15)
    assert isinstance(mf61, MagicFormula)


# ---------------------------------------------------------------------------------- reference
REFERENCE = json.loads((DATA / "mfeval_reference.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("tyre", ["MagicFormula61_Parameters", "MagicFormula52_Parameters"])
def test_matches_mfeval_reference_values(tyre):
    """Every output against MFeval.jl (useMode 221: alpha* = tan(alpha), no limits) for its
    sample tyres, through our sign convention: alpha = -alpha_ISO, gamma = -gamma_ISO."""
    tir = read_tir(DATA / f"{tyre}.tir")
    points = REFERENCE[tyre]
    worst: dict[str, float] = {}
    for p in points:
        mf = MagicFormula(tir, pressure=p["pressure"], alpha_star=True)
        # kappa as an array: the combined-slip path even at kappa = 0 (as MFeval)
        o = mf.evaluate(-p["alpha"], -p["gamma"], p["fz"], np.array(p["kappa"]))
        ours = {
            "Fx": o["Fx"],
            "Fy": o["Fy"],
            "Mx": o["Mx"],
            "Mz": o["Mz"],
            "Kya": -o["Kya"],
            "muy": o["mu_y"],
            "t": o["trail"],
            "Mzr": o["Mzr"],
            "sigmax": mf.longitudinal_relaxation_length(p["fz"]),
            "sigmay": mf.relaxation_length(p["fz"], -p["gamma"]),
        }
        # MFeval's cos(alpha) in the trail is V_cx / (V_c + 1e-6), V_c = V_cx / cos(alpha)
        ours["t"] = (
            ours["t"] * p["vx"] / (p["vx"] / math.cos(p["alpha"]) + 1e-6) / math.cos(p["alpha"])
        )
        for key, value in ours.items():
            worst[key] = max(worst.get(key, 0.0), abs(float(value) - p[key]))
    for key, err in worst.items():
        scale = max(abs(p[key]) for p in points)
        # That 1e-6 scales the trail, so Mz, by 1 - 1e-6 / V_c: at most 2e-7 for the
        # points' V_c >= 5 m/s (our model has no speed here and takes cos(alpha) exactly).
        tol = 1e-6 if key == "Mz" else 1e-12
        assert err <= tol * scale, f"{tyre} {key}: max |error| {err:.3e} of peak {scale:.3e}"


# ---------------------------------------------------------------------------------- wiring
SHARP = Path(__file__).resolve().parents[1] / "motorider_pin" / "data" / "sharp1971.yaml"


def _sharp_with_tir(tmp_path, tir_text: str = TEXT) -> Path:
    """Sharp (1971) with the public .tir file on both wheels (magic formula)."""
    (tmp_path / "tyre.tir").write_text(tir_text, encoding="utf-8")
    text = SHARP.read_text(encoding="utf-8").replace(
        "options:\n  tyre: linear\n",
        "options:\n  tyre: magic_formula\ntyre_files:\n  rear: tyre.tir\n  front: tyre.tir\n",
    )
    assert "tyre_files" in text
    path = tmp_path / "sharp-tir.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def test_parameter_set_names_tir_files(tmp_path):
    path = _sharp_with_tir(tmp_path)
    pset = load_parameter_set(path)
    tir = str((tmp_path / "tyre.tir").resolve())
    assert pset.tyre_files == {"rear": tir, "front": tir}
    assert vehicle_parameters(pset).tyre_files == {"rear": tir, "front": tir}
    # options and overrides keep the files
    assert pset.with_options(tyre="linear").tyre_files == pset.tyre_files
    assert pset.with_overrides({"gravity": 9.8}).tyre_files == pset.tyre_files


@pytest.mark.parametrize(
    ("edit", "pattern"),
    [
        (("PKY1", "-28.x"), r"tyre\.tir:(\d+): key PKY1: value '-28\.x' is not a number"),
        (("PDY1", None), r"tyre\.tir:(\d+): key PDY1 is missing from \[LATERAL_COEFFICIENTS\]"),
    ],
)
def test_malformed_tir_in_a_set_exits_2_naming_file_line_key(tmp_path, capsys, edit, pattern):
    bad = variant(tmp_path, edit).read_text(encoding="utf-8")
    path = _sharp_with_tir(tmp_path, bad)
    assert main(["info", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and re.search(pattern, err), err


def test_missing_tir_file_is_a_parameter_error(tmp_path):
    path = _sharp_with_tir(tmp_path)
    (tmp_path / "tyre.tir").unlink()
    with pytest.raises(ParameterError, match=r"sharp-tir.yaml:\d+: tyre_files.rear: no such"):
        load_parameter_set(path)


def test_eigen_analysis_uses_the_tir_slopes_at_the_static_loads(tmp_path):
    """The linearised machine with .tir tyres equals the linear-tyre machine whose
    stiffnesses, trail, twist and relaxation lengths are the MF's at the static loads."""
    rd = ReducedDynamics(build_vehicle(_sharp_with_tir(tmp_path)))
    assert all(t.mf is not None for t in rd.tyres.values())
    loads = rd.normal_loads
    mf = load_magic_formula(PUBLIC)
    a, g = ca.SX.sym("a"), ca.SX.sym("g")
    overrides = {}
    for end, Fz in zip(("rear", "front"), loads, strict=True):
        tyre = rd.tyres[end]
        F = tyre.steady_force(a, g, float(Fz))
        M = tyre.moment(0.0, g)  # the twist part, at the file's nominal load
        J = ca.Function("J", [a, g], [ca.jacobian(ca.vertcat(F, M), ca.vertcat(a, g))])(0, 0)
        J = np.array(J)
        overrides |= {
            f"tyres.{end}_cornering_stiffness": J[0, 0],
            f"tyres.{end}_camber_stiffness": J[0, 1],
            f"tyres.{end}_relaxation_length": float(mf.relaxation_length(float(Fz))),
            f"tyres.{end}_pneumatic_trail": float(mf.evaluate(0.0, 0.0, mf.nominal_load)["trail"]),
            f"tyres.{end}_twist_stiffness": J[1, 1],
        }
    assert overrides["tyres.rear_cornering_stiffness"] > 0  # our convention, MF slope
    assert overrides["tyres.rear_twist_stiffness"] != 0.0
    linear = load_parameter_set("sharp1971").with_overrides(overrides)
    rd_lin = ReducedDynamics(build_vehicle(linear, tyre="linear"))
    np.testing.assert_allclose(rd_lin.normal_loads, loads, rtol=1e-12)
    for speed in (5.0, 20.0):
        A, A_lin = rd.linearise(speed).A, rd_lin.linearise(speed).A
        np.testing.assert_allclose(A, A_lin, rtol=0, atol=1e-9 * np.abs(A_lin).max())


def test_millimetre_degree_units(tmp_path):
    """A file in mm, N, deg, s (as MF-Tyre allows): the dimensional entries become SI."""
    text = (
        TEXT.replace("'meter'", "'mm'")
        .replace("'radians'", "'deg'")
        .replace("'second'", "'s'")
        .replace("'newton'", "'N'")
    )
    path = variant(
        tmp_path,
        ("UNLOADED_RADIUS", "394.3"),
        ("VERTICAL_STIFFNESS", "314.9312969"),  # N/mm
        ("VERTICAL_DAMPING", "0.5"),  # N s/mm
        ("LONGVL", "16600"),  # mm/s
        ("NOMPRES", "0.26"),  # N/mm^2 = MPa
        ("YAW_STIFFNESS", "78539.81633974483"),  # N mm/deg
        ("IXX", "400000"),  # kg mm^2
        ("ALPMIN", "-55"),  # deg
        text=text,
    )
    p = read_tir(path).params
    assert p["UNLOADED_RADIUS"] == pytest.approx(0.3943, rel=1e-15)
    assert p["VERTICAL_STIFFNESS"] == pytest.approx(314931.2969, rel=1e-15)
    assert p["VERTICAL_DAMPING"] == pytest.approx(500.0, rel=1e-15)
    assert p["LONGVL"] == pytest.approx(16.6, rel=1e-15)
    assert p["NOMPRES"] == pytest.approx(260000.0, rel=1e-15)
    assert p["YAW_STIFFNESS"] == pytest.approx(4500.0, rel=1e-12)  # N m/rad
    assert p["IXX"] == pytest.approx(0.4, rel=1e-15)
    assert p["ALPMIN"] == pytest.approx(math.radians(-55.0), rel=1e-15)


def test_casadi_mx_graphs_too(mf61):
    """The same functions build MX graphs (as the dynamics use) with the SX/NumPy values."""
    a, g, fz, k = (ca.MX.sym(n) for n in ("a", "g", "fz", "k"))
    o = mf61.evaluate(a, g, fz, k)
    F = ca.Function("mf", [a, g, fz, k], [o["Fy"], o["Mz"], mf61.relaxation_length(fz, g)])
    x = (0.07, -0.4, 3000.0, 0.05)
    num = mf61.evaluate(*x)
    got = [float(v) for v in F(*x)]
    ref = [num["Fy"], num["Mz"], mf61.relaxation_length(x[2], x[1])]
    np.testing.assert_allclose(got, ref, rtol=1e-13)


def test_table_sections_are_kept(tmp_path):
    """[SHAPE]-like sections ({header} then rows of numbers) are read as tables."""
    path = tmp_path / "shape.tir"
    path.write_text(TEXT + "[SHAPE]\n{radial width}\n 1.0 0.0\n 1.0 0.4 $ comment\n0.9 1.0\n")
    assert read_tir(path).tables["SHAPE"] == [(1.0, 0.0), (1.0, 0.4), (0.9, 1.0)]
    path.write_text(TEXT + "[SHAPE]\n{radial width}\n 1.0 x\n")
    n = len(TEXT.splitlines()) + 3
    with pytest.raises(TirError, match=rf"shape.tir:{n}: \[SHAPE\] table row '1.0 x' is not"):
        read_tir(path)
