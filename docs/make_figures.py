"""Regenerate the README's picture in docs/: a PNG file of at most 150 kB.

Usage: python docs/make_figures.py [--out DIR]   (the 3-D view needs Debian's chromium)

* ``seed_biomechanical.png``: MeshCat snapshot of the seed motorcycle with the biomechanical
  rider, rendered by headless Chromium (software WebGL) at 1000 x 640 px.

The documentation's plots are not kept as files: its examples (``examples/gallery``) draw
them when the site is built.

A file larger than the limit is re-encoded as a 256-colour palette PNG.
"""

from __future__ import annotations

import argparse
import io
import sys
import tempfile
from pathlib import Path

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
    from motorider_pin.viz.snapshot import write_snapshot

    written = []
    with tempfile.TemporaryDirectory(prefix="motorider_docs_") as tmp:
        html = Path(tmp) / "seed.html"
        write_snapshot(mr.build_vehicle("seed-motorcycle", rider="biomechanical"), html)
        screenshot(html, out / "seed_biomechanical.png")
    written.append(out / "seed_biomechanical.png")

    for path in written:
        print(f"wrote {path} ({shrink(path) / 1000:.0f} kB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
