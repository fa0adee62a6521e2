"""Control: PID laws, the rider's loop table (seed paper Eq. 9-12), the neural command and
steering through the arms."""

from motorider_pin.control.loops import LOOPS, Loop, active_loops
from motorider_pin.control.neural import NeuralCommand, NeuralOutput, allocate_activations
from motorider_pin.control.pid import PID, PIDOutput, PIDState

__all__ = [
    "LOOPS",
    "PID",
    "Loop",
    "NeuralCommand",
    "NeuralOutput",
    "PIDOutput",
    "PIDState",
    "active_loops",
    "allocate_activations",
]
