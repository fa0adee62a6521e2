"""Parameter studies at scale: batch eigen-sweeps over parameter grids, on Dask, into Zarr.

A *grid file* (YAML) names a model, the speeds and the parameters to vary::

    model: benchmark                 # shipped set or parameter file (relative: grid folder first)
    speeds: 0:10:21                  # START:STOP:N, or a list [m/s]
    mode: grid                       # grid (Cartesian product) | list (zipped) | random
    method: exact                    # exact (default) | parametric (see below)
    chunk_size: 32                   # points per task (optional; also --chunk-size)
    parameters:                      # names in the set's own convention
      c: [0.06, 0.08, 0.10]          # a list of values [SI]
      lam: {start: 0.25, stop: 0.40, num: 4}   # numpy.linspace(start, stop, num)

or, for uniform random samples (``mode: random`` is implied by ``sample:``)::

    model: benchmark
    speeds: [2.0, 4.0, 6.0, 8.0]
    sample:
      n: 1000                        # number of points
      seed: 7                        # numpy.random.default_rng(seed); default 0
      parameters:
        c: [0.04, 0.12]              # [low, high], uniform
        mB: [70.0, 100.0]

Every grid point is one :func:`motorider_pin.build_vehicle` with the point's overrides, its
:class:`~motorider_pin.dynamics.reduced.ReducedDynamics` and
:func:`~motorider_pin.stability.eigen_sweep.eigen_sweep`:
the results are those of ``motorider eigen MODEL --set ...`` at that point, bit for bit.

The grid is validated completely before any work (:func:`load_grid`); every problem is a
:class:`GridError` (a :class:`~motorider_pin.errors.UsageError`) or a
:class:`~motorider_pin.params.sets.ParameterError` whose message is one line naming the grid file
and line. A point whose parameters break a rule of :mod:`motorider_pin.params.sets` (say, wheels
that overlap) is not an error: it is recorded in the store with status ``invalid`` and the
rule's message.

Store layout
------------
One Zarr (format 3) group, opened as an :class:`xarray.Dataset` by :func:`open_sweep`.
Points lie along one dimension ``point`` for every mode (grid points in C order: the first
parameter varies slowest); the swept parameters are coordinates on ``point``, and
:func:`as_grid` turns a ``mode: grid`` store into a true N-d array (one dimension per
parameter). Dimensions: ``point``, ``speed`` [m/s], ``mode`` (column ``j`` of the point's
eigen-sweep: one tracked mode), ``critical`` (``weave``, ``capsize``, ``wobble``),
``interval`` and ``bound`` (self-stable speed ranges), ``chunk``.

======================  ========================  ======================================
variable                dims                      content [unit]
======================  ========================  ======================================
``eigenvalue_real``     point, speed, mode        Re of the tracked eigenvalues [1/s]
``eigenvalue_imag``     point, speed, mode        Im of the tracked eigenvalues [1/s]
``frequency_hz``        point, speed, mode        ``|Im| / 2 pi`` [Hz]
``damping_ratio``       point, speed, mode        ``-Re / |lambda|`` (NaN at 0) [1]
``mode_label``          point, mode               label of each mode (``weave``, ...)
``critical_speed``      point, critical           first stability change [m/s]; NaN if none
``stable_speed_range``  point, interval, bound    self-stable ranges, NaN-padded [m/s]
``n_stable_ranges``     point                     number of self-stable ranges (-1: none yet)
``status``              point                     ``ok``, ``invalid``, ``failed`` (``pending``)
``reason``              point                     why a point is invalid or failed
``chunk_record``        chunk                     completion record (JSON, see below)
``chunk_complete``      chunk                     1 once the chunk and its record are written
``chunk_seconds``       chunk                     wall time of the chunk on its worker [s]
``chunk_cpu_seconds``   chunk                     processor time of the chunk [s]
======================  ========================  ======================================

:func:`open_sweep` adds ``complete`` (point); points of chunks that are not complete read
as fill values with ``status`` ``pending``, or ``damaged`` (see Integrity).

Root attributes hold the grid definition (``grid``, JSON, with the base parameter values),
its ``fingerprint`` (SHA-256), the grid file's text, ``chunk_size``, the ``states``, units,
the package version, ``integrity`` (1: chunks with completion records) and the
``coordinates``' digests.

Resume
------
Chunks of ``chunk_size`` consecutive points are independent tasks, and each is aligned with
one Zarr chunk of every ``point`` array, so chunks never share a file. The client writes a
finished chunk as soon as it arrives — all its arrays, then its completion record, then its
``chunk_complete`` flag, last (Zarr's local store replaces each file atomically). A chunk is
therefore complete or treated as absent: a crash, an interrupt or a dead worker loses at
most the chunks in flight. A re-run with the same grid into the same store computes only
the chunks that are not complete — and every resume ends equal, file for file, to a clean
run (only the per-chunk timings, their records and the creation time differ); a different
grid (another fingerprint) is refused with one line. The store itself is created in a
temporary folder and renamed into place, so it is never half-initialised.

Only the client touches the store: workers receive the base parameter set and the chunk's
values, and return arrays, so a remote cluster (``--scheduler``) needs no shared file
system, only the same version of this package (checked per task). Two runs writing the
same store at once are not locked against each other (they would compute the same chunks).

Integrity
---------
Every array is compressed with zstd carrying its content checksum, followed by a CRC-32C of
the compressed bytes (Zarr's ``zstd`` and ``crc32c`` codecs), and every chunk file is
written, even one that holds only fill values. A chunk's completion record
(``chunk_record[i]``) names each array chunk it wrote — key, size in bytes and SHA-256 of the
content; each is read back and compared before the record and then the flag are written.
A completed chunk is *sound* when its flag and record decode and every file named in the
record exists with its size and decodes (through the codecs' checksums) to content with its
SHA-256. A flipped byte, a truncated or deleted chunk file, a damaged flag or record makes
the chunk *damaged*:

* a resume (:func:`run_sweep`, ``motorider sweep``) checks every completed chunk (sizes and
  checksums; a few seconds for 10,000 points), says so in one line per damaged chunk naming
  the first damaged file (``warning: chunk 3: STORE/critical_speed/c/3/0: missing;
  recomputing the chunk``), removes its files (flag first) and computes it again;
* ``motorider sweep --verify STORE`` (:func:`verify_sweep`) checks without computing: exit 0
  when sound (chunks not yet computed are not damage), else exit 1 with one line per
  damaged chunk on stderr (``damaged: chunk 3: PATH: problem``);
* :func:`open_sweep` checks sizes (no data read; ``checksums=True`` for all) and shows the
  points of damaged chunks as ``damaged``, never their data.

The coordinates (parameter values, speeds, ...) have their SHA-256 in the root attribute
``coordinates``: ``--verify`` and :func:`open_sweep` check them, a resume rewrites a damaged
one from the grid (``warning: coordinate: STORE/c: ...``). An array's damaged metadata
(``zarr.json``) is named and ends the run with exit status 1
(:class:`StoreDamagedError`): no resume repairs that.

Faults
------
Worker deaths and restarts are reported as one warning line each (their chunks in flight
are computed again by Dask); a chunk that cannot be computed (say, it kills its worker each
time) ends the run with exit status 1 and one line. SIGINT (Ctrl-C, also to the process
group: the local workers ignore it and close with the cluster) ends with one line and exit
status 130, SIGTERM with 143 (128 + the signal's number); a full, read-only or otherwise
unwritable disk is an environment error naming the file (:class:`StoreAccessError`, exit 1).
In all these cases the complete chunks stay in the store and a rerun resumes. Dask's own
log lines (heartbeats, closed connections at shutdown) are not shown.

Methods
-------
``exact`` (default)
    The full pipeline per point (parameters -> xacro -> URDF -> Pinocchio -> CasADi), as
    ``motorider eigen`` does: about 0.12 s of processor time per point (21 speeds),
    mostly building the CasADi graphs.
``parametric``
    The base model's :class:`~motorider_pin.dynamics.reduced.ReducedDynamics` built once per worker
    with its parameter-dependent numbers as graph inputs
    (:class:`~motorider_pin.model.parametric.ParametricModel`: URDF joint origins, link inertials
    and rider joint axes, gravity, contact radii, passive matrices, hand closures, tyre
    laws), evaluated at every point by :meth:`~motorider_pin.dynamics.reduced.ReducedDynamics.at`:
    the Python pipeline up to the xacro mapping per point, no xacro, URDF, Pinocchio model
    or graph. Every model: riders of each fidelity, suspension, tyre models. Equal to
    ``exact`` to rounding (tests check 1e-10), not bit for bit. A point whose description
    would change structure (say, a rider link gaining its first mass) fails with its reason.

The grid file may set the model's options as the command line does: ``rider: rigid |
upper_body | biomechanical``, ``tyre: rigid | linear | magic_formula`` and ``hand_closure:
spherical | revolute``.
"""

from __future__ import annotations

from motorider_pin.sweep.grid import (
    CRITICAL,
    MAX_STABLE_RANGES,
    GridError,
    SweepGrid,
    load_grid,
    parse_grid,
)
from motorider_pin.sweep.points import PointResults, compute_points
from motorider_pin.sweep.schema import StoreAccessError
from motorider_pin.sweep.store import SweepFailedError, SweepReport, local_cluster, run_sweep
from motorider_pin.sweep.verify import (
    ChunkDamage,
    StoreCheck,
    StoreDamagedError,
    as_grid,
    base_parameter_set,
    open_sweep,
    verify_sweep,
)

__all__ = [
    "CRITICAL",
    "MAX_STABLE_RANGES",
    "ChunkDamage",
    "GridError",
    "PointResults",
    "StoreAccessError",
    "StoreCheck",
    "StoreDamagedError",
    "SweepFailedError",
    "SweepGrid",
    "SweepReport",
    "as_grid",
    "base_parameter_set",
    "compute_points",
    "load_grid",
    "local_cluster",
    "open_sweep",
    "parse_grid",
    "run_sweep",
    "verify_sweep",
]
