"""Loss coefficients and entry length of the MR valve without commercial CFD (paper §3.3).

Two ways: a handbook estimate (:mod:`mrshock.cfd.handbook`, always available) and axisymmetric
CFD with OpenFOAM v1912 (:mod:`mrshock.cfd.valve`, needs the ``openfoam`` binaries). Both end in
the design's total loss coefficients (Eq 37, 38): ``design.updated(result.design_changes())``, or
for several results ``design.updated(mrshock.results.design_changes(*results))``.
"""

from __future__ import annotations

from .foam import CfdRunError, OpenFOAMNotFoundError
from .settings import CfdSettings, cfd_settings

__all__ = [
    "CfdRunError",
    "CfdSettings",
    "OpenFOAMNotFoundError",
    "cfd_settings",
    "loss_coefficients",
]


def loss_coefficients(
    design, stroke_velocity: float, mode: str = "compression", method: str = "cfd", **options
):
    """Total loss coefficients of the valve at a stroke speed |s_dot| [m/s].

    Parameters
    ----------
    design : Design
    stroke_velocity : stroke speed [m/s] (sign ignored; ``mode`` sets the direction).
    mode : "compression" (orifice only) or "rebound" (orifice and bypass in parallel).
    method : "handbook" -> :class:`~mrshock.cfd.handbook.HandbookResult` (per-term breakdown);
        "cfd" -> :class:`~mrshock.cfd.valve.CfdResult` (axial pressure, total pressure drop,
        flow split, entry length, residuals, averaging window).
    options : for "cfd": ``case_dir``, ``progress`` and any :class:`CfdSettings` field.

    Both results have ``loss_coefficients``: a dict of design keys ("losses.orifice_compression",
    or "losses.orifice_rebound" and "losses.bypass_rebound") to values; ``design_changes()``
    (those, and from a compression CFD run the entry length) for ``design.updated``;
    ``to_record()``, the JSON record with the units in the keys (``mrshock losses`` writes it).
    """
    from ..errors import InputError

    if method == "handbook":
        from .handbook import handbook_loss_coefficients

        if options:
            raise InputError("options", sorted(options), "no options for the handbook method")
        return handbook_loss_coefficients(design, stroke_velocity, mode)
    if method == "cfd":
        from .valve import run_valve

        return run_valve(design, stroke_velocity, mode, **options)
    raise InputError("method", method, '"handbook" or "cfd"')
