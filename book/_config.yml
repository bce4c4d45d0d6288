title: "tricept-nb: a reproducible companion"
author: "tricept-nb contributors"
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, "**.ipynb_checkpoints"]

execute:
  # The notebooks are executed by papermill (make notebooks); the book renders their outputs.
  execute_notebooks: "off"

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  # Each chapter page offers its executed notebook (.ipynb) for download.
  use_download_button: true
  use_multitoc_numbering: false
  extra_footer: ""

launch_buttons:
  notebook_interface: none
  thebe: false
  binderhub_url: ""
  colab_url: ""

sphinx:
  local_extensions:
    inline_scripts: _ext
    api_docstrings: _ext
    verdict_summary: _ext
    test_markers: _ext
    figure_captions: _ext
  extra_extensions:
    - sphinx-mathjax-offline
    - sphinx.ext.autodoc
    - numpydoc
  config:
    # The API reference (api.md): numpydoc sections, type hints in the signature only.
    autodoc_typehints: signature
    autodoc_member_order: bysource
    numpydoc_show_class_members: false
    numpydoc_class_members_toctree: false
    numpydoc_xref_param_type: false
    # Types from other libraries have no page in this book (it links to nothing online).
    nitpick_ignore_regex:
      - ["py:(class|func|data|obj)", "(numpy|np|pandas|pd|sympy|matplotlib|pathlib|collections|sklearn|scipy|dask|distributed|joblib)\\..*"]
    html_show_copyright: false
    html_context:
      # Unset, the theme logs "Got invalid theme mode" on a reader's first page; light keeps
      # the figures' white backgrounds in place.
      default_mode: light
    html_theme_options:
      search_bar_text: "Search the companion"
      show_navbar_depth: 1
    nb_merge_streams: true
    nb_render_markdown_format: myst
    myst_heading_anchors: 3
    html_js_files: []
    suppress_warnings: ["mystnb.unknown_mime_type"]
