"""Surface EMG to muscle excitation: filter, rectify, envelope, normalise (scipy.signal).

The rider's neural command enters as recorded EMG (seed paper, section 4.1, Fig. 5:
"converting EMG into muscle activation requires additional steps"). The standard
processing chain gives the *excitation* ``u`` in ``[0, 1]`` that drives activation
dynamics (:class:`~motorider_pin.rider.muscles.ActivationDynamics`):

1. band-pass (default 20-450 Hz Butterworth, zero phase: ``sosfiltfilt``) to remove motion
   artefact and high-frequency noise;
2. full-wave rectification ``|x|``;
3. low-pass envelope (default 6 Hz Butterworth, zero phase);
4. normalisation by the maximum voluntary contraction (MVC) value of each muscle, in the
   envelope's units, clipped to ``[0, 1]``. A recording needs an MVC for every channel;
   dividing a channel by its own maximum in the recording (``normalise="recording_max"``)
   must be asked for by name and warns once, since it makes a resting channel reach 1.

:func:`read_emg_csv` reads a recording (header ``time`` then one column per muscle; time in
s, strictly increasing, uniformly sampled) and returns an :class:`EMGRecording` with an
``excitation(t)`` interpolator. A bad file raises a one-line ``ValueError`` naming the
file, the line (and column) and the rule broken.
"""

from __future__ import annotations

import csv
import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import signal

__all__ = [
    "NORMALISATIONS",
    "EMGCoverageError",
    "EMGFilterParameters",
    "EMGRecording",
    "band_pass",
    "emg_to_excitation",
    "envelope",
    "minimum_samples",
    "read_emg_csv",
]

#: How a recording's envelopes are normalised: by the MVC values given for every channel, or
#: (asked for by name) each channel by its own maximum in this recording.
NORMALISATIONS = ("mvc", "recording_max")
#: Allowed relative deviation of any sampling interval from the median interval.
SAMPLING_TOLERANCE = 0.01


@dataclass(frozen=True)
class EMGFilterParameters:
    """Filter settings of the EMG-to-excitation chain.

    Attributes
    ----------
    band_low : float
        Band-pass lower cut-off [Hz] (20 Hz: SENIAM/ISEK practice for surface EMG).
    band_high : float
        Band-pass upper cut-off [Hz]; must be below the Nyquist frequency.
    band_order : int
        Butterworth order of the band-pass design (the zero-phase pass doubles it).
    envelope_cutoff : float
        Low-pass cut-off of the linear envelope [Hz] (6 Hz).
    envelope_order : int
        Butterworth order of the envelope filter.
    """

    band_low: float = 20.0
    band_high: float = 450.0
    band_order: int = 4
    envelope_cutoff: float = 6.0
    envelope_order: int = 4

    def __post_init__(self) -> None:
        if not 0.0 < self.band_low < self.band_high:
            raise ValueError("EMG filter: need 0 < band_low < band_high [Hz]")
        if not self.envelope_cutoff > 0.0:
            raise ValueError("EMG filter: envelope_cutoff must be > 0 Hz")
        if self.band_order < 1 or self.envelope_order < 1:
            raise ValueError("EMG filter: filter orders must be >= 1")

    def check_rate(self, sample_rate: float) -> None:
        """Raise ``ValueError`` unless every cut-off is below the Nyquist frequency."""
        nyquist = 0.5 * sample_rate
        if not self.band_high < nyquist:
            raise ValueError(
                f"sampling rate {sample_rate:g} Hz: the band-pass upper edge {self.band_high:g} "
                f"Hz must be below the Nyquist frequency {nyquist:g} Hz"
            )

    def band_sos(self, sample_rate: float) -> np.ndarray:
        """Second-order sections of the band-pass filter, shape (n_sections, 6)."""
        self.check_rate(sample_rate)
        return signal.butter(self.band_order, [self.band_low, self.band_high], btype="bandpass",
                             fs=sample_rate, output="sos")

    def envelope_sos(self, sample_rate: float) -> np.ndarray:
        """Second-order sections of the envelope low-pass filter, shape (n_sections, 6)."""
        self.check_rate(sample_rate)
        return signal.butter(self.envelope_order, self.envelope_cutoff, btype="lowpass",
                             fs=sample_rate, output="sos")


def _padlen(sos: np.ndarray) -> int:
    """``sosfiltfilt``'s default pad length: 3 (2 n_sections + 1), less trivial taps."""
    ntaps = 2 * len(sos) + 1
    ntaps -= min(int((sos[:, 2] == 0).sum()), int((sos[:, 5] == 0).sum()))
    return 3 * ntaps


def minimum_samples(sample_rate: float, params: EMGFilterParameters | None = None) -> int:
    """Fewest samples the zero-phase filters accept (more than their pad length)."""
    params = params or EMGFilterParameters()
    return 1 + max(_padlen(params.band_sos(sample_rate)), _padlen(params.envelope_sos(sample_rate)))


def band_pass(emg: np.ndarray, sample_rate: float,
              params: EMGFilterParameters | None = None) -> np.ndarray:
    """Zero-phase Butterworth band-pass of ``emg`` along axis 0, same shape and units."""
    params = params or EMGFilterParameters()
    return signal.sosfiltfilt(params.band_sos(sample_rate), np.asarray(emg, float), axis=0)


def envelope(emg: np.ndarray, sample_rate: float,
             params: EMGFilterParameters | None = None) -> np.ndarray:
    """Linear envelope: band-pass, full-wave rectify, zero-phase low-pass (axis 0).

    Parameters
    ----------
    emg : ndarray
        Raw EMG, shape (n_samples,) or (n_samples, n_muscles), any unit (e.g. V).
    sample_rate : float
        [Hz].
    params : EMGFilterParameters, optional

    Returns
    -------
    ndarray
        Envelope, same shape and unit as ``emg``. Both filters run forward and backward
        (zero phase); the envelope filter pads by mirroring (``padtype="even"``). The
        low-pass can undershoot zero slightly next to sharp bursts (clipped later by the
        normalisation).
    """
    params = params or EMGFilterParameters()
    rectified = np.abs(band_pass(emg, sample_rate, params))
    # even (mirror) padding: the default odd extension 2 x[0] - x[k] of a rectified,
    # positive signal swings negative and drags the envelope below zero at the ends
    return signal.sosfiltfilt(params.envelope_sos(sample_rate), rectified, axis=0,
                              padtype="even")


def emg_to_excitation(
    emg: np.ndarray,
    sample_rate: float,
    mvc: Sequence[float] | np.ndarray | None = None,
    params: EMGFilterParameters | None = None,
    normalise: str = "mvc",
) -> np.ndarray:
    """Excitation in ``[0, 1]`` from raw EMG: envelope divided by the MVC value, clipped.

    Parameters
    ----------
    emg : ndarray
        Raw EMG, shape (n_samples, n_muscles) (or (n_samples,) for one muscle).
    sample_rate : float
        [Hz].
    mvc : sequence of float, optional
        Envelope value at maximum voluntary contraction for each muscle, in the envelope's
        units (those of ``emg``); required unless ``normalise="recording_max"``.
    params : EMGFilterParameters, optional
    normalise : {"mvc", "recording_max"}
        ``"recording_max"`` without ``mvc``: each muscle divided by its own maximum envelope
        in this recording (which then maps to exactly 1), with a warning.

    Returns
    -------
    ndarray
        Excitation, same shape as ``emg``.
    """
    if normalise not in NORMALISATIONS:
        raise ValueError(f"EMG normalisation {normalise!r}: expected one of "
                         f"{', '.join(NORMALISATIONS)}")
    if mvc is None and normalise == "mvc":
        raise ValueError("EMG normalisation: give the MVC value of every muscle, or "
                         "normalise by each muscle's own maximum by name: recording_max")
    env = envelope(emg, sample_rate, params)
    if mvc is None:
        warnings.warn("EMG normalised by each muscle's own maximum in this recording (no MVC "
                      "given): a resting muscle reaches 1", stacklevel=2)
    ref = np.max(env, axis=0) if mvc is None else np.asarray(mvc, dtype=float)
    if np.any(~np.isfinite(ref)) or np.any(ref <= 0):
        raise ValueError("EMG normalisation: MVC values must be finite and > 0")
    return np.clip(env / ref, 0.0, 1.0)


class EMGCoverageError(ValueError):
    """A recording whose columns do not match the model's muscle groups: a column that is
    no muscle of the model, or a group of which only some muscles are recorded."""


@dataclass(frozen=True, eq=False)
class EMGRecording:
    """Excitations computed from a recorded EMG file.

    Attributes
    ----------
    time : ndarray
        Sample times [s], shape (n_samples,).
    muscles : tuple of str
        Muscle (column) names.
    excitation : ndarray
        Excitations in ``[0, 1]``, shape (n_samples, n_muscles).
    sample_rate : float
        Mean sampling rate [Hz].
    mvc : ndarray
        The normalisation values used, one per muscle (units of the file's EMG).
    source : str
        The file read.
    """

    time: np.ndarray
    muscles: tuple[str, ...]
    excitation: np.ndarray
    sample_rate: float
    mvc: np.ndarray
    source: str = ""

    def excitation_at(self, t: float | np.ndarray) -> np.ndarray:
        """Excitations at time(s) ``t`` [s], linearly interpolated.

        Outside the recording the first/last sample is held (a zero-order extension, so an
        ODE may query slightly beyond the end). Returns shape (n_muscles,) for a scalar
        ``t``, (len(t), n_muscles) for an array.
        """
        t_arr = np.asarray(t, dtype=float)
        out = np.stack([np.interp(t_arr, self.time, self.excitation[:, k])
                        for k in range(len(self.muscles))], axis=-1)
        return out

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """Same as :meth:`excitation_at`."""
        return self.excitation_at(t)

    def check_covers(self, groups: Mapping[str, Sequence[str]]) -> None:
        """Raise :class:`EMGCoverageError` unless every column is a muscle of one of the
        ``groups`` (name -> its muscles) and each group is recorded whole or not at all: a
        group driven open-loop needs every muscle's excitation, and a partly recorded group
        would otherwise be left to its controller without a word."""
        known = {m for muscles in groups.values() for m in muscles}
        stray = [m for m in self.muscles if m not in known]
        if stray:
            raise EMGCoverageError(f"{self.source}: columns that are no muscle of the model's "
                                   f"groups: {', '.join(stray)}")
        for group, muscles in groups.items():
            missing = [m for m in muscles if m not in self.muscles]
            if missing and len(missing) < len(muscles):
                raise EMGCoverageError(
                    f"{self.source}: muscle group '{group}' only partly recorded "
                    f"({len(muscles) - len(missing)} of {len(muscles)}); missing: "
                    f"{', '.join(missing)}")

    def column(self, muscle: str) -> np.ndarray:
        """The excitation of one muscle, shape (n_samples,); ``KeyError`` lists the names."""
        if muscle not in self.muscles:
            raise KeyError(f"no muscle '{muscle}' (have: {', '.join(self.muscles)})")
        return self.excitation[:, self.muscles.index(muscle)]


def read_emg_csv(
    path: str | Path,
    params: EMGFilterParameters | None = None,
    mvc: Mapping[str, float] | None = None,
    normalise: str = "mvc",
) -> EMGRecording:
    """Read a recorded EMG CSV and compute the excitations.

    Parameters
    ----------
    path : str or Path
        CSV file: a header ``time,<muscle>,<muscle>,...``, then one row per sample; time in
        s, strictly increasing, with every interval within 1 % of the median interval;
        EMG in any unit. Blank lines are skipped.
    params : EMGFilterParameters, optional
    mvc : mapping of str to float, optional
        MVC envelope value per muscle name (units of the file's EMG).
    normalise : {"mvc", "recording_max"}
        ``"mvc"`` (the default): every channel needs its MVC value in ``mvc``.
        ``"recording_max"``: channels without one are divided by their own maximum envelope
        in this recording, with one warning naming them (a resting channel then reaches 1).

    Returns
    -------
    EMGRecording

    Raises
    ------
    ValueError
        One line ``<file>:<line>: <rule>`` (column named where it applies) for: a missing
        file or header, first column not ``time``, no or duplicate muscle columns, a wrong
        number of cells, a non-numeric cell, NaN or infinite values, time not strictly
        increasing, non-uniform sampling, too few samples for the filters, a sampling rate
        whose Nyquist frequency is below the band-pass edge, an MVC for an unknown muscle,
        a channel without an MVC value (unless ``normalise="recording_max"``).
    """
    if normalise not in NORMALISATIONS:
        raise ValueError(f"EMG normalisation {normalise!r}: expected one of "
                         f"{', '.join(NORMALISATIONS)}")
    params = params or EMGFilterParameters()
    path = Path(path)
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{name}: cannot read EMG file ({exc.strerror or exc})") from None
    muscles, data, lines = _read_table(name, text)
    time = data[:, 0]
    sample_rate = _sample_rate(name, time, lines, params)
    unknown = sorted(set(mvc or {}) - set(muscles))
    if unknown:
        raise ValueError(f"{name}: MVC given for muscles not in the file: {', '.join(unknown)}")
    own = [m for m in muscles if m not in (mvc or {})]
    if own and normalise == "mvc":
        raise ValueError(f"{name}: no MVC value for {', '.join(own)} (give every channel's "
                         "MVC, or normalise by each channel's own maximum in this recording "
                         "by name: recording_max)")
    env = envelope(data[:, 1:], sample_rate, params)
    ref = np.max(env, axis=0)
    for k, m in enumerate(muscles):
        if mvc and m in mvc:
            ref[k] = float(mvc[m])
    if np.any(~np.isfinite(ref)) or np.any(ref <= 0):
        k = int(np.flatnonzero(~(ref > 0))[0])
        raise ValueError(f"{name}: column {k + 2} ('{muscles[k]}'): MVC value {ref[k]:g} must "
                         "be > 0 (a flat channel has no envelope)")
    if own:
        warnings.warn(f"{name}: {', '.join(own)} divided by their own maximum in this "
                      "recording (no MVC given): a resting channel reaches 1", stacklevel=2)
    excitation = np.clip(env / ref, 0.0, 1.0)
    return EMGRecording(time, tuple(muscles), excitation, float(sample_rate), ref, name)


def _read_table(name: str, text: str) -> tuple[list[str], np.ndarray, list[int]]:
    """The muscle names of the header, the samples (time [s], then each muscle's EMG) and
    each sample's line in the file; blank lines skipped."""
    rows = [(k, row) for k, row in enumerate(csv.reader(text.splitlines()), start=1)
            if any(cell.strip() for cell in row)]
    if not rows:
        raise ValueError(f"{name}:1: empty EMG file (need a header 'time,<muscle>,...')")
    header_line, header = rows[0]
    header = [h.strip() for h in header]
    if header[0] != "time":
        raise ValueError(f"{name}:{header_line}: first column must be 'time', found "
                         f"'{header[0]}'")
    muscles = header[1:]
    if not muscles:
        raise ValueError(f"{name}:{header_line}: no muscle columns after 'time'")
    for col, m in enumerate(muscles, start=2):
        if not m:
            raise ValueError(f"{name}:{header_line}: column {col} has an empty name")
        if muscles.index(m) != col - 2:
            raise ValueError(f"{name}:{header_line}: column {col} repeats the name '{m}'")
    data = np.empty((len(rows) - 1, len(header)))
    for i, (line, row) in enumerate(rows[1:]):
        if len(row) != len(header):
            raise ValueError(f"{name}:{line}: expected {len(header)} cells, found {len(row)}")
        for col, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError:
                raise ValueError(f"{name}:{line}: column {col + 1} ('{header[col]}'): "
                                 f"'{cell.strip()}' is not a number") from None
            if not math.isfinite(value):
                raise ValueError(f"{name}:{line}: column {col + 1} ('{header[col]}'): "
                                 f"value '{cell.strip()}' is not finite (NaN or inf)")
            data[i, col] = value
    return muscles, data, [line for line, _ in rows[1:]]


def _sample_rate(
    name: str, time: np.ndarray, lines: list[int], params: EMGFilterParameters
) -> float:
    """The sampling rate [Hz] of strictly increasing, uniform times [s], enough of them for
    the filters."""
    steps = np.diff(time)
    bad = np.flatnonzero(steps <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise ValueError(f"{name}:{lines[k]}: time {time[k]:g} s is not greater than the "
                         f"previous {time[k - 1]:g} s (time must be strictly increasing)")
    if time.size >= 2:
        dt = float(np.median(steps))
        off = np.flatnonzero(np.abs(steps - dt) > SAMPLING_TOLERANCE * dt)
        if off.size:
            k = int(off[0]) + 1
            raise ValueError(f"{name}:{lines[k]}: sampling interval {steps[k - 1]:g} s differs "
                             f"from the median {dt:g} s by more than "
                             f"{100 * SAMPLING_TOLERANCE:g} % (sampling must be uniform)")
        sample_rate = 1.0 / dt
    else:
        sample_rate = math.nan
    if time.size < 2:
        raise ValueError(f"{name}: {time.size} samples, too few for the EMG filters")
    try:
        needed = minimum_samples(sample_rate, params)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None
    if time.size < needed:
        raise ValueError(f"{name}: {time.size} samples, too few for the EMG filters at "
                         f"{sample_rate:g} Hz (need at least {needed})")
    return sample_rate
