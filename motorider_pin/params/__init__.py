"""Parameter sets: schemas with units (:mod:`~motorider_pin.params.schema`), YAML/JSON parsing
and the shipped sets (:mod:`~motorider_pin.params.parse`), validation
(:mod:`~motorider_pin.params.validate`), the set itself (:mod:`~motorider_pin.params.sets`) and
the conversion to the model frame, REP-103 (:mod:`~motorider_pin.params.convert`). The lowest
stage above the rider's bodies and the tyre files: nothing here imports the model.
"""

from motorider_pin.params.convert import VehicleParameters
from motorider_pin.params.parse import available_sets, load_parameter_set
from motorider_pin.params.schema import ParameterError
from motorider_pin.params.sets import ParameterSet
from motorider_pin.params.validate import vehicle_parameters

__all__ = [
    "ParameterError",
    "ParameterSet",
    "VehicleParameters",
    "available_sets",
    "load_parameter_set",
    "vehicle_parameters",
]
