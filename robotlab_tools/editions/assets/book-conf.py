"""Sphinx configuration of the course's book (robotlab_tools/editions/book.py copies it into
the staged sources as conf.py). Jupyter Book 1's own settings (`jupyter-book config sphinx`),
minus what would load from another host (thebe, comments) or that Jupyter Book doubles (its list
merging includes the MathJax script twice)."""

project = html_title = "robotlab: robot kinematics and statics"
author = "the robotlab course"
extensions = ["myst_nb", "sphinx_external_toc", "sphinx_book_theme", "sphinx_togglebutton",
              "sphinx_copybutton", "sphinx_design"]
external_toc_path = "_toc.yml"
external_toc_exclude_missing = True
exclude_patterns = ["**.ipynb_checkpoints", "_build"]
nb_execution_mode = "off"  # the stored outputs, as committed
nb_output_stderr = "show"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "html_image"]
# Markdown outputs (the check-yourself questions, their feedback) with the same MyST syntax as
# the text: their $...$ mathematics typeset too.
nb_render_markdown_format = "myst"
myst_url_schemes = ["mailto", "http", "https"]
suppress_warnings = ["mystnb.unknown_mime_type"]
numfig = True
html_theme = "sphinx_book_theme"
html_static_path = ["_static"]
mathjax_path = "mathjax/tex-chtml-full.js"  # in _static: MathJax served by the site itself
html_show_sourcelink = False
html_context = {"default_mode": "light"}
html_theme_options = {
    "search_bar_text": "Search this book...",
    "home_page_in_toc": True,
    "use_download_button": True,  # the chapter's .ipynb, to open in JupyterLab
    "use_repository_button": False,
}
