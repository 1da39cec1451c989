"""End to end on the shipped examples (made by the drop simulator and its sensor model):
the script reproduces them, ``analyze`` and ``fit`` run on them with physically sound results.

The examples' fluid is the paper's §4.2 estimate (mu = 0.2882 Pa s, tau_0 = 230.3 Pa); the built-in
design has 0.290 Pa s and 166.3 Pa, so fitting from it must recover the examples' values.
"""

from __future__ import annotations

import importlib.util
import tomllib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import mrshock
from mrshock.analysis import read_trace
from mrshock.cli import main
from mrshock.identification import identify

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _script():
    spec = importlib.util.spec_from_file_location("make_traces", EXAMPLES / "make_traces.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_examples_are_small_and_reproduced_by_the_script(tmp_path, monkeypatch):
    script = _script()
    files = sorted(EXAMPLES.glob("drop_*.csv"))
    assert [f.stem for f in files] == sorted(script.CASES)
    assert sum(f.stat().st_size for f in EXAMPLES.iterdir()) < 2e6
    one = dict(list(script.CASES.items())[2:3])  # 1538 J at 0 A
    monkeypatch.setattr(script, "CASES", one)
    script.main(tmp_path)
    name = next(iter(one))
    new = pd.read_csv(tmp_path / f"{name}.csv")
    old = pd.read_csv(EXAMPLES / f"{name}.csv")
    assert list(new.columns) == list(old.columns) and len(new) == len(old)
    # Same seeds and cases; the simulator may be refined after the files were made, so allow
    # an RMS difference of 3 % of each signal's range (a wrong case or energy is far off).
    for col in new.columns[1:]:
        span = np.ptp(old[col]) or 1.0
        assert np.sqrt(np.mean((new[col] - old[col]) ** 2)) < 0.03 * span, col
    np.testing.assert_array_equal(new["time [s]"], old["time [s]"])
    meta_new = tomllib.loads((tmp_path / f"{name}.toml").read_text())["meta"]
    meta_old = tomllib.loads((EXAMPLES / f"{name}.toml").read_text())["meta"]
    assert meta_new.keys() == meta_old.keys()
    for key in meta_new:
        assert float(meta_new[key].split()[0]) == pytest.approx(
            float(meta_old[key].split()[0]), rel=1e-3
        ), key


def test_analyze_examples(tmp_path):
    out = tmp_path / "an"
    assert main(["analyze", *map(str, sorted(EXAMPLES.glob("drop_*.csv"))), "--out", str(out)]) == 0
    t2 = pd.read_csv(out / "table2.csv")
    t3 = pd.read_csv(out / "table3.csv")
    # Table 2: the three energies at 0 A; Table 3 (as the paper's): 1538 J at 0, 0.5, 1, 1.5 A.
    assert len(t2) == 3 and t3["Input current [A]"].tolist() == [0.0, 0.5, 1.0, 1.5]
    np.testing.assert_allclose(sorted(t2["Impact energy [J]"]), [456.7, 937.5, 1538.0], rtol=1e-6)
    # The examples' pressure is exact slit flow with k_oc = 2.5 (make_traces.py), the model's
    # Table 1's 2.779: the total model is still far closer than the major-only one (the paper's
    # finding), and it over-predicts the dissipated energy (its minor loss is 11 % too high).
    assert (t3["RMS error, dP_total [kPa]"] < 0.2 * t3["RMS error, dP_maj [kPa]"]).all()
    assert (t3["Relative error, dP_total [%]"] < 5).all()
    assert (t3["Relative error, dP_maj [%]"] > 25).all()
    assert (t3["Dissipated energy, dP_total [J]"] > t3["Dissipated energy, experiment [J]"]).all()
    # Energy: the pressure drop dissipates less than the impact energy (gas, tire, friction).
    assert (t2["Dissipated energy, experiment [J]"] < t2["Impact energy [J]"]).all()


def test_fit_examples_recovers_the_fluid(kang):
    """The examples are made with another model (exact slit flow, k_oc = 2.5, 0.5 ms lag). With
    k_oc fitted too (the default where the minor loss matters), mu, tau_0 and k_oc come back and
    both intervals cover the truth; fitting mu and tau_0 alone moves them and the fit says so
    (structured residuals)."""
    traces = [read_trace(p) for p in sorted(EXAMPLES.glob("drop_*_0A.csv"))]
    truth = {"mu": 0.2882, "tau0": 230.3, "k_oc": 2.5}
    res = identify(kang, traces, params=["mu", "tau0", "k_oc"], bootstrap=40)
    assert res.values["mu"] == pytest.approx(truth["mu"], rel=0.02)
    assert res.values["tau0"] == pytest.approx(truth["tau0"], rel=0.1)
    assert res.values["k_oc"] == pytest.approx(truth["k_oc"], rel=0.02)
    # the interval that claims to include model error (hull of the Jacobian and the bootstrap
    # intervals) covers the truth; the bootstrap alone does not claim to (on these examples its
    # tau_0 interval ends at 225.5 Pa, below the 230.3 Pa truth; over 20 repeats it covered the
    # truth 17 / 6 / 15 times for mu / tau_0 / k_oc, the hull 20 / 20 / 20)
    for p, x in truth.items():
        assert res.ci[p][0] < x < res.ci[p][1], p
        assert res.ci_model[p][0] < x < res.ci_model[p][1], p
    assert isinstance(kang.updated(res.design_changes()), mrshock.Design)
    two = identify(kang, traces, params=["mu", "tau0"])
    assert abs(two.values["mu"] / truth["mu"] - 1) > 0.05
    assert any(f[1] == "residual-structure" for f in two.findings)


@pytest.mark.slow
def test_rig_fit_says_friction_holds_model_error(tmp_path, capsys):
    """The examples' pressure comes from another model (exact slit flow, 0.5 ms lag) than the
    simulator's: the rig fit's friction, fitted to the stroke alone and to the pressure drop
    alone, disagrees, and ``fit`` says that the joint value holds model error (warning)."""
    out, rig_out = tmp_path / "f.toml", tmp_path / "r.toml"
    args = ["fit", str(EXAMPLES / "drop_1538J_0A.csv"), "--params", "mu,tau0,k_oc,rig.friction"]
    code = main([*args, "--out", str(out), "--rig-out", str(rig_out)])
    captured = capsys.readouterr()
    assert code == 0
    assert "fitted to the stroke alone: rig.friction = " in captured.out
    assert "rig-model-error" in captured.err + captured.out


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured 127.6 N for the true 50 N: the examples' pressure comes from another model "
    "(exact slit flow, 0.5 ms lag), and the rig fit puts that model error into the friction, "
    "a force 0.5 % of the strut's (the stroke alone gives 122.8 N, the pressure drop alone 170.1 N: "
    "test_rig_fit_says_friction_holds_model_error)",
)
def test_fit_cli_design_then_rig(tmp_path, capsys):
    """``fit`` with design and rig fields: the examples were simulated with the built-in rig's
    50 N friction, which the rig fit (on the fitted design, k_oc fitted too) finds within 5 %."""
    out, rig_out = tmp_path / "f.toml", tmp_path / "r.toml"
    code = main(
        [
            "fit",
            str(EXAMPLES / "drop_1538J_0A.csv"),
            "--params",
            "mu,tau0,k_oc,rig.friction",
            "--out",
            str(out),
            "--rig-out",
            str(rig_out),
        ]
    )
    assert code == 0
    assert "rig.friction = " in capsys.readouterr().out
    from mrshock.droptest import load_rig

    assert load_rig(rig_out).friction == pytest.approx(50.0, rel=0.05)
    assert mrshock.load_design(out).fluid.plastic_viscosity == pytest.approx(0.2882, rel=0.01)
