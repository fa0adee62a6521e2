"""Regenerate the README figures in docs/: PNG files of at most 150 kB each.

Usage: python docs/make_figures.py [--out DIR]   (the 3-D view needs Debian's chromium)

* ``seed_biomechanical.png``: MeshCat snapshot of the seed motorcycle with the biomechanical
  rider, rendered by headless Chromium (software WebGL) at 1000 x 640 px;
* ``benchmark_eigen.png``: as ``motorider eigen benchmark --plot ...`` (0-10 m/s);
* ``sharp1971_eigen.png``: as ``motorider eigen sharp1971 --tyre linear --speeds 5:60:56 --plot``;
* ``seed_fidelity_comparison.png``: every named lateral mode (weave, wobble, capsize and the
  slow modes the rider joins) and its stability crossings, seed motorcycle with
  linear tyres, 10-80 m/s, each rider fidelity (``plots.plot_fidelity_comparison``);
* ``benchmark_mode_shapes.png``: the benchmark's mode shapes at 5 m/s as phasors.

A file larger than the limit is re-encoded as a 256-colour palette PNG.
"""

from __future__ import annotations

import argparse
import io
import sys
import tempfile
from pathlib import Path

import numpy as np

MAX_BYTES = 150_000
WINDOW = (1000, 640)


def shrink(path: Path, max_bytes: int = MAX_BYTES) -> int:
    """Re-encode ``path`` as a palette PNG if it is larger than ``max_bytes``; return its size."""
    from PIL import Image

    from motorider_pin.io import atomic_write

    if path.stat().st_size <= max_bytes:
        return path.stat().st_size
    with Image.open(path) as img:
        small = img.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT)
    buf = io.BytesIO()
    small.save(buf, format="PNG", optimize=True)
    atomic_write(path, lambda fh: fh.write(buf.getvalue()))
    size = path.stat().st_size
    if size > max_bytes:
        raise RuntimeError(f"{path}: {size} bytes after re-encoding, limit {max_bytes}")
    return size


def screenshot(html: Path, png: Path, window: tuple[int, int] = WINDOW) -> None:
    """Render ``html`` with headless Chromium into ``png``; crop MeshCat's control bar."""
    from PIL import Image

    from motorider_pin.io import atomic_write
    from motorider_pin.viz.browser import screenshot as render

    with tempfile.TemporaryDirectory(prefix="motorider_shot_") as tmp:
        raw = Path(tmp) / "raw.png"
        render(html, raw, window)
        with Image.open(raw) as img:
            w, h = img.size
            cropped = img.convert("RGB").crop((0, 24, w, h))  # MeshCat's "Open Controls" bar
        buf = io.BytesIO()
        cropped.save(buf, format="PNG", optimize=True)
    atomic_write(png, lambda fh: fh.write(buf.getvalue()))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent)
    args = parser.parse_args(argv)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)

    import motorider_pin as mr
    from motorider_pin.viz.plots import (
        comparison_labels,
        plot_eigen_sweep,
        plot_fidelity_comparison,
        plot_mode_shapes,
    )
    from motorider_pin.viz.snapshot import write_snapshot

    written = []
    with tempfile.TemporaryDirectory(prefix="motorider_docs_") as tmp:
        html = Path(tmp) / "seed.html"
        write_snapshot(mr.build_vehicle("seed-motorcycle", rider="biomechanical"), html)
        screenshot(html, out / "seed_biomechanical.png")
    written.append(out / "seed_biomechanical.png")

    # What `motorider eigen benchmark --plot ...` and `motorider eigen sharp1971 --tyre linear
    # --speeds 5:60:56 --plot ...` draw (the same sweep and function), titled for the README.
    for name, tyre, speeds, title in (
        ("benchmark", None, np.linspace(0.0, 10.0, 101), "benchmark bicycle (Meijaard 2007)"),
        (
            "sharp1971",
            "linear",
            np.linspace(5.0, 60.0, 56),
            "Sharp (1971) motorcycle, linear tyres",
        ),
    ):
        rd = mr.ReducedDynamics(mr.build_vehicle(name, tyre=tyre))
        path = out / f"{name}_eigen.png"
        plot_eigen_sweep(
            mr.eigen_sweep(rd, speeds), path, title=f"{title}: eigenvalues against speed"
        )
        written.append(path)

    sweeps = {}
    for rider in ("rigid", "upper_body", "biomechanical"):
        rd = mr.ReducedDynamics(mr.build_vehicle("seed-motorcycle", rider=rider, tyre="linear"))
        sweeps[rider] = mr.eigen_sweep(rd, np.linspace(10.0, 80.0, 71))
    # Every named lateral mode: weave, wobble, capsize and the slow modes the rider joins.
    labels = comparison_labels(sweeps)
    plot_fidelity_comparison(
        sweeps,
        out / "seed_fidelity_comparison.png",
        labels=labels,
        title="seed motorcycle, linear tyres: rider fidelities compared",
    )
    written.append(out / "seed_fidelity_comparison.png")

    bench = mr.eigen_sweep(
        mr.ReducedDynamics(mr.build_vehicle("benchmark")), np.linspace(0.0, 10.0, 101)
    )
    plot_mode_shapes(bench, 5.0, out / "benchmark_mode_shapes.png", title="benchmark bicycle")
    written.append(out / "benchmark_mode_shapes.png")

    for path in written:
        print(f"wrote {path} ({shrink(path) / 1000:.0f} kB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
