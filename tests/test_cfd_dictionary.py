"""The OpenFOAM dictionary writer and the case files built with it (no OpenFOAM needed)."""

from __future__ import annotations

import re

import pytest

import mrshock
from mrshock.cfd import foam
from mrshock.cfd.case import system_files, valve_case
from mrshock.cfd.dictionary import foam_file
from mrshock.cfd.settings import cfd_settings

EXPECTED = """FoamFile
{
    version         2.0;
    format          ascii;
    class           dictionary;
    location        "system";
    object          demo;
}

application     simpleFoam;
endTime         3000;
tolerance       1e-09;
nu              8.26446281e-05;
log             false;
fields          (p);
Ubar            (2.5 0 0);
"(U|k|epsilon)"
{
    solver          smoothSolver;
    relTol          0.1;
}

vertices
(
    (0 0.0005 -2.18e-05)
    (0.1 0.0005 2.18e-05)
);

edges
(
);

boundary
(
    inlet
    {
        type            patch;
        faces
        (
            (0 1 5 4)
        );
    }
);

mergePatchPairs
(
);

stopAtWriteNow;
"""


def test_foam_file_writes_the_openfoam_format():
    """Header, padded keywords, sub-dictionaries, lists (of tuples, of named dictionaries, empty),
    inline tuples, booleans, 9 significant digits, quoted keys as given, a bare keyword."""
    text = foam_file(
        "dictionary",
        "demo",
        {
            "application": "simpleFoam",
            "endTime": 3000,
            "tolerance": 1e-9,
            "nu": 0.29 / 3509.0,
            "log": False,
            "fields": ("p",),
            "Ubar": (2.5, 0, 0),
            '"(U|k|epsilon)"': {"solver": "smoothSolver", "relTol": 0.1},
            "vertices": [(0, 0.0005, -2.18e-5), (0.1, 0.0005, 2.18e-5)],
            "edges": [],
            "boundary": [{"inlet": {"type": "patch", "faces": [(0, 1, 5, 4)]}}],
            "mergePatchPairs": [],
            "stopAtWriteNow": None,
        },
        location="system",
    )
    assert text == EXPECTED


def test_foam_file_braces_and_semicolons_balance():
    text = foam_file("dictionary", "d", {"a": {"b": {"c": [{"d": {"e": (1, (2, 3))}}]}}})
    assert text.count("{") == text.count("}")
    assert text.count("(") == text.count(")")
    assert "e               (1 (2 3));" in text


def test_valve_case_files_and_patches():
    """The rebound case with its recoil valve: every file, one boundary condition per patch of
    the mesh in each field, the strut moving at the stroke speed, the relaxation of rebound."""
    d = mrshock.designs.kang2021()
    settings = cfd_settings(d).updated(recoil_valve_lift=1.1e-3)
    case = valve_case(d, settings, "rebound", 1.33)
    assert set(case.files) == {
        "system/blockMeshDict",
        "system/controlDict",
        "system/fvSchemes",
        "system/fvSolution",
        "constant/transportProperties",
        "constant/turbulenceProperties",
        "constant/fvOptions",
        "0/U",
        "0/p",
        "0/k",
        "0/epsilon",
        "0/nut",
    }
    patches = case.layout.patch_names()
    assert {"inlet", "outlet", "strut", "front", "back"} <= set(patches)
    mesh = case.files["system/blockMeshDict"]
    for name in patches:
        assert re.search(rf"^    {name}\n    {{", mesh, re.M)
        for field in ("U", "p", "k", "epsilon", "nut"):
            assert re.search(rf"^    {name}\n    {{", case.files[f"0/{field}"], re.M)
    strut = re.search(r"strut\n    \{\n([^}]*)\}", case.files["0/U"]).group(1)
    assert "uniform (1.33 0 0)" in strut
    # with a recoil valve rebound settles relaxed as compression (0.8, 0.7); through the open
    # bypass only at 0.5 (cfd.case.relaxation)
    assert re.search(r"^        U\s+0.8;", case.files["system/fvSolution"], re.M)
    open_bypass = valve_case(d, cfd_settings(d), "rebound", 1.33)
    assert re.search(r"^        U\s+0.5;", open_bypass.files["system/fvSolution"], re.M)
    assert "laminar_bypass" in case.files["constant/fvOptions"]
    # Eq 5: all of Q = A_p |s_dot| enters as the uniform inflow
    assert case.flow_rate == pytest.approx(d.geometry.piston_area * 1.33, rel=1e-12)


def test_request_stop_rewrites_the_written_control_dict(tmp_path):
    """The settling criterion stops a run by editing ``stopAt`` in the controlDict the writer
    made; the run re-reads it only when it was written ``runTimeModifiable true``."""
    files = system_files(3000, 2000, True, 8e-5, monitor_zone="orifice")
    control = tmp_path / "system" / "controlDict"
    control.parent.mkdir()
    control.write_text(files["system/controlDict"])
    assert re.search(r"^runTimeModifiable\s+true;", control.read_text(), re.M)
    foam.request_stop(tmp_path)
    text = control.read_text()
    assert re.search(r"^stopAt\s+writeNow;", text, re.M)
    assert "endTime" in text and text.count("stopAt") == 1
