"""Issue 14: the drop-test ``fit`` path imports neither scipy.signal (with scipy.stats and
scipy.integrate, 0.6-1.0 s) nor pandas (0.35 s); its filters and CSV reader are numpy's. Nor rich
(0.02-0.04 s) when stderr is not a terminal: the progress spinner is off there anyway."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = sorted(str(p) for p in (Path(__file__).parents[1] / "examples").glob("drop_*_0A.csv"))


def test_drop_test_fit_imports_no_scipy_signal_stats_integrate_pandas_or_rich(tmp_path):
    code = (
        "import sys; from mrshock.cli import main; "
        f"code = main(['fit', *{EXAMPLES!r}, '--design', 'kang2021', '--bootstrap', '5', "
        f"'--out', {str(tmp_path / 'fit.toml')!r}]); "
        "heavy = [m for m in ('scipy.signal', 'scipy.stats', 'scipy.integrate', 'pandas', 'rich') "
        "if m in sys.modules]; print(code, heavy)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.stdout.strip().splitlines()[-1] in ("0 []", "1 []"), proc.stdout + proc.stderr
    assert (tmp_path / "fit.residuals.png").stat().st_size > 0
