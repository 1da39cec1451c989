"""Benchmark of command-line start-up: ``curve``, ``check``, ``losses --method handbook``, ``fit``
(on two synthetic traces, also with ``--bootstrap 0`` to show the refits' share, and the README's
example on the three 0 A drops of examples/).

Each command runs as its own process, warm (file cache, numba cache and bytecode cache filled by a
first run), best of N, wall and CPU time (user + sys of the child: on a shared machine CPU time is
the steadier number). Baseline measured in the same run: ``mrshock --help`` (Python, numpy,
typer), the floor a command cannot go below, and, with ``--baseline-src DIR``, the same commands
with another source tree first on the path (e.g. main's, for before/after).
Bytecode: the children write and read their ``.pyc`` files under a temporary
``PYTHONPYCACHEPREFIX``, even where the environment sets ``PYTHONDONTWRITEBYTECODE`` (an installed
package has its bytecode; without it every run compiles mrshock's source again, 0.06 s of ``fit``).
Aims (issue 14): curve, check, losses --method handbook <= 0.5 s; fit <= 1.5 s.

Run:  .venv/bin/python bench/bench_cli.py [--repeats 5] [--baseline-src ../main/src]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
AIMS = {"curve": 0.5, "check": 0.5, "losses": 0.5, "fit": 1.5, "fit-readme": 1.5}
#: The README's fit example: the three measured-style 0 A drops of examples/.
EXAMPLES = sorted(str(p) for p in (SRC.parent / "examples").glob("drop_*_0A.csv"))


#: The third-party modules ``fit`` imports (typer._adapters: typer parses with pydantic; least_squares
#: runs scipy.optimize's package import; the residual figure is a Figure saved by Agg): a floor
#: that no change in mrshock goes below while it uses these libraries.
FIT_LIBRARIES = (
    "import numpy, typer._adapters, scipy.optimize, scipy.special, tomlkit, matplotlib.figure, "
    "matplotlib.backends.backend_agg"
)
MAIN = "import sys; from mrshock.cli import main; sys.exit(main())"


def run(src, args, repeats, pycache, code=MAIN):
    env = dict(os.environ, PYTHONPATH=str(src), PYTHONPYCACHEPREFIX=str(pycache))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    exe = [sys.executable, "-c", code]
    walls, cpus = [], []
    for _ in range(repeats + 1):  # the first run warms the caches
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        p = subprocess.run([*exe, *args], env=env, capture_output=True, text=True)
        walls.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
        if p.returncode not in (0, 1):
            raise SystemExit(f"{' '.join(args)} failed:\n{p.stderr[-500:]}")
    return min(walls[1:]), min(cpus[1:])


def traces(folder):
    """Two synthetic drop traces (the CLI test's) for ``fit``."""
    import mrshock
    from mrshock.analysis import write_trace
    from mrshock.analysis.synthetic import Noise, StrokeHistory, synthetic_trace
    from mrshock.identification import apply_parameters

    truth = apply_parameters(mrshock.designs.kang2021(), {"mu": 0.2882, "tau0": 230.3})
    paths = []
    for k, (v, i) in enumerate([(1.4, 0.0), (2.4, 0.0)]):
        tr = synthetic_trace(
            truth,
            StrokeHistory(v),
            current=i,
            duration=0.6,
            noise=Noise(2e-4, 1e4, 2.0, 0.3),
            seed=k,
        )
        meta = {"sprung_mass": 230.0, "unsprung_mass": 15.0, "sink_speed": 3.0}
        paths.append(str(write_trace(tr, Path(folder) / f"drop{k}.csv", meta)))
    return paths


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--baseline-src", type=Path, default=None)
    opts = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        files = traces(tmp)
        commands = {
            "help": ["--help"],
            "curve": ["curve", "kang2021"],
            "check": ["check", "kang2021"],
            "losses": [
                "losses",
                "kang2021",
                "--method",
                "handbook",
                "--out",
                f"{tmp}/losses",
                "--force",
            ],
            "fit": ["fit", *files, "--out", f"{tmp}/fitted.toml", "--force"],
            # the same without the 100 bootstrap refits: their share of "fit"
            "fit-noboot": ["fit", *files, "--bootstrap", "0", "--out", f"{tmp}/nb.toml", "--force"],
            "fit-readme": [
                "fit",
                *EXAMPLES,
                "--design",
                "kang2021",
                "--out",
                f"{tmp}/ex.toml",
                "--force",
            ],
        }
        trees = {"this tree": SRC}
        if opts.baseline_src:
            trees["baseline"] = opts.baseline_src.resolve()
        results = {
            (tree, name): run(src, args, opts.repeats, Path(tmp) / "pycache")
            for name, args in commands.items()
            for tree, src in trees.items()
        }
        libraries = run(SRC, [], opts.repeats, Path(tmp) / "pycache", FIT_LIBRARIES)[1]
    print(f"CLI start-up, best of {opts.repeats} warm runs: wall [s] / CPU [s]")
    head = "".join(f"{tree:>22}" for tree in trees)
    print(f"  {'command':<10}{head}{'this / baseline':>18}{'aim':>7}")
    for name in commands:
        cells = "".join(
            f"{results[tree, name][0]:11.3f}{results[tree, name][1]:11.3f}" for tree in trees
        )
        ratio = (
            f"{results['this tree', name][1] / results['baseline', name][1]:17.2f}x"
            if opts.baseline_src
            else " " * 18
        )
        aim = f"{AIMS[name]:6.1f}" if name in AIMS else "      "
        print(f"  {name:<10}{cells}{ratio}{aim}")
    floor = results["this tree", "help"][1]
    print(f"  floor (--help: Python, numpy, typer): {floor:.3f} s CPU; commands above it:")
    for name in AIMS:
        print(f"    {name:<8} +{results['this tree', name][1] - floor:.3f} s CPU")
    print(
        f"  fit's third-party imports alone ({FIT_LIBRARIES[7:]}): {libraries:.3f} s CPU; "
        f"fit +{results['this tree', 'fit'][1] - libraries:.3f} s, "
        f"fit-readme +{results['this tree', 'fit-readme'][1] - libraries:.3f} s above them"
    )


if __name__ == "__main__":
    main()
