"""Parameter sets: schemas with units, YAML/JSON parsing, validation, the shipped sets, and
the conversion to the model frame (REP-103). The lowest stage above the rider's bodies and the
tyre files: nothing here imports the model.
"""
