"""Control: PID laws, the rider's loop table (seed paper Eq. 9-12), the gains, the neural
command and steering through the arms. Each law takes floats and NumPy arrays or CasADi
symbols alike: the Python loop and the compiled closed loop call the same functions."""

from motorider_pin.control.gains import ControlGains
from motorider_pin.control.loops import LOOPS, Loop, active_loops
from motorider_pin.control.neural import NeuralCommand, NeuralOutput, allocate_activations
from motorider_pin.control.pid import PID, PIDOutput, PIDState, pid_law

__all__ = [
    "LOOPS",
    "PID",
    "ControlGains",
    "Loop",
    "NeuralCommand",
    "NeuralOutput",
    "PIDOutput",
    "PIDState",
    "active_loops",
    "allocate_activations",
    "pid_law",
]
