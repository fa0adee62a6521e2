"""motorider_pin: dynamics, stability and control of a two-wheeler with a rider, on Pinocchio.

Typical use::

    import numpy as np
    import motorider_pin as mr

    vehicle = mr.build_vehicle("benchmark")          # parameters -> xacro -> URDF -> Pinocchio
    rd = mr.ReducedDynamics(vehicle)                  # minimal-coordinate dynamics (CasADi twin)
    sweep = mr.eigen_sweep(rd, np.linspace(0, 10, 101))
    sweep.critical_speeds                             # {'weave': 4.2924, 'capsize': 6.0243}
"""

__version__ = "0.1.0"

from motorider_pin.dynamics.reduced import CanonicalMatrices, LinearModel, ReducedDynamics
from motorider_pin.model.vehicle import Vehicle, build_vehicle
from motorider_pin.params import (
    ParameterError,
    ParameterSet,
    available_sets,
    load_parameter_set,
)
from motorider_pin.stability.eigen_sweep import EigenSweep, eigen_sweep
from motorider_pin.stability.turning import steady_turn, turn_eigenvalues

__all__ = [
    "MANEUVERS",
    "CanonicalMatrices",
    "ControlGains",
    "EigenSweep",
    "LinearModel",
    "ParameterError",
    "ParameterSet",
    "ReducedDynamics",
    "SimulationResult",
    "Vehicle",
    "__version__",
    "available_sets",
    "build_vehicle",
    "eigen_sweep",
    "load_parameter_set",
    "simulate",
    "steady_turn",
    "turn_eigenvalues",
]

#: Loaded on first use (PEP 562): the simulation brings SciPy's integrators, the rider's
#: muscles and the controllers, which ``motorider eigen`` and the eigen API do without.


def __getattr__(name: str):
    if name == "ControlGains":
        from motorider_pin.control.gains import ControlGains

        return ControlGains
    if name == "MANEUVERS":
        from motorider_pin.simulation.maneuvers import MANEUVERS

        return MANEUVERS
    if name == "SimulationResult":
        from motorider_pin.simulation.result import SimulationResult

        return SimulationResult
    if name == "simulate":
        from motorider_pin.simulation.reference import simulate

        return simulate
    raise AttributeError(f"module 'motorider_pin' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
