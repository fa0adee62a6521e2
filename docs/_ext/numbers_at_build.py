"""Write the numbers the pages quote, at build time, from cheap functions of the package.

Each generator returns Markdown; ``builder-inited`` writes it to ``docs/_generated/NAME.md``
and a page includes it (``{include} _generated/NAME.md``; a name with a suffix,
``facade.rst``, is written as it is named). Nothing a page quotes is typed
by hand: a number that takes minutes to compute comes from a JSON that a named script
writes, read here.
"""

from __future__ import annotations

from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "_generated"


def setup(app):
    app.connect("config-inited", _substitutions)
    app.connect("builder-inited", _write_all)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


def _substitutions(app, config) -> None:
    """Numbers quoted inside a sentence: MyST substitutions (``{{ name }}`` on a page)."""
    import generated_numbers

    config.myst_substitutions = {**config.myst_substitutions,
                                 **generated_numbers.substitutions()}


def _write_all(app) -> None:
    import generated_numbers

    OUT.mkdir(exist_ok=True)
    for name, make in generated_numbers.GENERATORS.items():
        text = make()
        path = OUT / (name if "." in name else f"{name}.md")
        # Rewritten only when changed, so that an unchanged page is not read again.
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
