"""The drop rig: masses, gas spring, strut stops and friction, tire and coil, read from TOML.

A rig file carries units like a design file (``sprung = "230 kg"``), parsed with
:func:`mrshock.units.parse_quantity`; unknown keys are errors. Built-in rigs live in
``mrshock/droptest/rigs/*.toml`` (``kang2021``: the paper's rig of §4.1 with assumed values for
what the paper does not give). :func:`load_rig` takes a built-in name or a path.

Values are checked against bounds: an error where physics rules a value out (a polytropic
exponent outside 1 to 5/3, a stop stiffer than a 1 mm steel slug of 50 cm^2, ...), a
:class:`~mrshock.errors.ModelRangeWarning` where it is only unusual. Messages name the file's own
field (``rig.gas.volume``) and echo the text the user wrote.

The built-in rig's gas spring follows oleo-pneumatic practice (:func:`gas_spring_by_ratios`,
Currey, *Aircraft Landing Gear Design: Principles and Practices*, AIAA 1988, ch. 5): pressure
ratios static : extended = 4 and compressed : static = 3.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, fields, replace
from importlib.resources import as_file, files
from pathlib import Path

import numpy as np

from ..errors import DesignError, InputError, ModelRangeWarning
from ..paper import GRAVITY
from ..units import parse_quantity

#: Names of the built-in rigs (files ``rigs/<name>.toml`` in this package).
BUILTIN_RIGS = ("kang2021",)

# (section, key) -> (dimension, attribute, required)
_FIELDS = {
    ("", "gravity"): ("acceleration", "gravity", False),
    ("masses", "sprung"): ("mass", "sprung_mass", True),
    ("masses", "unsprung"): ("mass", "unsprung_mass", True),
    ("masses", "lift_fraction"): ("dimensionless", "lift_fraction", False),
    ("gas", "charge_pressure"): ("pressure", "charge_pressure", True),
    ("gas", "volume"): ("volume", "gas_volume", True),
    ("gas", "polytropic_exponent"): ("dimensionless", "polytropic_exponent", True),
    ("gas", "atmospheric_pressure"): ("pressure", "atmospheric_pressure", False),
    ("strut", "travel"): ("length", "strut_travel", True),
    ("strut", "stroke_limit"): ("length", "stroke_limit", True),
    ("strut", "stop_stiffness"): ("stiffness", "stop_stiffness", True),
    ("strut", "stop_damping"): ("contact_damping", "stop_damping", False),
    ("strut", "top_stop_stiffness"): ("stiffness", "top_stop_stiffness", False),
    ("strut", "top_stop_damping"): ("contact_damping", "top_stop_damping", False),
    ("strut", "friction"): ("force", "friction", False),
    ("strut", "smoothing_velocity"): ("velocity", "smoothing_velocity", False),
    ("tire", "reference_force"): ("force", "tire_reference_force", True),
    ("tire", "reference_deflection"): ("length", "tire_reference_deflection", True),
    ("tire", "exponent"): ("dimensionless", "tire_exponent", True),
    ("tire", "damping"): ("damping", "tire_damping", False),
    ("coil", "time_constant"): ("time", "coil_time_constant", False),
}


#: Rig attribute -> its path in a rig file (``gas_volume`` -> ``rig.gas.volume``).
_PATHS = {
    attr: f"rig.{section}.{key}" if section else f"rig.{key}"
    for (section, key), (_, attr, _) in _FIELDS.items()
}
_DIMENSIONS = {attr: dim for (_, _), (dim, attr, _) in _FIELDS.items()}

_POSITIVE = (
    "sprung_mass",
    "unsprung_mass",
    "gas_volume",
    "polytropic_exponent",
    "strut_travel",
    "stroke_limit",
    "stop_stiffness",
    "top_stop_stiffness",
    "tire_reference_force",
    "tire_reference_deflection",
    "tire_exponent",
    "atmospheric_pressure",
    "gravity",
)
_NON_NEGATIVE = (
    "stop_damping",
    "top_stop_damping",
    "friction",
    "smoothing_velocity",
    "tire_damping",
    "coil_time_constant",
    "charge_pressure",
)

#: Stiffness [N/m] of a steel slug 1 mm long and 50 cm^2 in section, E A / L with E = 210 GPa:
#: no end stop of a landing-gear strut is stiffer.
STEEL_SLUG_STIFFNESS = 210e9 * 50e-4 / 1e-3

#: Bounds of an end-stop stiffness [N/m] (layout of :data:`_BOUNDS`).
_STOP_BOUNDS = (
    0.0,
    STEEL_SLUG_STIFFNESS,
    f"a stop softer than a 1 mm steel slug of 50 cm^2 ({STEEL_SLUG_STIFFNESS:.3g} N/m)",
    1e4,
    1e9,
    "1e4 to 1e9 N/m",
)

#: Plausibility bounds, SI: attribute -> (error below, error above, why, warn below, warn above,
#: what is usual). Errors where physics (or any aircraft) rules a value out, warnings where the
#: value is only unusual.
_BOUNDS = {
    "polytropic_exponent": (
        1.0,
        5.0 / 3.0,
        "1 <= n <= 5/3: between isothermal (n = 1) and the adiabatic exponent of a monatomic "
        "gas (5/3, the largest of any gas)",
        1.0,
        1.4,
        "nitrogen and air lie between isothermal (1.0) and adiabatic (1.4)",
    ),
    "sprung_mass": (
        0.0,
        6.4e5,
        "a mass below 640 t (the heaviest aircraft ever flown, An-225, on one gear)",
        1.0,
        5e4,
        "1 kg to 50 t per gear",
    ),
    "unsprung_mass": (0.0, 1e5, "a mass below 100 t", 0.1, 5e3, "0.1 kg to 5 t per gear"),
    "gas_volume": (0.0, 10.0, "a gas volume below 10 m^3", 0.0, 0.1, "below 100 L"),
    "charge_pressure": (
        0.0,
        50e6,
        "a charge below 50 MPa (above it nitrogen departs from the ideal-gas polytropic law "
        "by tens of per cent)",
        0.0,
        20e6,
        "charges of oleo struts stay below about 20 MPa",
    ),
    "strut_travel": (0.0, 5.0, "a travel below 5 m", 0.01, 1.0, "10 mm to 1 m"),
    "stroke_limit": (0.0, 5.0, "a stroke limit below 5 m", 0.01, 1.0, "10 mm to 1 m"),
    "stop_stiffness": _STOP_BOUNDS,
    "top_stop_stiffness": _STOP_BOUNDS,
    "stop_damping": (0.0, math.inf, "", 0.0, 1e10, "below 1e10 N s/m^2"),
    "top_stop_damping": (0.0, math.inf, "", 0.0, 1e10, "below 1e10 N s/m^2"),
    "tire_damping": (0.0, math.inf, "", 0.0, 1e5, "below 1e5 N s/m"),
    "tire_reference_force": (0.0, 1e8, "a force below 100 MN", 10.0, 1e6, "10 N to 1 MN"),
    "tire_reference_deflection": (
        0.0,
        1.0,
        "a deflection below 1 m (the largest aircraft tires are about 0.5 m in section height)",
        1e-3,
        0.25,
        "1 to 250 mm",
    ),
    "tire_exponent": (
        0.5,
        3.0,
        "0.5 <= p <= 3 (pneumatic tires stiffen about linearly to mildly progressively with "
        "deflection)",
        0.9,
        2.0,
        "0.9 to 2",
    ),
    "smoothing_velocity": (
        0.0,
        1.0,
        "a smoothing below 1 m/s (it must stay far below the drop's stroke velocities)",
        0.0,
        0.1,
        "below 0.1 m/s (the jump is smoothed over v_eps; results converge as it shrinks)",
    ),
    "coil_time_constant": (
        0.0,
        10.0,
        "a time constant below 10 s",
        0.0,
        0.5,
        "below 0.5 s (coil L/R of MR dampers is 5 to 50 ms)",
    ),
    "atmospheric_pressure": (
        0.0,
        120e3,
        "a pressure below 120 kPa (the highest sea-level pressure recorded is 108.4 kPa)",
        50e3,
        110e3,
        "50 to 110 kPa",
    ),
    "gravity": (
        0.0,
        30.0,
        "g below 30 m/s^2 (Jupiter's 24.8 m/s^2 is the largest in the solar system's planets)",
        9.7,
        9.9,
        "9.7 to 9.9 m/s^2 on Earth",
    ),
    "lift_fraction": (0.0, 1.0, "0 <= L < 1", 0.0, 2.0 / 3.0, "L <= 2/3 (FAR 23.725(b))"),
}


def field_path(attr: str) -> str:
    """The rig file's path of a :class:`Rig` attribute (``"gas_volume"`` -> ``"rig.gas.volume"``)."""
    return _PATHS.get(attr, f"rig.{attr}")


def field_unit(attr: str) -> str:
    """The SI unit of a :class:`Rig` attribute (``"gas_volume"`` -> ``"m^3"``; ``""``: none)."""
    from ..units import SI_UNITS

    return SI_UNITS[_DIMENSIONS[attr]] if attr in _DIMENSIONS else ""


def rig_value_text(rig, attr) -> str:
    """A rig value as text with its SI unit (``"0.00045 m^3"``)."""
    return f"{getattr(rig, attr):g} {field_unit(attr)}".strip()


@dataclass(frozen=True)
class Rig:
    """A drop rig in SI units. Immutable; :meth:`updated` returns a checked copy.

    Parameters
    ----------
    name : str
    sprung_mass, unsprung_mass : float
        m_s, m_u [kg] (§4.1: 230 and 15 kg for the paper's rig).
    charge_pressure : float
        Gauge gas pressure p_0 - p_atm at full extension [Pa].
    gas_volume : float
        Gas volume V_0 at full extension [m^3].
    polytropic_exponent : float
        n of p V^n = const (1 isothermal, 1.4 adiabatic air/nitrogen).
    strut_travel : float
        Piston travel the strut's body allows [m]; the stroke limit must lie within it.
    stroke_limit : float
        Stroke where the bottom end stop engages [m].
    stop_stiffness, stop_damping : float
        Bottom stop beyond the stroke limit: k [N/m] and the Hunt-Crossley damping lambda
        [N s/m^2] (see :func:`~mrshock.droptest.dynamics.hunt_crossley_force`).
    top_stop_stiffness, top_stop_damping : float
        Rebound snubber at full extension: k_t [N/m] and the Hunt-Crossley damping lambda
        [N s/m^2] of F = k_t delta + lambda delta delta_dot (see
        :func:`~mrshock.droptest.dynamics.end_stop_force`). Defaults: the built-in rig's
        elastomer pad, 2.4e6 N/m and 7.2e6 N s/m^2.
    friction : float
        Coulomb seal and guide friction F_c [N], smoothed like the yield stress.
    smoothing_velocity : float
        v_eps [m/s] of tanh(s_dot / v_eps) for the Bingham and Coulomb jumps at s_dot = 0.
    tire_reference_force, tire_reference_deflection, tire_exponent : float
        Tire F = k d^p with k = F_ref / d_ref^p [N], [m], p [-].
    tire_damping : float
        c_t [N s/m] while on the ground.
    coil_time_constant : float or None
        First-order lag T [s] of the coil current; 0 for none; ``None`` (the default): the
        design's own coil L/R at its top current (:func:`mrshock.coil.coil_time_constant`).
    lift_fraction : float
        L: wing lift as a fraction of the sprung weight (FAR 23.725(b)), 0 on the paper's rig.
    atmospheric_pressure : float
        [Pa], for the absolute gas pressure of the polytropic law.
    gravity : float
        g [m/s^2]; 9.806 as the paper sets for Eq 39 (NOTES item 5).
    """

    name: str
    sprung_mass: float
    unsprung_mass: float
    charge_pressure: float
    gas_volume: float
    polytropic_exponent: float
    strut_travel: float
    stroke_limit: float
    stop_stiffness: float
    tire_reference_force: float
    tire_reference_deflection: float
    tire_exponent: float
    stop_damping: float = 0.0
    top_stop_stiffness: float = 2.4e6
    top_stop_damping: float = 7.2e6
    friction: float = 0.0
    smoothing_velocity: float = 0.01
    tire_damping: float = 0.0
    coil_time_constant: float | None = None
    lift_fraction: float = 0.0
    atmospheric_pressure: float = 101325.0
    gravity: float = GRAVITY
    description: str = ""

    def __post_init__(self):
        for f in fields(self):
            if f.name in ("name", "description"):
                continue
            v = getattr(self, f.name)
            if v is None and f.name == "coil_time_constant":
                continue
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)):
                raise DesignError(field_path(f.name), v, "a finite number (SI)")
        for name in _POSITIVE:
            if getattr(self, name) <= 0:
                raise DesignError(field_path(name), rig_value_text(self, name), "a positive value")
        for name in _NON_NEGATIVE:
            if getattr(self, name) is not None and getattr(self, name) < 0:
                raise DesignError(field_path(name), rig_value_text(self, name), "a value >= 0")
        if not 0.0 <= self.lift_fraction < 1.0:
            raise DesignError(field_path("lift_fraction"), self.lift_fraction, "0 <= L < 1")
        for name, (lo, hi, why, warn_lo, warn_hi, usual) in _BOUNDS.items():
            v = getattr(self, name)
            if v is None:
                continue  # coil_time_constant: the coil's own L/R
            if v < lo or v > hi:
                raise DesignError(field_path(name), rig_value_text(self, name), why)
            if v < warn_lo or v > warn_hi:
                warnings.warn(
                    f"{field_path(name)} = {rig_value_text(self, name)} is unusual (usual: {usual})",
                    ModelRangeWarning,
                    stacklevel=4,
                )
        if self.friction >= self.sprung_load:
            raise DesignError(
                field_path("friction"),
                rig_value_text(self, "friction"),
                f"a friction below the static load m_s g (1 - L) = {self.sprung_load:.0f} N "
                "(above it the strut could not move under its own load)",
            )
        if self.friction > 0.2 * self.sprung_load:
            warnings.warn(
                f"{field_path('friction')} = {rig_value_text(self, 'friction')} is unusual: more than "
                f"20 % of the static load {self.sprung_load:.0f} N (seal and guide friction is "
                "typically a few per cent)",
                ModelRangeWarning,
                stacklevel=4,
            )
        if self.stroke_limit > self.strut_travel:
            raise DesignError(
                field_path("stroke_limit"),
                f"{self.stroke_limit * 1e3:g} mm",
                f"a stroke limit within the strut's travel ({self.strut_travel * 1e3:g} mm)",
            )

    @property
    def tire_stiffness(self) -> float:
        """k of F = k d^p [N/m^p]."""
        return self.tire_reference_force / self.tire_reference_deflection**self.tire_exponent

    @property
    def sprung_load(self) -> float:
        """Static load on the strut, m_s g (1 - L) [N]."""
        return self.sprung_mass * self.gravity * (1.0 - self.lift_fraction)

    def updated(self, **changes) -> Rig:
        """A copy with fields replaced (validated again)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise InputError(
                sorted(unknown)[0],
                changes[sorted(unknown)[0]],
                f"a rig field, one of {[f.name for f in fields(self)]}",
            )
        return replace(self, **changes)


def gas_pressure(design, rig: Rig, stroke):
    """Absolute gas pressure [Pa] at stroke s (polytropic law of
    :func:`~mrshock.droptest.dynamics.gas_pressure_polytropic`); arrays element by element."""
    from .dynamics import gas_pressure_polytropic

    s = np.asarray(stroke, dtype=float)
    args = (
        rig.charge_pressure + rig.atmospheric_pressure,
        rig.gas_volume,
        rig.polytropic_exponent,
        design.geometry.piston_outer_diameter,
    )
    p = np.array([gas_pressure_polytropic(float(x), *args) for x in s.ravel()]).reshape(s.shape)
    return float(p) if p.ndim == 0 else p


def gas_force(design, rig: Rig, stroke):
    """Pneumatic force [N] at stroke s (Eq 4, gauge pressure, polytropic gas)."""
    from ..valve import pneumatic_force_eq4

    p = np.asarray(gas_pressure(design, rig, stroke))
    out = pneumatic_force_eq4(design.geometry.piston_outer_diameter, p - rig.atmospheric_pressure)
    return float(out) if np.ndim(out) == 0 else out


def gas_spring_by_ratios(
    design,
    load,
    stroke,
    exponent,
    static_ratio=4.0,
    compressed_ratio=3.0,
    atmospheric_pressure=101325.0,
):
    """Gas charge and volume of an oleo-pneumatic strut from its pressure ratios.

    Currey, *Aircraft Landing Gear Design: Principles and Practices* (AIAA 1988), ch. 5 (the
    air curve), gives as rules of thumb a static-to-extended pressure ratio of about 4:1 and a
    compressed-to-static ratio of about 3:1. With the static gas force W = A_2 (p_st - p_atm)
    (Eq 4, gauge) and the polytropic law p V^n = const of the simulator:

        p_st = p_atm + W / A_2,   p_ext = p_st / r_s,   p_c = r_c p_st,
        V_ext = A_2 S / (1 - (r_s r_c)^(-1/n)),

    S the stroke to full compression (the rig's stroke limit), A_2 = pi/4 D_2^2. The static
    stroke is then s_st = (V_ext / A_2)(1 - r_s^(-1/n)): with n = 1.1, r_s = 4, r_c = 3 it lies
    at 80.0 % of S (81.8 % on Currey's isothermal static curve, n = 1).

    Parameters
    ----------
    design : Design
        Gives D_2 [m], the piston outer diameter (Eq 4).
    load : float
        Static strut load W [N], e.g. m_s g (1 - L).
    stroke : float
        S [m], the stroke from full extension to full compression.
    exponent : float
        Polytropic exponent n [-].
    static_ratio, compressed_ratio : float
        r_s = p_st / p_ext and r_c = p_c / p_st [-] (absolute pressures), both > 1.
    atmospheric_pressure : float
        p_atm [Pa].

    Returns
    -------
    (charge_pressure, volume) : tuple of float
        Gauge charge p_ext - p_atm [Pa] and gas volume V_ext [m^3] at full extension.
    """
    for name, r in (("static_ratio", static_ratio), ("compressed_ratio", compressed_ratio)):
        if not r > 1.0:
            raise InputError(name, r, "a pressure ratio > 1")
    area = math.pi / 4.0 * design.geometry.piston_outer_diameter**2
    p_static = atmospheric_pressure + load / area
    volume = area * stroke / (1.0 - (static_ratio * compressed_ratio) ** (-1.0 / exponent))
    return p_static / static_ratio - atmospheric_pressure, volume


def check_rig(design, rig: Rig) -> None:
    """Checks of a rig against a design that make a run meaningless: the stroke limit sweeping
    more than the gas volume, or a gas charge that cannot hold the static load within the stroke.

    Raises
    ------
    DesignError
    """
    area = math.pi / 4.0 * design.geometry.piston_outer_diameter**2
    swept = area * rig.stroke_limit
    if swept >= rig.gas_volume:
        raise DesignError(
            field_path("gas_volume"),
            f"{rig.gas_volume * 1e6:g} cm^3",
            f"more than the volume the piston sweeps up to the stroke limit "
            f"({swept * 1e6:g} cm^3 = pi/4 D2^2 x {rig.stroke_limit * 1e3:g} mm)",
        )
    f_max = gas_force(design, rig, rig.stroke_limit)
    if f_max < rig.sprung_load:
        raise DesignError(
            field_path("charge_pressure"),
            f"{rig.charge_pressure / 1e6:g} MPa",
            f"a charge that holds the static load {rig.sprung_load:.0f} N within the "
            f"stroke limit (the gas force there is only {f_max:.0f} N)",
        )


@dataclass(frozen=True)
class StaticEquilibrium:
    """Static deflections under the rig's weight: stroke s_eq, tire deflection d_eq [m]."""

    stroke: float
    tire_deflection: float

    @property
    def sprung_displacement(self) -> float:
        """z_1,eq = s_eq + d_eq [m] (Eq 39)."""
        return self.stroke + self.tire_deflection


def _gas_force_sum(design, rig: Rig, stroke, stop_stiffness):
    """F_gas(s) + k_t min(s, 0) (gas and the rebound snubber at rest) and its derivative in s."""
    area = math.pi / 4.0 * design.geometry.piston_outer_diameter**2
    p = gas_pressure(design, rig, stroke)
    v = rig.gas_volume - area * stroke  # dp/ds = n p A / V of the polytropic law
    stop = np.where(stroke < 0, stop_stiffness, 0.0)
    return (
        gas_force(design, rig, stroke) + stop * stroke,
        rig.polytropic_exponent * p * area**2 / v + stop,
    )


def _strut_balance(design, rig: Rig, load):
    """Stroke where F_gas(s) + F_stop(s) = load (array of loads), by the closed form of the
    polytropic law off the stop and Newton's method on it."""
    area = math.pi / 4.0 * design.geometry.piston_outer_diameter**2
    load = np.asarray(load, dtype=float)
    p0 = rig.charge_pressure + rig.atmospheric_pressure
    p_req = rig.atmospheric_pressure + load / area
    off_stop = (
        rig.gas_volume
        / area
        * (1.0 - (p0 / np.maximum(p_req, 1e-300)) ** (1.0 / rig.polytropic_exponent))
    )
    s = np.where(off_stop >= 0.0, off_stop, 0.0)
    on_stop = off_stop < 0.0
    if np.any(on_stop):
        k_t = rig.top_stop_stiffness
        x = np.where(on_stop, (load - gas_force(design, rig, 0.0)) / k_t, 0.0)
        for _ in range(30):
            f, df = _gas_force_sum(design, rig, x, k_t)
            step = (f - load) / df
            x = x - step
            if np.all(np.abs(step) <= 1e-16 + 1e-13 * np.abs(x)):
                break
        s = np.where(on_stop, x, s)
    return s


def top_out_stroke(design, rig: Rig) -> float:
    """Stroke at full extension with no external load: the gas preload held by the rebound
    snubber, F_gas(s) + k_t s = 0 (s <= 0) [m]."""
    return float(_strut_balance(design, rig, 0.0))


def static_equilibrium(design, rig: Rig, sprung_mass=None, unsprung_mass=None):
    """Solve the static force balance: F_gas(s) + F_stop(s) = m_s g (1 - L) for the strut and
    k d^p = m_s g (1 - L) + m_u g for the tire (friction and yield stress taken as zero).

    ``sprung_mass`` and ``unsprung_mass`` (arrays) override the rig's, for batches.
    """
    check_rig(design, rig)
    ms = rig.sprung_mass if sprung_mass is None else np.asarray(sprung_mass, dtype=float)
    mu = rig.unsprung_mass if unsprung_mass is None else np.asarray(unsprung_mass, dtype=float)
    load = ms * rig.gravity * (1.0 - rig.lift_fraction)
    f_max = gas_force(design, rig, rig.stroke_limit)
    if np.any(load > f_max):
        bad = float(np.max(load))
        raise DesignError(
            field_path("charge_pressure"),
            f"{rig.charge_pressure / 1e6:g} MPa",
            f"a charge that holds the static load {bad:.0f} N within the stroke "
            f"limit (the gas force there is only {f_max:.0f} N)",
        )
    s_eq = _strut_balance(design, rig, load)
    d_eq = ((load + mu * rig.gravity) / rig.tire_stiffness) ** (1.0 / rig.tire_exponent)
    if np.ndim(s_eq) == 0:
        return StaticEquilibrium(stroke=float(s_eq), tire_deflection=float(d_eq))
    return StaticEquilibrium(stroke=s_eq, tire_deflection=d_eq)


#: Sections that mark a design file (mrshock.design), not a rig file ([coil] is in both).
DESIGN_SECTIONS = ("geometry", "fluid", "field", "losses", "cfd")
#: Sections only a rig file has.
RIG_ONLY_SECTIONS = ("masses", "gas", "strut", "tire")


def rig_from_dict(data, origin: str = "rig") -> Rig:
    """Build a Rig from a parsed TOML mapping (units as strings). Raises DesignError naming the
    file's own field (``rig.gas.volume``) and the text it holds."""
    if not isinstance(data, dict):
        raise DesignError("rig", data, "a TOML table")
    values: dict = {}
    rig_sections = {s for s, _ in _FIELDS if s}
    design_like = sorted(k for k in data if k in DESIGN_SECTIONS)
    if design_like and not set(RIG_ONLY_SECTIONS) & set(data):
        raise DesignError(
            "rig",
            origin,
            f"a rig file (sections {list(RIG_ONLY_SECTIONS)}): this is a design file (sections "
            f"{design_like}); pass it as the design, and a rig with --rig",
        )
    known_top = {"name", "description", "source"} | rig_sections
    for key in data:
        if key not in known_top and ("", key) not in _FIELDS:
            raise DesignError(
                f"rig.{key}", data[key], f"one of the known fields {sorted(known_top)}"
            )
    for section in rig_sections:
        table = data.get(section, {})
        if not isinstance(table, dict):
            raise DesignError(f"rig.{section}", table, "a table (section)")
        known = {k for s, k in _FIELDS if s == section} | {"source", "note"}
        for key in table:
            if key not in known:
                raise DesignError(
                    f"rig.{section}.{key}", table[key], f"one of the known fields {sorted(known)}"
                )
    texts = {}
    for (section, key), (dim, attr, required) in _FIELDS.items():
        table = data.get(section, {}) if section else data
        path = f"rig.{section}.{key}" if section else f"rig.{key}"
        if key not in table:
            if required:
                raise DesignError(path, "nothing", "this required field")
            continue
        values[attr] = parse_quantity(table[key], dim, path)
        texts[path] = table[key]
    name = data.get("name", origin)
    try:
        return Rig(name=str(name), description=str(data.get("description", "")), **values)
    except DesignError as exc:
        if exc.field in texts:  # echo what the file says, not its SI value
            raise DesignError(exc.field, texts[exc.field], exc.expected) from None
        raise


def save_rig(rig, path):
    """Write a :class:`mrshock.droptest.Rig` as a TOML rig file (SI units written with each value)
    that :func:`mrshock.droptest.load_rig` reads back."""
    from pathlib import Path

    import tomli_w

    from ..units import SI_UNITS

    data: dict = {"name": rig.name}
    if rig.description:
        data["description"] = rig.description
    for (section, key), (dim, attr, _) in _FIELDS.items():
        if getattr(rig, attr) is None:
            continue
        value = float(getattr(rig, attr))
        text = value if dim == "dimensionless" else f"{value!r} {SI_UNITS[dim]}"
        (data.setdefault(section, {}) if section else data)[key] = text
    path = Path(path)
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    return path


def load_rig(spec: str | Path = "kang2021") -> Rig:
    """A rig from a built-in name (``"kang2021"``) or a path to a TOML rig file.

    Raises
    ------
    DesignError
        Unknown name, unreadable file or TOML, unknown or missing fields, bad units or values.
    """
    if isinstance(spec, Rig):
        return spec
    if str(spec) in BUILTIN_RIGS:
        return _builtin_rig(str(spec))
    return _rig_from_text(*_read_rig_file(spec), spec)


@functools.cache
def _builtin_rig(name: str) -> Rig:
    """A built-in rig, parsed (through pint) once per process: rigs are frozen, so sharing one is
    safe, and a drop by rig name no longer pays the file's unit parsing every call."""
    with as_file(files("mrshock.droptest").joinpath("rigs", f"{name}.toml")) as path:
        text = path.read_text(encoding="utf-8")
    return _rig_from_text(text, name, name)


def _read_rig_file(spec) -> tuple[str, str]:
    """(text, origin) of a rig TOML file, with the error naming a missing or unreadable one."""
    path = Path(spec)
    if not path.exists():
        raise DesignError(
            "rig",
            str(spec),
            f"a built-in rig name {list(BUILTIN_RIGS)} or an existing .toml file",
        )
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise DesignError("rig file", str(path), f"a readable file ({exc.strerror})") from None
    return text, path.stem


def _rig_from_text(text: str, origin: str, spec) -> Rig:
    import tomllib

    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DesignError("rig file", str(spec), f"valid TOML ({exc})") from None
    return rig_from_dict(data, origin)
