"""Nothing the user has is overwritten or lost: output checks before the work, --force, staged
folders, the last-resort handler's log, provenance, numbers without float noise."""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import shutil
import stat
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

import mrshock
from mrshock._files import output_file, output_folder, staged_folder
from mrshock._format import plain_number
from mrshock.cli import main
from mrshock.errors import InputError
from mrshock.provenance import file_sha256, provenance

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "drop_1538J_0A.csv"
needs_example = pytest.mark.skipif(not EXAMPLE.exists(), reason="examples/ traces absent")


def run(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    return code, out.out, out.err


def assert_refused(code, err, *words):
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("error: ") and "Traceback" not in err, err
    for w in words:
        assert w in err, err


def same_design(a, b, *sections):
    """The sections of two designs agree as shown (to float noise, :func:`plain_values`)."""
    from mrshock._format import plain_values
    from mrshock.design import design_to_dict

    da, db = plain_values(design_to_dict(a)), plain_values(design_to_dict(b))
    return all(da[s] == db[s] for s in sections)


def digest(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@pytest.fixture
def my_design(tmp_path):
    path = tmp_path / "my.toml"
    path.write_text(mrshock.design.template(), encoding="utf-8")
    return path


# --- nothing overwritten without --force --------------------------------------------------


def test_losses_write_design_over_the_input_design(capsys, tmp_path, my_design):
    before = digest(my_design)
    code, _, err = run(
        capsys, "losses", my_design, "--write-design", my_design, "--out", tmp_path / "o"
    )
    assert_refused(code, err, "--write-design", "input file")
    assert digest(my_design) == before and not (tmp_path / "o").exists()
    code, _, _ = run(
        capsys, "losses", my_design, "--write-design", my_design, "--out", tmp_path / "o", "--force"
    )
    assert code == 0 and digest(my_design) != before
    assert same_design(mrshock.load_design(my_design), mrshock.designs.kang2021(), "geometry")


def test_losses_json_is_not_overwritten(capsys, tmp_path):
    (tmp_path / "losses.json").write_text("{}")
    code, _, err = run(capsys, "losses", "kang2021", "--out", tmp_path)
    assert_refused(code, err, "losses.json", "--force")
    assert (tmp_path / "losses.json").read_text() == "{}"


@needs_example
def test_fit_out_over_the_input_design(capsys, my_design):
    before = digest(my_design)
    code, _, err = run(capsys, "fit", EXAMPLE, "--design", my_design, "--out", my_design)
    assert_refused(code, err, "--out", "input file")
    assert digest(my_design) == before


@needs_example
@pytest.mark.parametrize("existing", ["notes.json", "notes.residuals.png", "notes.toml"])
def test_fit_checks_every_file_it_would_write(capsys, tmp_path, existing):
    (tmp_path / existing).write_text("mine")
    code, _, err = run(capsys, "fit", EXAMPLE, "--out", tmp_path / "notes.toml")
    assert_refused(code, err, existing, "--force")
    assert (tmp_path / existing).read_text() == "mine"


@needs_example
def test_fit_creates_the_output_folder(capsys, tmp_path):
    out = tmp_path / "newdir" / "x.toml"
    code, _, err = run(capsys, "fit", EXAMPLE, "--params", "mu", "--out", out)
    assert code == 0, err
    assert {p.name for p in out.parent.iterdir()} == {"x.toml", "x.json", "x.residuals.png"}
    assert mrshock.load_design(out).fluid.plastic_viscosity > 0


@needs_example
@pytest.mark.parametrize("params", ["nu", "rig.colour"])
def test_fit_refused_leaves_no_output_folder(capsys, tmp_path, params):
    """A parameter refused after the output checks left --out's new folder made, empty."""
    out = tmp_path / "new" / "fitted.toml"
    outs = ["--out", out, "--rig-out", tmp_path / "new" / "rig.toml"]
    code, _, err = run(capsys, "fit", EXAMPLE, "--params", params, *outs)
    assert_refused(code, err, "--params")
    assert not out.parent.exists()


def test_drop_over_an_existing_trace(capsys, tmp_path):
    (tmp_path / "trace.csv").write_text("mine")
    args = ["drop", "kang2021", "--sink-speed", "2", "--duration", "0.2", "--out", tmp_path]
    code, _, err = run(capsys, *args)
    assert_refused(code, err, "trace.csv", "--force")
    assert (tmp_path / "trace.csv").read_text() == "mine"
    code, _, _ = run(capsys, *args, "--force")
    assert code == 0 and (tmp_path / "trace.csv").read_text().startswith("time")
    rec = json.loads((tmp_path / "summary.json").read_text())["provenance"]
    assert rec["command"].startswith("mrshock drop kang2021") and rec["inputs"]["rig"]


def test_drop_batch_over_an_existing_summary(capsys, tmp_path):
    (tmp_path / "summary.csv").write_text("mine")
    code, _, err = run(
        capsys, "drop", "kang2021", "--sink-speed", "1,2", "--duration", "0.2", "--out", tmp_path
    )
    assert_refused(code, err, "summary.csv")


@pytest.mark.parametrize(
    "args,words",
    [
        (["drop", "kang2021", "--sink-speed", "2", "--current", "5"], "--current"),
        (["drop", "kang2021", "--sink-speed", "1,2", "--current", "5"], "--current"),
        (["drop", "kang2021", "--sink-speed", "2", "--duration", "-1"], "--duration"),
        (["losses", "kang2021", "--method", "handbook", "--velocity", "nan"], "--velocity"),
        (["losses", "kang2021", "--method", "handbook", "--velocity", "-1"], "--velocity"),
    ],
)
def test_refused_input_leaves_no_output_folder(capsys, tmp_path, args, words):
    """Input refused by the solver's own checks leaves nothing behind: drop and losses created
    their (empty) output folder before them; losses took a negative --velocity as its size."""
    out = tmp_path / "new" / "out"
    code, _, err = run(capsys, *args, "--out", out)
    assert_refused(code, err, words)
    assert not (tmp_path / "new").exists()


@pytest.mark.parametrize("command", [["report"], ["analyze", EXAMPLE]])
def test_report_and_analysis_refuse_a_folder_with_files(capsys, tmp_path, command):
    (tmp_path / "notes.txt").write_text("mine")
    code, _, err = run(capsys, *command, "--out", tmp_path)
    assert_refused(code, err, "--out", "--force")
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


@pytest.mark.parametrize("option,name", [("--plot", "B.png"), ("--json", "r.json")])
def test_field_outputs_not_overwritten(capsys, tmp_path, option, name, monkeypatch):
    (tmp_path / name).write_text("mine")
    _no_solve(monkeypatch)
    code, _, err = run(capsys, "field", "kang2021", option, tmp_path / name)
    assert_refused(code, err, option, "--force")


# --- output paths checked before the work -------------------------------------------------


def _no_solve(monkeypatch):
    """Make the magnetostatic solve fail loudly: a refusal must come before it."""
    import mrshock.magnetics as magnetics

    def solve(*args, **kwargs):
        raise AssertionError("the solve ran before the output paths were checked")

    monkeypatch.setattr(magnetics, "field_curve", solve)


@pytest.mark.parametrize(
    "option,value,words",
    [
        ("--plot", "B.xyz", ["--plot", ".png"]),
        ("--json", "/proc/x.json", ["--json", "/proc"]),
        ("--json", "r.txt", ["--json", ".json"]),
        ("--write-design", "d.json", ["--write-design", ".toml"]),
    ],
)
def test_field_paths_refused_before_the_solve(capsys, monkeypatch, tmp_path, option, value, words):
    monkeypatch.chdir(tmp_path)
    _no_solve(monkeypatch)
    code, _, err = run(capsys, "field", "kang2021", option, value)
    assert_refused(code, err, *words)


@pytest.mark.parametrize(
    "command",
    [
        ["report"],
        ["drop", "kang2021", "--sink-speed", "2"],
        ["explore", "kang2021", "--vary", "geometry.orifice_gap=2,2.45 mm"],
        ["losses", "kang2021"],
        ["analyze", EXAMPLE],
    ],
    ids=lambda c: c[0],
)
@pytest.mark.parametrize("where", ["a file", "/proc", "/sys", "below a file"])
def test_output_folder_checked_first(capsys, tmp_path, command, where):
    blocker = tmp_path / "blocker.txt"
    blocker.write_text("mine")
    out = {
        "a file": blocker,
        "/proc": "/proc/mrshock-out",
        "/sys": "/sys/mrshock-out",
        "below a file": blocker / "out",
    }[where]
    code, _, err = run(capsys, *command, "--out", out)
    assert_refused(code, err, "--out")
    assert blocker.read_text() == "mine"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_unwritable_folder_is_refused(capsys, tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        code, _, err = run(capsys, "drop", "kang2021", "--sink-speed", "2", "--out", locked / "o")
        assert_refused(code, err, "writable")
    finally:
        locked.chmod(stat.S_IRWXU)


def test_unwritable_folder_is_refused_whoever_runs(capsys, tmp_path, monkeypatch):
    """The same refusal where the permission bits cannot stop root: os.access says no."""
    import mrshock._files as files

    monkeypatch.setattr(files.os, "access", lambda path, mode: False)
    code, _, err = run(capsys, "drop", "kang2021", "--sink-speed", "2", "--out", tmp_path / "o")
    assert_refused(code, err, "--out", "writable folder")
    assert not (tmp_path / "o").exists()


def test_output_helpers(tmp_path):
    f = tmp_path / "a" / "b" / "x.toml"
    assert output_file(f, "--out") == f and f.parent.is_dir()
    f.write_text("x")
    with pytest.raises(InputError, match="--force"):
        output_file(f, "--out")
    assert output_file(f, "--out", force=True) == f
    with pytest.raises(InputError, match="a file name"):
        output_file(tmp_path, "--out")
    with pytest.raises(InputError, match="ending in .png"):
        output_file(tmp_path / "p.xyz", "--plot", suffixes=(".png",))
    assert output_folder(tmp_path / "new", "--out") == tmp_path / "new"
    with pytest.raises(InputError, match="x.toml"):
        output_folder(f.parent, "--out", names=["x.toml", "y.toml"])
    assert output_folder(f.parent, "--out", names=["y.toml"]) == f.parent


# --- a half-written folder never looks done ------------------------------------------------


def test_staged_folder_leaves_nothing_on_failure(tmp_path):
    out = tmp_path / "result"
    with pytest.raises(RuntimeError), staged_folder(out) as tmp:
        (tmp / "summary.json").write_text("{}")
        raise RuntimeError("half way")
    assert list(tmp_path.iterdir()) == []
    out.mkdir()
    (out / "summary.json").write_text("old")
    (out / "mine.txt").write_text("mine")
    with pytest.raises(RuntimeError), staged_folder(out) as tmp:
        (tmp / "summary.json").write_text("new")
        raise RuntimeError("half way")
    assert (out / "summary.json").read_text() == "old"
    with staged_folder(out) as tmp:
        (tmp / "summary.json").write_text("new")
    assert (out / "summary.json").read_text() == "new" and (out / "mine.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result"]


def test_staged_folder_in_a_read_only_parent(tmp_path, monkeypatch):
    """An existing writable folder whose parent refuses new entries: staged inside it."""
    import tempfile

    import mrshock._files as files

    out = tmp_path / "result"
    out.mkdir()
    real = tempfile.mkdtemp

    def mkdtemp(prefix, dir):
        if Path(dir) == tmp_path:
            raise PermissionError(13, "Permission denied", str(dir))
        return real(prefix=prefix, dir=dir)

    monkeypatch.setattr(files.tempfile, "mkdtemp", mkdtemp)
    with staged_folder(out) as tmp:
        assert tmp.parent == out
        (tmp / "summary.json").write_text("new")
    assert [p.name for p in out.iterdir()] == ["summary.json"]


def test_report_failing_half_way_leaves_no_folder(tmp_path, kang):
    from mrshock.report import core, write_report

    def broken(design, out):
        raise RuntimeError("section failed")

    out = tmp_path / "report"
    with pytest.raises(RuntimeError, match="section failed"):
        write_report(kang, out, sections=[core.design_section, core.curves_section, broken])
    assert list(tmp_path.iterdir()) == []


@needs_example
def test_analysis_failing_half_way_leaves_no_folder(capsys, tmp_path, monkeypatch):
    import mrshock.analysis.report as analysis_report

    real = analysis_report.write_analysis

    def half(comparisons, out_dir, *args, **kwargs):
        real(comparisons, out_dir, *args, **kwargs)
        raise OSError("disk full")

    monkeypatch.setattr(analysis_report, "write_analysis", half)
    monkeypatch.setenv("MRSHOCK_CACHE_DIR", str(tmp_path / "cache"))
    code, _, err = run(capsys, "analyze", EXAMPLE, "--out", tmp_path / "a")
    assert code == 1 and "OSError" in err and "disk full" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache"]


# --- the last-resort handler ---------------------------------------------------------------


def test_unexpected_error_is_one_line_with_a_log(capsys, tmp_path, monkeypatch):
    import mrshock.checks as checks

    def boom(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(checks, "check_design", boom)
    monkeypatch.setenv("MRSHOCK_CACHE_DIR", str(tmp_path / "cache"))
    code, out, err = run(capsys, "check", "kang2021")
    assert code == 1 and out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "ZeroDivisionError" in err and "mrshock check" in err
    log = Path(re.search(r"traceback in (\S+)\)", err).group(1))
    assert log.parent == tmp_path / "cache" / "logs"
    text = log.read_text()
    assert "Traceback (most recent call last)" in text and "float division by zero" in text


def test_unexpected_error_log_goes_to_the_output_folder(capsys, tmp_path, monkeypatch):
    import mrshock.report as report

    def boom(*args, **kwargs):
        raise KeyError("pressure_drop")

    monkeypatch.setattr(report, "write_report", boom)
    monkeypatch.setenv("MRSHOCK_CACHE_DIR", str(tmp_path / "cache"))
    out = tmp_path / "out"
    out.mkdir()
    code, _, err = run(capsys, "report", "--out", out)
    assert code == 1 and "KeyError" in err
    (log,) = out.iterdir()
    assert log.name.startswith("mrshock-error-") and "KeyError" in log.read_text()


# --- provenance and number formatting ------------------------------------------------------


def test_provenance_record(tmp_path, my_design):
    rec = provenance({"design": my_design, "rig": "kang2021"}, argv=["/x/bin/mrshock", "report"])
    assert rec["mrshock_version"] == mrshock.__version__
    assert rec["command"] == "mrshock report"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\+00:00", rec["date"])
    (d,) = rec["inputs"]["design"]
    assert d["sha256"] == hashlib.sha256(my_design.read_bytes()).hexdigest()
    assert d["path"] == str(my_design.resolve())
    assert rec["inputs"]["rig"] == [{"builtin": "kang2021"}]
    assert file_sha256(my_design) == d["sha256"]


def test_report_carries_provenance_and_a_sorted_speed_table(capsys, tmp_path, my_design):
    code, _, err = run(capsys, "report", my_design, "--out", tmp_path / "r")
    assert code == 0, err
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    rec = summary["provenance"]
    assert rec["inputs"]["design"][0]["sha256"] == digest(my_design)
    assert rec["command"].startswith("mrshock") and rec["mrshock_version"] == mrshock.__version__
    html = (tmp_path / "r" / "report.html").read_text()
    assert digest(my_design) in html
    speeds = [float(k.split()[0]) for k in summary["Curves"]["pressure_drop_kPa"]]
    assert speeds == sorted(speeds) and len(speeds) == 7
    table = html.split("Pressure drop [kPa] / damping force [kN]")[1]
    rows = re.findall(r"<tr><td class=\"l\">([-0-9.]+)</td>", table)
    assert [float(r) for r in rows] == sorted(speeds)
    assert not re.search(r"\d\.\d{9,}", html.split("<img")[0])  # no float noise in the tables


def test_written_design_carries_provenance_and_reads_back(capsys, tmp_path, my_design):
    new = tmp_path / "new.toml"
    code, _, _ = run(capsys, "losses", my_design, "--write-design", new, "--out", tmp_path / "o")
    assert code == 0
    text = new.read_text()
    assert text.startswith("# made by mrshock") and digest(my_design) in text
    assert same_design(mrshock.load_design(new), mrshock.load_design(my_design), "geometry")
    assert "provenance" in json.loads((tmp_path / "o" / "losses.json").read_text())


def test_design_show_without_float_noise(capsys):
    code, out, _ = run(capsys, "design", "show", "kang2021")
    assert code == 0 and 'orifice_diameter = "43.75 mm"' in out
    assert not re.search(r"\d\.\d*0{6,}\d", out) and not re.search(r"\d\.\d*9{6,}\d", out)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_plain_number_is_short_and_the_same_number(x):
    text = plain_number(x)
    assert abs(float(text) - x) <= 4 * math.ulp(x)
    assert len(text) <= len(repr(x))


def test_plain_number_drops_conversion_noise():
    assert plain_number(0.04375 * 1000) == "43.75"
    assert plain_number(1 / 3) == repr(1 / 3)


# --- the CFD runner closes what it opens ---------------------------------------------------


@pytest.mark.skipif(shutil.which("sh") is None, reason="needs a POSIX shell")
def test_openfoam_runner_closes_its_pipe(tmp_path, monkeypatch):
    """Today: `warning: unclosed file <_io.TextIOWrapper ...>` per run (the Popen stdout pipe)."""
    import gc
    import warnings

    from mrshock.cfd import foam

    exe = tmp_path / "fakeFoam"
    exe.write_text("#!/bin/sh\necho 'Time = 1'\necho done\n")
    exe.chmod(exe.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setattr(foam, "require", lambda name: str(exe))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        log = foam.run(tmp_path, "fakeFoam", progress=lambda done, total: None)
        gc.collect()
    assert "done" in log.read_text()
    unclosed = [str(w.message) for w in caught if issubclass(w.category, ResourceWarning)]
    assert not unclosed, unclosed


def test_plain_values_for_display_only():
    from mrshock._format import plain_values

    shown = plain_values({"g": {"d": "43.75000000000001 mm", "poles": ["5.5 mm"]}, "k": 0.1 + 0.2})
    assert shown == {"g": {"d": "43.75 mm", "poles": ["5.5 mm"]}, "k": 0.3}
    assert plain_values({"name": "kang2021 v1.2.3", "n": 4}) == {"name": "kang2021 v1.2.3", "n": 4}
