"""The ``motorider`` command line: one module per family of commands.
"""
