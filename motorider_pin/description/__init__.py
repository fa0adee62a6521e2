"""The vehicle description: the derived geometry (array-generic, NumPy and CasADi) and the
xacro rendering to URDF.
"""
