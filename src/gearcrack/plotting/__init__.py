"""Thesis figures: one module per figure, each with ``make_figure(**datasets) -> Figure``.

Saving is the caller's job (:func:`gearcrack.io.save_figure`).  The style comes from the
repository's ``matplotlibrc`` (Agg, DejaVu Sans, fixed size and dpi).
"""
