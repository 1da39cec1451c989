"""``[losses] kind = "handbook"``: loss coefficients computed from the geometry, following it."""

from __future__ import annotations

import numpy as np
import pytest

from mrshock.design import design_from_dict, design_to_dict
from mrshock.errors import DesignError
from mrshock.losses.handbook import handbook_loss_coefficients, handbook_losses
from mrshock.valve import flow_split


def _handbook_dict(kang, **losses):
    data = design_to_dict(kang)
    data["losses"] = {"kind": "handbook", **losses}
    return data


def test_prototype_keeps_the_paper_numbers(kang):
    """Table 1's coefficients stay the default of the built-in design."""
    k = kang.losses
    assert k.kind == "numbers"
    assert (k.orifice_compression, k.orifice_rebound, k.bypass_rebound) == (2.779, 3.233, 14.25)


def test_handbook_kind_is_the_handbook_estimate_at_its_own_flow_split(kang):
    d = design_from_dict(_handbook_dict(kang))
    k = d.losses
    assert k.kind == "handbook" and (k.compression_velocity, k.rebound_velocity) == (2.5, 1.33)
    comp = handbook_loss_coefficients(d, 2.5, "compression")
    assert k.orifice_compression == comp.paths["orifice"].total
    # rebound: the estimate at the flow split these very coefficients give reproduces them
    reb = handbook_loss_coefficients(d, 1.33, "rebound")
    assert reb.paths["orifice"].total == pytest.approx(k.orifice_rebound, rel=1e-9)
    assert reb.paths["bypass"].total == pytest.approx(k.bypass_rebound, rel=1e-9)
    q_o, q_b = flow_split(d, -1.33)
    assert reb.paths["orifice"].flow_rate == pytest.approx(abs(float(q_o)))
    assert reb.paths["bypass"].flow_rate == pytest.approx(abs(float(q_b)))


def test_handbook_losses_follow_the_geometry(kang):
    d = design_from_dict(_handbook_dict(kang))
    wide = d.updated({"geometry.orifice_gap": 3.0e-3})
    assert wide.losses.orifice_compression != d.losses.orifice_compression
    data = _handbook_dict(kang)
    data["geometry"]["orifice_gap"] = "3 mm"
    assert design_from_dict(data).losses == wide.losses
    # and the fluid: a thicker fluid, a lower gap Reynolds number, other coefficients
    thick = d.updated({"fluid.plastic_viscosity": 0.6})
    assert thick.losses.orifice_compression != d.losses.orifice_compression


def test_handbook_losses_are_cached(kang):
    d = design_from_dict(_handbook_dict(kang))
    assert handbook_losses(d) is handbook_losses(d) is d.losses


def test_round_trip_and_speeds(kang):
    d = design_from_dict(
        _handbook_dict(kang, compression_velocity="2 m/s", rebound_velocity="1 m/s")
    )
    assert (d.losses.compression_velocity, d.losses.rebound_velocity) == (2.0, 1.0)
    again = design_from_dict(design_to_dict(d)).losses
    # the written geometry reads back within 1e-16 (mm text), the fixed point to 1e-10
    for name in ("orifice_compression", "orifice_rebound", "bypass_rebound"):
        assert getattr(again, name) == pytest.approx(getattr(d.losses, name), rel=1e-9)
    assert again.kind == "handbook"
    assert design_to_dict(d)["losses"]["kind"] == "handbook"


def test_numbers_with_handbook_are_an_error_and_a_given_number_takes_over(kang):
    with pytest.raises(DesignError, match=r"losses\.orifice_compression.*handbook"):
        design_from_dict(_handbook_dict(kang, orifice_compression=2.0))
    with pytest.raises(DesignError, match="losses.kind"):
        design_from_dict(_handbook_dict(kang) | {"losses": {"kind": "cfd"}})
    d = design_from_dict(_handbook_dict(kang))
    fixed = d.updated({"losses.orifice_compression": 2.0})
    assert fixed.losses.kind == "numbers" and fixed.losses.orifice_compression == 2.0
    assert fixed.losses.orifice_rebound == d.losses.orifice_rebound
    moved = fixed.updated({"geometry.orifice_gap": 3.0e-3})
    assert moved.losses.orifice_compression == 2.0


def test_model_runs_on_handbook_losses(kang):
    d = design_from_dict(_handbook_dict(kang))
    import mrshock

    f = mrshock.damping_force(d, np.array([-1.0, 1.0, 2.0]), 1.0)
    assert np.all(np.isfinite(f)) and f[0] < 0 < f[1] < f[2]
