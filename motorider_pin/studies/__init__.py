"""Studies built on simulation and stability: gain tuning and the seed paper's reproduction.
"""
