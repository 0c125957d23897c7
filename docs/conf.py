"""Sphinx configuration of the touchdown documentation site, built offline: no intersphinx, no remote fetches.

Build: ``pip install -e '.[docs]' && sphinx-build -W -b html docs docs/_build/html``. The gallery (docs/examples) is
executed at build time; touchdown's figures are matplotlib Figures built without pyplot, so figure_scraper.py
collects the Figure objects each example's code block leaves in its namespace.
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))  # figure_scraper, named by string so that the config can be cached

import cli_reference  # noqa: E402  (beside this file)

cli_reference.write(Path(__file__).parent / "generated" / "cli.md")  # the command-line reference, from the commands

project = "touchdown"
author = "the touchdown developers"
extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",  # a page per API function (docs/generated, written at build time)
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax 3 bundled into _static: equations render without a network
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "auto_examples/*.md", "auto_tutorial/*.md", "examples/*", "tutorial/*",
                    "figure_scraper.py", "cli_reference.py"]
html_theme = "pydata_sphinx_theme"
html_theme_options = {"navigation_with_keys": False}
html_static_path = ["_static"]
templates_path = ["_templates"]  # autosummary's class page: its members and attributes
html_css_files = ["touchdown.css"]  # reports and code wrap in the column
myst_heading_anchors = 3
numpydoc_show_class_members = False
autosummary_generate = True


sphinx_gallery_conf = {
    "examples_dirs": [str(Path(__file__).parent / "tutorial"), str(Path(__file__).parent / "examples")],
    "gallery_dirs": [str(Path(__file__).parent / "auto_tutorial"), str(Path(__file__).parent / "auto_examples")],
    "filename_pattern": r"plot_",
    "image_scrapers": ("figure_scraper.figures",),
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
}
