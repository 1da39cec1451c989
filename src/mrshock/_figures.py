"""Making and saving matplotlib figures the one way every module here does (lowest layer).

Figures are :class:`matplotlib.figure.Figure` objects built directly, not through pyplot: no
global figure registry to leak into and no ``matplotlib.use``, so the library never switches a
notebook user's backend. ``savefig`` on such a figure needs no backend (PNG, PDF, SVG by suffix);
only the command line could choose one, and it has no need to.
"""

from __future__ import annotations

from pathlib import Path


def new_figure(nrows: int = 1, ncols: int = 1, *, figsize, layout=None, **subplots):
    """A fresh ``Figure`` of ``figsize`` (width, height) [inch] and its axes
    (``Figure.subplots(nrows, ncols, **subplots)``); ``layout`` e.g. ``"constrained"``."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout=layout)
    return fig, fig.subplots(nrows, ncols, **subplots)


def colormap(name: str):
    """The registered matplotlib colormap ``name`` (e.g. ``"tab10"``), without pyplot."""
    import matplotlib

    return matplotlib.colormaps[name]


def save_figure(fig, path, dpi: int = 110, tight: bool = True, png_level: int = 6) -> Path:
    """Lay out (tight, unless ``fig`` has a layout engine of its own or ``tight`` is False: a
    figure placed by ``subplots_adjust`` saves the tight layout's extra pass), write (format
    from the suffix) at ``dpi`` [1/inch]; returns the path. ``png_level`` is the PNG's zlib
    level (0-9, PIL's default 6): 1 writes about 3x faster and 35 % larger, for a figure a
    command draws on every run."""
    png = Path(path).suffix.lower() == ".png"
    if tight and fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi, **({"pil_kwargs": {"compress_level": png_level}} if png else {}))
    return Path(path)
