"""EMG -> excitation: the pipeline on a synthetic signal, the CSV reader and its rules.

The synthetic EMG is unit-variance band-limited (40-300 Hz) Gaussian noise multiplied by a
known slow envelope (< 1 Hz content); its rectified mean is ``sqrt(2/pi)`` times the
envelope, which the 6 Hz envelope filter should recover.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy import signal

from motorider_pin.rider.emg import (
    EMGFilterParameters,
    emg_to_excitation,
    envelope,
    minimum_samples,
    read_emg_csv,
)

FS = 2000.0  # [Hz]


def _synthetic(rng: np.random.Generator, duration: float = 4.0):
    t = np.arange(int(duration * FS)) / FS
    sos = signal.butter(4, [40.0, 300.0], btype="bandpass", fs=FS, output="sos")
    noise = signal.sosfilt(sos, rng.standard_normal((t.size, 2)), axis=0)
    noise /= noise.std(axis=0)
    env = np.column_stack([0.2 + 0.6 * (0.5 - 0.5 * np.cos(2 * np.pi * 0.5 * t)),
                           0.1 + 0.5 * np.exp(-(((t - 2.5) / 0.4) ** 2))])
    return t, env * noise, env


def test_envelope_recovers_a_known_modulation(rng):
    _, emg, env = _synthetic(rng)
    est = envelope(emg, FS)
    for k in range(2):
        assert np.corrcoef(est[:, k], env[:, k])[0, 1] > 0.9
        # scale: E|x| = sqrt(2/pi) sigma for Gaussian x. The 6 Hz envelope of rectified
        # 260 Hz-wide noise fluctuates by ~12 % per instant, ~2 % on the median of ~50
        # independent stretches: 5 % is about three standard deviations.
        ratio = float(np.median(est[:, k] / env[:, k]))
        assert ratio == pytest.approx(math.sqrt(2 / math.pi), rel=0.05)
    # the two channels' envelopes are unrelated to each other's modulation
    assert abs(np.corrcoef(est[:, 0], env[:, 1])[0, 1]) < 0.3


def test_mvc_normalisation(rng):
    _, emg, _ = _synthetic(rng)
    with pytest.raises(ValueError, match="MVC value of every muscle"):
        emg_to_excitation(emg, FS)  # no MVC: an error unless the own maximum is asked for
    with pytest.warns(UserWarning, match="own maximum"):
        u = emg_to_excitation(emg, FS, normalise="recording_max")
    np.testing.assert_array_equal(u.max(axis=0), [1.0, 1.0])  # own maximum maps to 1
    assert u.min() >= 0.0
    est = envelope(emg, FS)
    mvc = np.array([0.5, 2.0]) * est.max(axis=0)
    u2 = emg_to_excitation(emg, FS, mvc=mvc)
    np.testing.assert_allclose(u2, np.clip(est / mvc, 0, 1), rtol=0, atol=0)
    assert u2[:, 0].max() == 1.0 and (u2[:, 0] == 1.0).sum() > 1  # clipped above MVC
    assert u2[:, 1].max() == pytest.approx(0.5, rel=1e-15)
    with pytest.raises(ValueError, match="MVC"):
        emg_to_excitation(emg, FS, mvc=[1.0, 0.0])


def _write(path: Path, header: str, rows: list[str]) -> Path:
    path.write_text(header + "\n" + "\n".join(rows) + "\n", encoding="utf-8")
    return path


def _rows(t: np.ndarray, emg: np.ndarray) -> list[str]:
    return [",".join([f"{ti:.6f}"] + [f"{v:.9g}" for v in e]) for ti, e in zip(t, emg,
                                                                            strict=True)]


def test_read_csv_and_interpolate(tmp_path, rng):
    t, emg, _ = _synthetic(rng, 2.0)
    path = _write(tmp_path / "ride.csv", "time,biceps_r,triceps_r", _rows(t, emg))
    with pytest.raises(ValueError, match=r"ride\.csv: no MVC value for biceps_r \("):
        read_emg_csv(path, mvc={"triceps_r": 1.0})  # every channel needs its MVC
    with pytest.warns(UserWarning, match="biceps_r divided by their own maximum") as seen:
        rec = read_emg_csv(path, mvc={"triceps_r": 1.0}, normalise="recording_max")
    assert len(seen) == 1  # one warning, naming the channels
    assert rec.muscles == ("biceps_r", "triceps_r")
    assert rec.excitation.shape == (t.size, 2)
    assert rec.sample_rate == pytest.approx(FS, rel=1e-6)
    assert rec.source == str(path)
    emg_file = np.loadtxt(path, delimiter=",", skiprows=1)[:, 1:]  # the rounded values
    est = envelope(emg_file, FS)
    np.testing.assert_allclose(rec.column("biceps_r"), np.clip(est[:, 0] / est[:, 0].max(), 0, 1),
                               atol=1e-12)
    np.testing.assert_allclose(rec.column("triceps_r"), np.clip(est[:, 1], 0, 1), atol=1e-12)
    # interpolation: samples at sample times, linear between, ends held outside
    np.testing.assert_allclose(rec(t[10]), rec.excitation[10], rtol=0, atol=0)
    mid = rec.excitation_at(0.5 * (t[10] + t[11]))
    np.testing.assert_allclose(mid, 0.5 * (rec.excitation[10] + rec.excitation[11]),
                               atol=1e-15)
    np.testing.assert_allclose(rec.excitation_at([-1.0, 99.0]),
                               rec.excitation[[0, -1]], rtol=0, atol=0)
    with pytest.raises(KeyError, match="biceps_r, triceps_r"):
        rec.column("deltoid")


def _good(n: int = 200, fs: float = 1000.0) -> list[str]:
    return [f"{k / fs:.6f},{math.sin(k):.6f},{math.cos(k):.6f}" for k in range(n)]


def _edit(index: int, row: str) -> list[str]:
    """The good rows with row ``index`` (0-based, file line index + 2) replaced."""
    rows = _good()
    rows[index] = row
    return rows


RULES = [
    # name, header, rows (edited from _good()), expected fragment, line
    ("missing time", "t,a,b", _good(), "first column must be 'time'", 1),
    ("non-numeric", "time,a,b", _edit(3, "0.003000,abc,0.1"),
     "column 2 ('a'): 'abc' is not a number", 5),
    ("NaN", "time,a,b", _edit(7, "0.007000,0.1,nan"),
     "column 3 ('b'): value 'nan' is not finite", 9),
    ("non-monotonic", "time,a,b", _edit(10, "0.009000,0,0"),
     "is not greater than the previous", 12),
    ("non-uniform", "time,a,b", _edit(20, "0.020400,0,0"),
     "sampling interval", 22),
    ("cell count", "time,a,b", _edit(4, "0.004000,0.1"),
     "expected 3 cells, found 2", 6),
    ("duplicate", "time,a,a", _good(), "repeats the name 'a'", 1),
    ("no muscles", "time", ["0.0", "0.001"], "no muscle columns", 1),
    ("too short", "time,a,b", _good(20), "too few for the EMG filters", None),
    ("nyquist", "time,a,b", _good(200, fs=500.0), "below the Nyquist frequency", None),
]


@pytest.mark.parametrize(("rule", "header", "rows", "fragment", "line"), RULES,
                         ids=[r[0] for r in RULES])
def test_csv_rules_give_one_line_errors(tmp_path, rule, header, rows, fragment, line):
    path = _write(tmp_path / f"{rule.replace(' ', '_')}.csv", header, rows)
    with pytest.raises(ValueError, match=re.escape(fragment)) as info:
        read_emg_csv(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(path) + (f":{line}:" if line else ":"))
    assert fragment in msg


def test_csv_file_level_errors(tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("\n\n", encoding="utf-8")
    with pytest.raises(ValueError, match=r"empty\.csv:1: empty EMG file"):
        read_emg_csv(empty)
    with pytest.raises(ValueError, match=r"missing\.csv: cannot read"):
        read_emg_csv(tmp_path / "missing.csv")
    flat = _write(tmp_path / "flat.csv", "time,a",
                  [f"{k / 1000:.6f},0.0" for k in range(200)])
    with pytest.raises(ValueError, match=r"column 2 \('a'\): MVC value 0 must be > 0"):
        read_emg_csv(flat, normalise="recording_max")
    with pytest.raises(ValueError, match=r"normalisation 'max'"):
        read_emg_csv(flat, normalise="max")
    ok = _write(tmp_path / "ok.csv", "time,a,b", _good())
    with pytest.raises(ValueError, match="not in the file: c"):
        read_emg_csv(ok, mvc={"c": 1.0})


def test_filter_parameters():
    assert minimum_samples(1000.0) == 28  # 3 x (2 x 4 sections + 1) + 1 for the band-pass
    with pytest.raises(ValueError, match="band_low"):
        EMGFilterParameters(band_low=500.0, band_high=450.0)
    with pytest.raises(ValueError, match="Nyquist"):
        EMGFilterParameters().band_sos(800.0)
