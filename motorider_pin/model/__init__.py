"""The model: URDF loaded into Pinocchio (:mod:`.vehicle`), wheel-ground contact, roads, the
CasADi twin of the ``pinocchio.Model`` and the parametric model.
"""
