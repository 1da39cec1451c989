"""The benchmarks' shared timing helper (bench/_common.py): one best_of, with the clock named."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

BENCH = Path(__file__).resolve().parent.parent / "bench"


def _common():
    spec = importlib.util.spec_from_file_location("_common", BENCH / "_common.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_best_of_is_the_fastest_run_per_call_on_the_given_clock():
    """Runs of 3 calls on a clock that advances 5, 2, 9 units per run: best 2/3 per call, and
    the last call's result."""
    ticks = iter([0.0, 5.0, 10.0, 12.0, 20.0, 29.0])
    calls = []
    seconds, out = _common().best_of(
        lambda: calls.append(1) or len(calls), 3, 3, lambda: next(ticks)
    )
    assert seconds == 2.0 / 3 and out == 9 and len(calls) == 9


def test_no_benchmark_has_its_own_timing_loop():
    """The best-of loop lives in bench/_common.py only (it was written three times, with
    different clocks)."""
    own = [
        p.name
        for p in BENCH.glob("bench_*.py")
        if re.search(r"^def (best|best_of)\(", p.read_text(encoding="utf-8"), re.MULTILINE)
    ]
    assert own == []
