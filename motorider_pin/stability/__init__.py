"""Linear stability: eigen-sweeps against speed, mode tracking and naming by energy, steady
turns and quasi-steady braking.
"""
