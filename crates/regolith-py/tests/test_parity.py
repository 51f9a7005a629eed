"""Python and the CLI give the same runs; thread counts give the same bits."""

from __future__ import annotations

import subprocess

import numpy as np

import regolith
from conftest import BED, WHEEL


def cli_run(cli, name, sets, out):
    args = [str(cli), "run", name, "-q", "--threads", "1", "--out", str(out)]
    for k, v in sets.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, check=True, capture_output=True)


def test_python_and_cli_write_the_same_timeseries(cli, tmp_path):
    for name, sets in [("bed", BED), ("wheel", WHEEL), ("pendulum", {"duration": 0.02})]:
        cli_run(cli, name, sets, tmp_path / f"cli-{name}")
        sim = regolith.Sim(regolith.Scenario.builtin(name, sets), out=str(tmp_path / f"py-{name}"))
        sim.step(50)  # stepping in pieces changes nothing
        sim.run()
        a = (tmp_path / f"cli-{name}" / "timeseries.csv").read_bytes()
        b = (tmp_path / f"py-{name}" / "timeseries.csv").read_bytes()
        assert a == b, name
        assert a.count(b"\n") > 3, name
        assert sim.run_dir == str(tmp_path / f"py-{name}")


def test_sim_run_with_out_writes_the_cli_run_directory(cli, tmp_path):
    sim = regolith.Sim(regolith.Scenario.builtin("bed", BED))
    summary = sim.run(out=str(tmp_path / "py"))
    cli_run(cli, "bed", BED, tmp_path / "cli")
    for f in ["timeseries.csv", "scenario.toml"]:
        assert (tmp_path / "py" / f).read_bytes() == (tmp_path / "cli" / f).read_bytes(), f
    assert summary["steps"] == 200 and summary["scenario"] == "bed"


def test_history_is_the_timeseries(tmp_path):
    sim = regolith.Sim(regolith.Scenario.builtin("bed", BED), out=str(tmp_path / "r"))
    sim.run()
    h = sim.history()
    table = np.genfromtxt(tmp_path / "r" / "timeseries.csv", delimiter=",", names=True)
    assert list(h) == list(table.dtype.names)
    for c in h:
        np.testing.assert_array_equal(h[c], table[c])


def test_thread_counts_give_the_same_bits():
    runs = []
    for threads in (1, 2):
        sim = regolith.Sim(regolith.Scenario.builtin("wheel", WHEEL), threads=threads)
        sim.run()
        runs.append((sim.positions(), sim.history()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    for c in runs[0][1]:
        np.testing.assert_array_equal(runs[0][1][c], runs[1][1][c])
