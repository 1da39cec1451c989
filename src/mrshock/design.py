"""The Design: geometry, fluid, field curve and loss coefficients of one MR shock absorber, in SI.

Design files are TOML whose dimensional values carry units as strings (``orifice_gap = "2.45 mm"``);
pint parses them here, once, and nothing below this layer sees a unit. :func:`load_design` and
:func:`save_design` round-trip; :func:`template` gives a commented file to start from.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .bounds import bound_for, check_curve, check_hard, has_bound
from .curves import Curve, PolynomialCurve, TableCurve, validate_curve
from .errors import DesignError
from .field import GEOMETRIC_KINDS, GeometricField
from .fluid import REFERENCE_TEMPERATURE, FluidTemperature, MRFluid
from .geometry import LENGTH_FIELDS, Coil, Geometry
from .paper import CFD_COMPRESSION_VELOCITY, CFD_REBOUND_VELOCITY
from .units import (
    format_quantity,
    format_temperature,
    parse_quantity,
    parse_temperature,
    registry,
    shortest_text,
)

#: Optional sections that solvers own (parsed and validated by them, carried here as plain data).
SOLVER_SECTIONS = ("magnetics", "cfd")

#: Sections of a drop-rig file (:mod:`mrshock.droptest.rig`) that no design file has: a file with
#: some of them and no [geometry] is a rig given where a design belongs.
RIG_SECTIONS = ("masses", "gas", "strut", "tire")


#: How a design's loss coefficients are given: as numbers, or computed by the handbook estimate.
LOSS_KINDS = ("numbers", "handbook")
#: The computed loss kinds: kind -> function(Design) -> LossCoefficients with the numbers filled
#: in. The handbook estimate (:func:`mrshock.losses.handbook.handbook_losses`) registers itself
#: here when imported (``import mrshock`` imports it): it evaluates the valve model, a layer
#: above this one, so this layer calls it without importing it.
LOSS_RESOLVERS: dict = {}


@dataclass(frozen=True)
class LossCoefficients:
    """Total (minor) loss coefficients of the flow paths and the orifice f*Re (Table 1).

    Parameters
    ----------
    orifice_compression : float
        Sum k_o,c, orifice in compression (Eq 11); 2.779 in the paper.
    orifice_rebound : float
        Sum k_o,r, orifice in rebound (Eq 20); 3.233.
    bypass_rebound : float
        Sum k_b,r, bypass in rebound (Eq 23); 14.25.
    friction_factor_reynolds : float or None
        f*Re of the orifice for Eq 10. ``None`` (the default) computes it from the orifice's radius
        ratio by Eq 12; Table 1 lists 95.98, which Eq 12 reproduces.
    kind : str
        ``"numbers"`` (the default): the three coefficients as given. ``"handbook"``: computed
        from the geometry and fluid by the handbook estimate
        (:func:`mrshock.losses.handbook.handbook_losses`) whenever
        the design is built, so they follow every change of the design.
    compression_velocity, rebound_velocity : float
        Stroke speeds [m/s] the handbook estimate is evaluated at (default the paper's CFD
        speeds, 2.5 and 1.33 m/s, §3.3).
    """

    orifice_compression: float | None = None
    orifice_rebound: float | None = None
    bypass_rebound: float | None = None
    friction_factor_reynolds: float | None = None
    kind: str = "numbers"
    compression_velocity: float = CFD_COMPRESSION_VELOCITY
    rebound_velocity: float = -CFD_REBOUND_VELOCITY

    def __post_init__(self):
        if self.kind not in LOSS_KINDS:
            raise DesignError("losses.kind", self.kind, f"one of {list(LOSS_KINDS)}")
        for name in ("compression_velocity", "rebound_velocity"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise DesignError(f"losses.{name}", value, "a positive stroke speed in m/s")
        for name in ("orifice_compression", "orifice_rebound", "bypass_rebound"):
            value = getattr(self, name)
            if value is None and self.kind == "handbook":
                continue  # computed when the Design is built
            check_hard(f"losses.{name}", value)
        if self.friction_factor_reynolds is not None:
            check_hard("losses.friction_factor_reynolds", self.friction_factor_reynolds)


@dataclass(frozen=True)
class Design:
    """One MR shock absorber design, SI throughout. Immutable; see :meth:`updated`."""

    name: str
    geometry: Geometry
    fluid: MRFluid
    field: Curve | GeometricField
    losses: LossCoefficients
    description: str = ""
    settings: Mapping[str, Mapping] = field(default_factory=dict)

    def __post_init__(self):
        if isinstance(self.field, GeometricField):
            self.field.check(self)
        else:
            check_curve(self.field, "field", "current", "field")
            validate_curve(self.field, "field", zero_at_origin=True)
        unknown = set(self.settings) - set(SOLVER_SECTIONS)
        if unknown:
            raise DesignError(sorted(unknown)[0], "section", f"one of {list(SOLVER_SECTIONS)}")
        if self.losses.kind != "numbers":
            # frozen: the computed coefficients are part of the value, set once here
            object.__setattr__(self, "losses", LOSS_RESOLVERS[self.losses.kind](self))

    def at_temperature(self, temperature: float, field: str = "temperature") -> Design:
        """This design with its fluid at T [K] (:meth:`MRFluid.at_temperature`); handbook loss
        coefficients follow the new viscosity. At the fluid's own temperature: the design itself.
        """
        if float(temperature) == self.fluid.temperature:
            return self
        return dataclasses.replace(self, fluid=self.fluid.at_temperature(temperature, field))

    @property
    def current_range(self) -> tuple[float, float]:
        """Valid coil current range [A] of the field curve."""
        return self.field.x_range

    def field_strength(self, current, field: str = "current"):
        """Mean pole field H [A/m] at coil current I [A]; RangeError outside the curve's range.

        A ``[field]`` of kind "circuit" or "fem" is computed from this design's geometry."""
        if isinstance(self.field, GeometricField):
            return self.field.evaluate_design(self, current, field)
        return self.field.evaluate(current, field)

    def yield_stress_at_current(self, current, field: str = "current"):
        """tau_y(H(I)) [Pa]: yield stress in the poles at coil current I [A]."""
        return self.fluid.yield_stress(self.field_strength(current, field), "field at the poles")

    def updated(self, changes: Mapping[str, object]) -> Design:
        """A copy with dotted-path fields replaced, e.g. ``{"fluid.plastic_viscosity": 0.2882}``.

        A value is SI, or text with a unit as in a design file (``{"geometry.orifice_gap":
        "3 mm"}``, ``{"geometry.pole_lengths": ["5 mm", "10 mm"]}``). Validation runs again on the
        new values, all changes of one record at once (``{"geometry.pole_lengths": (8e-3, 8e-3),
        "geometry.coil.count": 1}`` is valid together), so an invalid change raises DesignError.
        ``"fluid.temperature"`` evaluates the fluid at that temperature (:meth:`at_temperature`);
        a loss coefficient given as a number turns handbook losses into numbers.
        """
        tree: dict = {}
        for path, value in changes.items():
            if path == "fluid.temperature":
                continue
            if path in {f"losses.{k}" for k in _LOSS_KEYS} and self.losses.kind == "handbook":
                tree.setdefault("losses", {})["kind"] = ("losses.kind", "numbers")
            *parents, leaf = path.split(".")
            node = tree
            for part in parents:
                node = node.setdefault(part, {})
                if not isinstance(node, dict):
                    raise DesignError(path, value, "not both a field and a part of it")
            node[leaf] = (path, _si_value(path, value))
        result = _replace_fields(self, tree)
        if "fluid.temperature" in changes:
            result = result.at_temperature(changes["fluid.temperature"], "fluid.temperature")
        return result

    def values(self):
        """(file path, SI value) of every number of the design's file, as :data:`BOUNDS
        <mrshock.bounds.BOUNDS>` names them; curves give their range ends (table x) and their
        lowest and highest value over the range."""
        g = self.geometry
        for name in LENGTH_FIELDS:
            yield f"geometry.{name}", getattr(g, name)
        for j, lp in enumerate(g.pole_lengths):
            yield f"geometry.pole_lengths[{j}]", lp
        for name in ("turns", "wire_diameter", "inner_diameter", "height"):
            yield f"coil.{name}", getattr(g.coil, name)
        for name in _FLUID_KEYS:
            yield f"fluid.{name}", getattr(self.fluid, name)
        for curve, section, x_name, y_name in (
            (self.fluid.yield_stress_curve, "fluid.yield_stress", "field", "stress"),
            (self.field, "field", "current", "field"),
        ):
            if isinstance(curve, GeometricField):  # the geometry's own field: its range only
                for x in curve.x_range:
                    yield f"{section}.{x_name}_range", x
                continue
            if isinstance(curve, PolynomialCurve):
                for x in curve.x_range:
                    yield f"{section}.{x_name}_range", x
                y = curve.evaluate(np.linspace(*curve.x_range, 201))
            else:
                for j, x in enumerate(curve.x):
                    yield f"{section}.{x_name}[{j}]", x
                y = np.asarray(curve.y)
            yield f"{section}.{y_name}", float(np.min(y))
            yield f"{section}.{y_name}", float(np.max(y))
        for name in _LOSS_KEYS:
            yield f"losses.{name}", getattr(self.losses, name)
        if self.losses.friction_factor_reynolds is not None:
            yield "losses.friction_factor_reynolds", self.losses.friction_factor_reynolds


def _file_path(path: str) -> str:
    """A dataclass path as the design file writes it: ``geometry.coil.turns`` -> ``coil.turns``."""
    return path.removeprefix("geometry.") if path.startswith("geometry.coil.") else path


def _si_value(path: str, value):
    """``value`` in SI: text with a unit (or a list of such texts) parsed for the field's
    dimension; anything else unchanged (validation judges it)."""
    key = _file_path(path)
    if not has_bound(key):
        return value
    dimension = bound_for(key).dimension
    if isinstance(value, str):
        return parse_quantity(value, dimension, key)
    if isinstance(value, (list, tuple)) and any(isinstance(v, str) for v in value):
        return tuple(parse_quantity(v, dimension, f"{key}[{j}]") for j, v in enumerate(value))
    return value


def _replace_fields(obj, tree: Mapping):
    """``obj`` with the fields of ``tree`` replaced, nested records first and each record once,
    so that changes which only fit together (pole lengths and coil count) are validated together.
    ``tree`` maps a field name to a subtree or to (dotted path, new value)."""
    names = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
    values = {}
    for name, sub in tree.items():
        if name not in names:
            while not isinstance(sub, tuple):
                sub = next(iter(sub.values()))
            raise DesignError(sub[0], sub[1], "a dotted path to an existing design field")
        values[name] = (
            sub[1] if isinstance(sub, tuple) else _replace_fields(getattr(obj, name), sub)
        )
    return dataclasses.replace(obj, **values)


# --------------------------------------------------------------------------------------------------
# Design files
# --------------------------------------------------------------------------------------------------

#: (section, key) -> (dimension, unit used when writing). Length lists are handled separately.
_GEOMETRY_KEYS = dict.fromkeys(LENGTH_FIELDS, "mm")
_COIL_LENGTH_KEYS = {"wire_diameter": "mm", "inner_diameter": "mm", "height": "mm"}
_FLUID_KEYS = {
    "density": ("density", "kg/m^3"),
    "plastic_viscosity": ("viscosity", "Pa*s"),
    "initial_yield_stress": ("stress", "Pa"),
}
_LOSS_KEYS = ("orifice_compression", "orifice_rebound", "bypass_rebound")


class _Section:
    """Reads one TOML table, remembering which keys were used, so unknown keys can be reported."""

    def __init__(self, data: Mapping, name: str):
        if not isinstance(data, Mapping):
            raise DesignError(name, data, "a table (section) of key = value lines")
        self.data, self.name, self.used = data, name, set()

    def path(self, key):
        return f"{self.name}.{key}" if self.name else key

    def raw(self, key, default=KeyError):
        self.used.add(key)
        if key not in self.data:
            if default is KeyError:
                raise DesignError(self.path(key), "nothing", "this required field")
            return default
        return self.data[key]

    def quantity(self, key, dimension, default=KeyError):
        """The SI value of ``key``, within its hard bounds (errors quote the file's text)."""
        value = self.raw(key, default)
        if value is default:
            return default
        return _bounded_quantity(value, dimension, self.path(key))

    def temperature(self, key, default=KeyError):
        value = self.raw(key, default)
        if value is default:
            return default
        return parse_temperature(value, self.path(key))

    def temperature_range(self, key, default=KeyError):
        value = self.raw(key, default)
        if value is default:
            return default
        if not isinstance(value, list) or len(value) != 2:
            raise DesignError(
                self.path(key), value, 'two temperatures, e.g. ["-40 degC", "130 degC"]'
            )
        return tuple(parse_temperature(v, f"{self.path(key)}[{j}]") for j, v in enumerate(value))

    def number(self, key, default=KeyError, integer=False):
        value = self.raw(key, default)
        if value is None:
            return None
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok or not math.isfinite(value):
            raise DesignError(self.path(key), value, "a whole number" if integer else "a number")
        return value if integer else float(value)

    def text(self, key, default=KeyError):
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise DesignError(self.path(key), value, "a text string")
        return value

    def section(self, key, required=True):
        if not required and key not in self.data:
            self.used.add(key)
            return None
        return _Section(self.raw(key), self.path(key))

    def finish(self):
        unknown = [k for k in self.data if k not in self.used]
        if unknown:
            raise DesignError(
                self.path(unknown[0]),
                self.data[unknown[0]],
                f"one of the known fields {sorted(self.used)}",
            )


def _bounded_quantity(text, dimension: str, path: str) -> float:
    value = parse_quantity(text, dimension, path)
    return check_hard(path, value, text) if has_bound(path) else value


def _unit_scale(section: _Section, key: str, dimension: str) -> tuple[str, float]:
    unit = section.text(key)
    return unit, parse_quantity(f"1 {unit}", dimension, section.path(key))


def _read_range(sec: _Section, x_name: str, x_dim: str) -> tuple[float, float]:
    rng = sec.raw(f"{x_name}_range")
    if not isinstance(rng, list) or len(rng) != 2:
        raise DesignError(sec.path(f"{x_name}_range"), rng, 'two quantities, e.g. ["0 A", "1.5 A"]')
    lo, hi = (_bounded_quantity(r, x_dim, sec.path(f"{x_name}_range")) for r in rng)
    return lo, hi


def _read_field(sec: _Section) -> Curve | GeometricField:
    """The [field] section: a curve (polynomial, table) or the geometry's own (circuit, fem)."""
    kind = sec.text("kind")
    if kind not in GEOMETRIC_KINDS:
        if kind not in ("polynomial", "table"):
            raise DesignError(sec.path("kind"), kind, '"polynomial", "table", "circuit" or "fem"')
        return _read_curve(sec, "current", "current", "field", "field")
    curve = GeometricField(kind, _read_range(sec, "current", "current"), sec.text("source", ""))
    sec.finish()
    return curve


def _read_curve(sec: _Section, x_name: str, x_dim: str, y_name: str, y_dim: str) -> Curve:
    kind = sec.text("kind")
    x_unit, x_scale = _unit_scale(sec, f"{x_name}_unit", x_dim)
    y_unit, y_scale = _unit_scale(sec, f"{y_name}_unit", y_dim)
    if kind == "polynomial":
        coefs = sec.raw("coefficients")
        if not isinstance(coefs, list) or not all(
            isinstance(c, (int, float)) and not isinstance(c, bool) for c in coefs
        ):
            raise DesignError(
                sec.path("coefficients"), coefs, "a list of numbers, ascending powers"
            )
        lo, hi = _read_range(sec, x_name, x_dim)
        curve = PolynomialCurve(
            tuple(float(c) for c in coefs), (lo, hi), x_unit, y_unit, x_scale, y_scale
        )
    elif kind == "table":
        xs, ys = sec.raw(x_name), sec.raw(y_name)
        for key, vals in ((x_name, xs), (y_name, ys)):
            if not isinstance(vals, list) or not all(
                isinstance(c, (int, float)) and not isinstance(c, bool) for c in vals
            ):
                raise DesignError(sec.path(key), vals, f"a list of numbers in {key}_unit")
        curve = TableCurve(
            tuple(x * x_scale for x in xs),
            tuple(y * y_scale for y in ys),
            x_unit,
            y_unit,
            x_scale,
            y_scale,
        )
    else:
        raise DesignError(sec.path("kind"), kind, '"polynomial" or "table"')
    sec.raw("source", "")
    sec.finish()
    check_curve(curve, sec.name, x_name, y_name)
    validate_curve(curve, sec.name, zero_at_origin=True)
    return curve


def _refuse_rig(data: Mapping, where: str) -> None:
    """DesignError saying where a drop-rig file goes, if ``data`` is one (by its sections)."""
    found = [k for k in RIG_SECTIONS if k in data]
    if found and "geometry" not in data:
        sections = ", ".join(f"[{k}]" for k in found)
        raise DesignError(
            "design file",
            where,
            f"a design file ([geometry], [coil], [fluid], [field], [losses]); this is a drop-rig "
            f"file ({sections}): give it with --rig (mrshock drop DESIGN --rig FILE) or to "
            "mrshock.load_rig",
        )


def _read_fluid_temperature(sec: _Section | None) -> FluidTemperature | None:
    if sec is None:
        return None
    kind = sec.text("kind", "andrade")
    if kind != "andrade":
        raise DesignError(sec.path("kind"), kind, '"andrade" (mu = mu_0 exp(B (1/T - 1/T_0)))')
    model = FluidTemperature(
        activation=sec.quantity("activation", "temperature"),
        yield_stress_coefficient=sec.quantity(
            "yield_stress_coefficient", "inverse_temperature", 0.0
        ),
        valid_range=sec.temperature_range("range"),
        operating_range=sec.temperature_range("operating_range", None),
        source=sec.text("source", ""),
    )
    sec.finish()
    return model


def _fluid_temperature_to_dict(model: FluidTemperature) -> dict:
    out = {
        "kind": "andrade",
        "activation": format_quantity(model.activation, "K", "temperature"),
        "yield_stress_coefficient": format_quantity(
            model.yield_stress_coefficient, "1/K", "inverse_temperature"
        ),
        "range": [format_temperature(t) for t in model.valid_range],
    }
    if model.operating_range is not None:
        out["operating_range"] = [format_temperature(t) for t in model.operating_range]
    if model.source:
        out["source"] = model.source
    return out


def design_from_dict(data: Mapping, origin: str = "design") -> Design:
    """Build a Design from the parsed TOML mapping (units as strings). Raises DesignError."""
    if isinstance(data, Mapping):
        _refuse_rig(data, origin)
    top = _Section(data, "")
    name = top.text("name", origin)
    description = top.text("description", "")
    top.raw("source", "")

    g = top.section("geometry")
    lengths = {k: g.quantity(k, "length") for k in _GEOMETRY_KEYS}
    poles = g.raw("pole_lengths")
    if not isinstance(poles, list):
        raise DesignError(
            "geometry.pole_lengths", poles, 'a list of lengths, e.g. ["5.5 mm", "11 mm"]'
        )
    pole_lengths = tuple(
        _bounded_quantity(p, "length", f"geometry.pole_lengths[{j}]") for j, p in enumerate(poles)
    )
    g.finish()

    c = top.section("coil")
    coil_limits = {
        "supply_voltage": c.quantity("supply_voltage", "voltage", None),
        "temperature_limit": c.temperature("temperature_limit", None),
        "thermal_resistance": c.quantity("thermal_resistance", "thermal_resistance", None),
    }
    coil = Coil(
        count=c.number("count", integer=True),
        turns=c.number("turns", integer=True),
        **{k: c.quantity(k, "length") for k in _COIL_LENGTH_KEYS},
        **{k: v for k, v in coil_limits.items() if v is not None},
    )
    c.finish()
    geometry = Geometry(pole_lengths=pole_lengths, coil=coil, **lengths)

    f = top.section("fluid")
    fluid_name = f.text("name", "MR fluid")
    values = {k: f.quantity(k, dim) for k, (dim, _) in _FLUID_KEYS.items()}
    curve = _read_curve(f.section("yield_stress"), "field", "field", "stress", "stress")
    temperature = f.temperature("temperature", REFERENCE_TEMPERATURE)
    dependence = _read_fluid_temperature(f.section("temperature_dependence", required=False))
    f.finish()
    fluid = MRFluid(
        name=fluid_name,
        yield_stress_curve=curve,
        temperature=temperature,
        temperature_dependence=dependence,
        **values,
    )

    field_curve = _read_field(top.section("field"))

    lo = top.section("losses")
    kind = lo.text("kind", "numbers")
    if kind not in LOSS_KINDS:
        raise DesignError(lo.path("kind"), kind, f"one of {list(LOSS_KINDS)}")
    if kind == "handbook":
        given = [k for k in _LOSS_KEYS if k in lo.data]
        if given:
            raise DesignError(
                lo.path(given[0]),
                lo.data[given[0]],
                'no number with kind = "handbook" (computed from the geometry); leave it out or '
                'set kind = "numbers"',
            )
        numbers = {
            k: lo.quantity(k, "velocity", default)
            for k, default in (
                ("compression_velocity", CFD_COMPRESSION_VELOCITY),
                ("rebound_velocity", -CFD_REBOUND_VELOCITY),
            )
        }
    else:
        numbers = {k: lo.number(k) for k in _LOSS_KEYS}
    losses = LossCoefficients(
        **numbers,
        friction_factor_reynolds=lo.number("friction_factor_reynolds", None),
        kind=kind,
    )
    lo.finish()

    settings = {}
    for sec_name in SOLVER_SECTIONS:
        raw = top.raw(sec_name, None)
        if raw is not None:
            if not isinstance(raw, Mapping):
                raise DesignError(sec_name, raw, "a table (section)")
            settings[sec_name] = dict(raw)
    top.finish()
    return Design(
        name=name,
        description=description,
        geometry=geometry,
        fluid=fluid,
        field=field_curve,
        losses=losses,
        settings=settings,
    )


def load_design(source: str | Path) -> Design:
    """Read a design: a built-in design name (``"kang2021"``, :data:`BUILTIN_DESIGNS`) or
    the path of a TOML design file (units as strings), as the command line's DESIGN argument.

    Raises
    ------
    DesignError
        No such built-in name or file, unreadable TOML, a drop-rig file, unknown or missing
        fields, bad units, invalid or inconsistent values; the message names the field, the value
        and what was expected.
    """
    if isinstance(source, str) and source in BUILTIN_DESIGNS:
        return _builtin(source)
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise DesignError(
            "design file",
            str(path),
            f"a built-in design name {list(BUILTIN_DESIGNS)} or a readable TOML file "
            f"({exc.strerror})",
        ) from None
    return _from_toml(text, str(path), path.stem)


#: Names of the built-in designs: files ``<name>.toml`` in :mod:`mrshock.designs`.
BUILTIN_DESIGNS = ("kang2021", "kang2021_circuit")


@functools.cache
def _builtin(name: str) -> Design:
    """A built-in design, read once (a Design is immutable)."""
    from importlib.resources import files

    text = files("mrshock.designs").joinpath(f"{name}.toml").read_text(encoding="utf-8")
    return _from_toml(text, f"built-in design {name}", name)


def _from_toml(text: str, where: str, origin: str) -> Design:
    import tomllib

    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError("design file", where, f"valid TOML ({exc})") from None
    _refuse_rig(data, where)
    return design_from_dict(data, origin=origin)


def as_design(design: Design | str | Path) -> Design:
    """The one resolver of the public functions: a :class:`Design` as it is, a built-in design
    name or a design file's path read by :func:`load_design`.

    Raises
    ------
    DesignError
        Anything else (naming what it got), or what :func:`load_design` raises.
    """
    if isinstance(design, Design):
        return design
    if isinstance(design, (str, Path)):
        return load_design(design)
    raise DesignError(
        "design",
        f"a {type(design).__name__}",
        "a Design, a built-in design name such as 'kang2021' or a design file's path",
    )


def _curve_to_dict(curve: Curve, x_name: str, x_dim: str, y_name: str) -> dict:
    if isinstance(curve, GeometricField):
        d = {"kind": curve.kind}
        d[f"{x_name}_range"] = [format_quantity(v, curve.x_unit, x_dim) for v in curve.x_range]
        return d | ({"source": curve.source} if curve.source else {})
    d: dict = {"kind": curve.kind, f"{x_name}_unit": curve.x_unit, f"{y_name}_unit": curve.y_unit}
    if isinstance(curve, PolynomialCurve):
        d["coefficients"] = list(curve.coefficients)
        d[f"{x_name}_range"] = [format_quantity(v, curve.x_unit, x_dim) for v in curve.x_range]
    else:
        d[x_name] = [_in_unit(x, curve.x_scale) for x in curve.x]
        d[y_name] = [_in_unit(y, curve.y_scale) for y in curve.y]
    return d


def _in_unit(value: float, scale: float) -> float:
    """``value`` [SI] in a unit of SI value ``scale``, as the shortest number that reads back
    (times ``scale``) to exactly ``value``: 166.3 Pa in kPa is 0.1663, not 0.16630000000000003."""
    return float(shortest_text(value / scale, lambda t: float(t) * scale == value))


def design_to_dict(design: Design) -> dict:
    """The TOML mapping of a design (inverse of :func:`design_from_dict`)."""
    g = design.geometry
    geometry = {k: format_quantity(getattr(g, k), u, "length") for k, u in _GEOMETRY_KEYS.items()}
    geometry["pole_lengths"] = [format_quantity(p, "mm", "length") for p in g.pole_lengths]
    coil = {"count": g.coil.count, "turns": g.coil.turns}
    coil.update(
        {k: format_quantity(getattr(g.coil, k), u, "length") for k, u in _COIL_LENGTH_KEYS.items()}
    )
    defaults = {f.name: f.default for f in dataclasses.fields(Coil)}
    if g.coil.supply_voltage != defaults["supply_voltage"]:
        coil["supply_voltage"] = format_quantity(g.coil.supply_voltage, "V", "voltage")
    if g.coil.temperature_limit != defaults["temperature_limit"]:
        coil["temperature_limit"] = format_temperature(g.coil.temperature_limit)
    if g.coil.thermal_resistance is not None:
        coil["thermal_resistance"] = format_quantity(
            g.coil.thermal_resistance, "K/W", "thermal_resistance"
        )
    fl = design.fluid
    fluid = {"name": fl.name}
    fluid.update(
        {k: format_quantity(getattr(fl, k), u, dim) for k, (dim, u) in _FLUID_KEYS.items()}
    )
    fluid["yield_stress"] = _curve_to_dict(fl.yield_stress_curve, "field", "field", "stress")
    if fl.temperature != REFERENCE_TEMPERATURE:
        fluid["temperature"] = format_temperature(fl.temperature)
    if fl.temperature_dependence is not None:
        fluid["temperature_dependence"] = _fluid_temperature_to_dict(fl.temperature_dependence)
    if design.losses.kind == "handbook":
        losses = {
            "kind": "handbook",
            "compression_velocity": format_quantity(
                design.losses.compression_velocity, "m/s", "velocity"
            ),
            "rebound_velocity": format_quantity(design.losses.rebound_velocity, "m/s", "velocity"),
        }
    else:
        losses = {k: getattr(design.losses, k) for k in _LOSS_KEYS}
    if design.losses.friction_factor_reynolds is not None:
        losses["friction_factor_reynolds"] = design.losses.friction_factor_reynolds
    out = {"name": design.name}
    if design.description:
        out["description"] = design.description
    out.update(
        geometry=geometry,
        coil=coil,
        fluid=fluid,
        field=_curve_to_dict(design.field, "current", "current", "field"),
        losses=losses,
    )
    out.update({k: dict(v) for k, v in design.settings.items()})
    return out


def save_design(design: Design, path: str | Path) -> Path:
    """Write a design as a TOML file with units; :func:`load_design` reads it back equal."""
    import tomli_w

    path = Path(path)
    path.write_text(tomli_w.dumps(design_to_dict(design)), encoding="utf-8")
    return path


def template() -> str:
    """A commented design file to start from: the paper's prototype with every field explained."""
    from importlib.resources import files

    return files("mrshock.designs").joinpath("kang2021.toml").read_text(encoding="utf-8")


__all__ = [
    "LOSS_KINDS",
    "Design",
    "LossCoefficients",
    "as_design",
    "design_from_dict",
    "design_to_dict",
    "load_design",
    "registry",
    "save_design",
    "template",
]
