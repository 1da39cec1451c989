"""The optional ``[cfd]`` section of a design file: domain and solver settings the design lacks.

The paper (Fig. 2-4, §3.3) does not dimension the chambers around the valve nor the mesh. The
defaults below are our assumptions, chosen so that the computational domain ends far enough from
the valve that the jet does not feel the outlet:

- ``upstream_length`` (30 mm): chamber ahead of the valve (in the flow direction), diameter D_1.
- ``downstream_length`` (100 mm): chamber behind the valve, where the jet spreads and recovers.
- ``axis_radius`` (0.5 mm): a thin slip cylinder replaces the axis (wedge without collapsed cells).
- ``cells_across_gap`` (15, the paper's "basic mesh number of the orifice"): uniform across gaps.
- ``cell_aspect_ratio`` (4): axial over radial cell size in the gaps.
- ``growth`` (1.12): geometric growth of cell size away from the gaps in the chambers.
- ``iterations`` (3000) and ``average_iterations`` (1000): at most this many SIMPLE iterations,
  and the trailing window over which fields and the inlet pressure are averaged when the run
  does not settle (an unsteady jet).
- ``residual`` (1e-5): the run stops as converged when the initial residual of p falls below it
  (U, k, epsilon below a tenth of it); then no averaging is needed.
- ``settle_tolerance`` (1e-4) and ``settle_window`` (200): the run also stops as converged when
  the monitored quantities, inlet pressure (the pressure drop: the outlet pressure is fixed)
  and orifice flow (the flow split), each vary by less than ``settle_tolerance`` relative
  (max - min over |mean|) over the last ``settle_window`` iterations
  (:class:`mrshock.cfd.foam.Settling`); the residual criterion alone is not reached where the
  p residual stalls.
- ``turbulence`` ("realizableKE"): realizable k-epsilon in the chambers with the gaps laminar (k
  and epsilon held at laminar values in the gap cells), as the paper's Fluent set-up; or
  ``"laminar"`` everywhere.
- ``laminar_gaps`` (true): with k-epsilon, hold the orifice and bypass laminar (the paper's
  laminar zones); false lets the turbulence model act in the gaps too (for gap Reynolds numbers
  above the laminar limit, or to see what the laminar zones are worth).
- ``turbulence_intensity`` (0.05) and ``mixing_length`` (0.07 D_1) at the inlet.
- ``recoil_valve_lift`` (none): in rebound, a recoil valve at the bypass's exit (the upper
  chamber side, where it seats in compression), drawn as a flat ring lifted this far off the
  valve's end face. The flow leaves the bypass through the radial slot between face and ring
  and turns round the ring's inner edge. The paper names the recoil valve (Fig. 2, 4) but does
  not dimension it; without a lift it is left out (bypass exit open), as before.
- ``recoil_valve_land`` (1.5 mm, half the Table 1 valve wall between orifice and bypass): how far
  the ring reaches inward over the valve's end face from the bypass's inner radius (the seat).
- ``recoil_valve_thickness`` (2 mm): the ring's axial thickness. The ring reaches out to the
  strut (a sliding fit, no leak past it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from ..errors import DesignError
from ..units import parse_quantity

TURBULENCE_MODELS = ("realizableKE", "laminar")


@dataclass(frozen=True)
class CfdSettings:
    """CFD domain and solver settings (SI); see the module docstring for meaning and defaults."""

    upstream_length: float = 0.030
    downstream_length: float = 0.100
    axis_radius: float = 0.0005
    cells_across_gap: int = 15
    cell_aspect_ratio: float = 4.0
    growth: float = 1.12
    iterations: int = 3000
    average_iterations: int = 1000
    residual: float = 1e-5
    settle_tolerance: float = 1e-4
    settle_window: int = 200
    turbulence: str = "realizableKE"
    laminar_gaps: bool = True
    turbulence_intensity: float = 0.05
    mixing_length_ratio: float = 0.07
    recoil_valve_lift: float | None = None
    recoil_valve_land: float = 0.0015
    recoil_valve_thickness: float = 0.002

    def __post_init__(self):
        for name in _LENGTHS:
            v = getattr(self, name)
            if v is None and name == "recoil_valve_lift":  # no recoil valve drawn
                continue
            ok = isinstance(v, (int, float)) and not isinstance(v, bool)
            if not (ok and math.isfinite(v) and v > 0):
                raise DesignError(f"cfd.{name}", v, "a positive length in m")
        for name, lo in (
            ("cells_across_gap", 2),
            ("iterations", 1),
            ("average_iterations", 1),
            ("settle_window", 2),
        ):
            v = getattr(self, name)
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= lo):
                raise DesignError(f"cfd.{name}", v, f"a whole number >= {lo}")
        if self.average_iterations > self.iterations:
            raise DesignError(
                "cfd.average_iterations",
                self.average_iterations,
                f"at most cfd.iterations = {self.iterations}",
            )
        for name, lo, hi in (
            ("cell_aspect_ratio", 0.1, 50.0),
            ("growth", 1.0, 1.5),
            ("turbulence_intensity", 1e-4, 0.5),
            ("mixing_length_ratio", 1e-3, 1.0),
            ("settle_tolerance", 0.0, 0.1),
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and lo <= v <= hi):
                raise DesignError(f"cfd.{name}", v, f"a number from {lo} to {hi}")
        if not isinstance(self.laminar_gaps, bool):
            raise DesignError("cfd.laminar_gaps", self.laminar_gaps, "true or false")
        if self.turbulence not in TURBULENCE_MODELS:
            raise DesignError("cfd.turbulence", self.turbulence, f"one of {TURBULENCE_MODELS}")

    def with_overrides(self, **changes) -> CfdSettings:
        """A copy with some settings replaced (validated again); None values are ignored."""
        known = {f.name for f in fields(self)}
        for key in changes:
            if key not in known:
                raise DesignError(f"cfd.{key}", changes[key], f"one of {sorted(known)}")
        return replace(self, **{k: v for k, v in changes.items() if v is not None})


_LENGTHS = (
    "upstream_length",
    "downstream_length",
    "axis_radius",
    "recoil_valve_lift",
    "recoil_valve_land",
    "recoil_valve_thickness",
)
_INTS = ("cells_across_gap", "iterations", "average_iterations", "settle_window")
_FLOATS = (
    "cell_aspect_ratio",
    "growth",
    "turbulence_intensity",
    "mixing_length_ratio",
    "residual",
    "settle_tolerance",
)


def cfd_settings(design) -> CfdSettings:
    """Parse and validate ``design.settings["cfd"]`` (raw TOML values) into :class:`CfdSettings`.

    Lengths are strings with units ("30 mm"); counts are whole numbers; the rest plain numbers.
    Unknown keys raise DesignError.
    """
    raw = dict(design.settings.get("cfd", {}))
    values = {}
    for key, value in raw.items():
        field = f"cfd.{key}"
        if key in _LENGTHS:
            values[key] = parse_quantity(value, "length", field)
        elif key in _INTS:
            if not (isinstance(value, int) and not isinstance(value, bool)):
                raise DesignError(field, value, "a whole number")
            values[key] = value
        elif key in _FLOATS:
            values[key] = parse_quantity(value, "dimensionless", field)
        elif key in ("turbulence", "laminar_gaps"):
            values[key] = value
        else:
            raise DesignError(
                field,
                value,
                f"one of {sorted(_LENGTHS + _INTS + _FLOATS)}, turbulence or laminar_gaps",
            )
    return CfdSettings(**values)
