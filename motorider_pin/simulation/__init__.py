"""Simulation: the manoeuvres, the compiled closed loop, the Python reference loop, the seat
coupling and the run file.
"""
