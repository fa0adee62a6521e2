"""The shipped controller gains: where the gains file of a model and rider lives.

``motorider_pin/data/gains/<model>-<rider>-<tyre>.yaml``, made with ``motorider tune``
and read with :meth:`motorider_pin.simulation.reference.ControlGains.from_file`.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["default_gains_path", "shipped_gains_dir"]


def shipped_gains_dir() -> Path:
    """The folder of the shipped gains files."""
    return Path(str(resources.files("motorider_pin") / "data" / "gains"))


def default_gains_path(vehicle) -> Path:
    """The shipped gains file for a vehicle's model, rider fidelity and tyre model (it may
    not exist: check ``is_file()``)."""
    return shipped_gains_dir() / f"{vehicle.name}-{vehicle.fidelity}-{vehicle.tyre}.yaml"
