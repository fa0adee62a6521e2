"""Constrained dynamics: the KKT form on Pinocchio and the minimal-coordinate reduced dynamics
(Kane's form) with its equilibria and exact linearisation.
"""
