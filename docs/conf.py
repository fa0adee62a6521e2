"""Sphinx configuration: ``python -m sphinx -W --keep-going -b html docs docs/_build/html``.

Every figure and number on the pages is made at build time: the gallery examples run
(``examples/gallery``), and ``_ext/numbers.py`` writes small include files from cheap
functions of the package before the pages are read.
"""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the checkout, not an installed copy
sys.path.insert(0, str(Path(__file__).parent / "_ext"))

project = "motorider_pin"
author = "motorider_pin developers"
copyright = "the motorider_pin developers, BSD-3-Clause"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "myst_parser",
    "numbers_at_build",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
# Include files (written by numbers_at_build) and sphinx-gallery's by-products are not pages.
exclude_patterns = ["_build", "_generated/*.md", "_generated/*.rst", "gallery/*.ipynb",
                    "gallery/*.py", "gallery/*.md5", "gallery/*.zip", "gallery/*.json"]
templates_path = ["_templates"]

myst_enable_extensions = ["dollarmath", "colon_fence", "substitution"]
myst_heading_anchors = 3

html_theme = "pydata_sphinx_theme"
html_title = "motorider_pin"
html_theme_options = {
    "navigation_depth": 2,
    "show_toc_level": 2,
    "header_links_before_dropdown": 4,
}

# API reference: one recursive autosummary per stage package, so that a module added to
# a package appears without editing these pages.
autosummary_generate = True
autosummary_imported_members = False
# ``python -m motorider_pin.cli`` runs the command when imported: not a module to document.
autodoc_mock_imports = ["motorider_pin.cli.__main__"]
autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_validation_checks: set[str] = set()
numpydoc_xref_param_type = False
# The package's docstrings are prose in numpydoc sections; a section numpydoc does not
# know is kept as text rather than failing the build.
suppress_warnings = ["autosummary.import_cycle"]

sphinx_gallery_conf = {
    "examples_dirs": str(ROOT / "examples" / "gallery"),
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "show_memory": False,
    "reset_modules": ("matplotlib",),
}


def _skip_type_aliases(app, what, name, obj, skip, options):
    """Type aliases (``Placement = tuple[Expr, Expr]``) are annotations, not objects with
    a docstring of their own; autodoc cannot format them as classes."""
    import types
    import typing

    if isinstance(obj, types.GenericAlias | typing._GenericAlias):
        return True
    return None


def setup(app):
    app.connect("autodoc-skip-member", _skip_type_aliases)
