"""The README's example script runs (shortened) and draws its plot."""

from __future__ import annotations

import pathlib
import subprocess
import sys

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "slip_sweep.py"


def test_the_slip_sweep_example_runs_and_plots(tmp_path):
    png = tmp_path / "sweep.png"
    out = subprocess.run(
        [sys.executable, str(EXAMPLE), "--slips", "0.1,0.5", "--settle", "0.03",
         "--duration", "0.05", "--out", str(png)],
        capture_output=True, text=True, timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = [l for l in out.stdout.splitlines() if l.startswith("slip")]
    assert len(lines) == 2
