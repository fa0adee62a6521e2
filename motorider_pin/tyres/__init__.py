"""Tyre laws (rigid rolling, linear with relaxation, Magic Formula) and the ``.tir`` reader.
"""
