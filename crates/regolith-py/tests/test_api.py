"""The API's contract: errors, the GIL, copies, bodies, set points, controllers, batches."""

from __future__ import annotations

import json
import subprocess
import threading
import time

import numpy as np
import pytest

import regolith
from conftest import BED, bed, wheel


def test_a_bad_key_raises_value_error_with_the_cli_message(cli):
    with pytest.raises(ValueError) as e:
        bed().set("material.frction", 0.5)
    out = subprocess.run(
        [str(cli), "run", "bed", "--set", "material.frction=0.5"], capture_output=True, text=True
    )
    assert out.returncode == 2
    assert str(e.value) in out.stderr
    assert "friction" in str(e.value)
    with pytest.raises(ValueError, match="material.friction"):
        bed().set("material.friction", -1.0)
    with pytest.raises(ValueError, match="no built-in scenario"):
        regolith.Scenario.builtin("wheelz")


def test_a_wrong_type_raises_type_error_naming_the_argument():
    sim = regolith.Sim(bed())
    with pytest.raises(TypeError, match="'n'"):
        sim.step("ten")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="'scenario'"):
        regolith.Sim("bed")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="material.friction"):
        bed().set("material.friction", object())
    with pytest.raises(ValueError, match="shape"):
        sim.positions(out=np.zeros((3, 2)))
    with pytest.raises(ValueError, match="n = -5"):
        sim.step(-5)
    with pytest.raises(ValueError, match="threads = -1"):
        regolith.Sim(bed(), threads=-1)
    with pytest.raises(ValueError, match="not a regolith state"):
        regolith.Sim(bed(), state=b"garbage")
    assert sim.step(5) > 0  # still usable


def test_what_cannot_be_had_is_a_value_error_not_a_crash():
    column = regolith.Sim(regolith.Scenario.builtin("column", {"duration": 0.01}))
    column.step(10)
    with pytest.raises(ValueError, match="column kind cannot save its state"):
        column.get_state()
    projectile = regolith.Sim(regolith.Scenario.builtin("projectile", {"duration": 0.002}))
    projectile.run()
    with pytest.raises(ValueError, match="keeps no world"):
        projectile.positions()
    done = regolith.Sim(bed())
    done.run()
    assert done.step(10) == done.time  # stepping a finished run does nothing
    with pytest.raises(ValueError, match="has finished"):
        done.get_state()

    def failing(s):
        raise KeyError("boom")

    sim = regolith.Sim(bed())
    with pytest.raises(KeyError):
        sim.run_until(0.01, failing, every=0.001)
    assert sim.step(5) > 0


def test_the_gil_is_released_while_stepping():
    sim = regolith.Sim(regolith.Scenario.builtin("bed", {"settle_time": 0.5}))
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    sim.step(2000)
    end = time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.05
    assert len(during) > 10, f"{len(during)} ticks in {end - start:.3f} s"


def test_arrays_handed_out_are_copies():
    sim = regolith.Sim(bed())
    sim.step(20)
    p = sim.positions()
    p[:] = 0.0
    assert np.all(sim.positions() != 0.0)
    buf = np.empty_like(p)
    assert sim.positions(out=buf) is buf
    np.testing.assert_array_equal(buf, sim.positions())
    assert sim.ids().tolist() == list(range(len(p)))
    assert sim.radii().shape == (len(p),) and sim.spins().shape == (len(p),)


def test_contacts_balance_the_weight_of_a_settled_bed():
    sim = regolith.Sim(regolith.Scenario.builtin("bed", {"settle_time": 0.4}))
    sim.run()
    c = sim.contacts()
    assert c.dtype == regolith.CONTACT_DTYPE
    np.testing.assert_allclose(c["normal_force"], np.einsum("ij,ij->i", c["force"], c["normal"]))
    walls = c[c["kind"] == "grain_wall"]
    weight = -sim.gravity[1] * sim.masses().sum()
    # At rest the walls carry the whole weight of the grains (Newton's second law, summed).
    assert walls["force"][:, 1].sum() == pytest.approx(weight, rel=0.01)
    assert sim.history()["kinetic_energy"][-1] < 1e-3 * weight * 0.01


def test_out_of_another_dtype_or_type_says_what_is_wanted():
    sim = regolith.Sim(bed())
    n = len(sim.positions())
    with pytest.raises(TypeError, match=r"out must be a float64 array of shape \(%d, 2\); got a float32" % n):
        sim.positions(out=np.zeros((n, 2), dtype=np.float32))
    with pytest.raises(TypeError, match="out must be a float64 array of shape"):
        sim.velocities(out=[[0.0, 0.0]] * n)
    with pytest.raises(TypeError, match=r"out must be a float64 array of shape \(%d,\)" % n):
        sim.spins(out=np.zeros(n, dtype=np.int64))
    frozen = np.zeros((n, 2))
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="writeable"):
        sim.forces(out=frozen)


def test_bodies_torque_and_set_points_of_the_wheel():
    sim = regolith.Sim(wheel())
    assert sim.bodies() == ["wheel"]
    with pytest.raises(ValueError, match="not one of wheel"):
        sim.body("wheal")
    while sim.drive_start is None:
        sim.step(20)
    assert "omega" in sim.set_points()
    with pytest.raises(ValueError, match="slip"):
        sim.set_point("slip", 0.2)
    sim.set_point("omega", 4.0)
    # Each set point with its value now.
    points = sim.set_points()
    assert points["omega"] == 4.0 and set(points) >= {"omega", "load"}
    assert all(isinstance(v, float) for v in points.values())
    sim.step(300)
    # The forward sense is clockwise: omega_f = -omega.
    assert -sim.body("wheel")["omega"] == pytest.approx(4.0, rel=0.1)
    assert sim.body("wheel")["applied_torque"] != 0.0
    sim.set_torque("wheel", 0.0)
    sim.step(1)
    assert sim.body("wheel")["applied_torque"] == 0.0
    sim.set_torque("wheel", None)
    sim.step(1)
    assert sim.body("wheel")["applied_torque"] != 0.0


def test_a_controller_runs_at_its_rate():
    sim = regolith.Sim(wheel())
    calls = []

    def controller(s):
        calls.append(s.time)
        if s.drive_start is not None:
            s.set_point("omega", 1.0)

    end = sim.run_until(0.05, controller, every=0.001)
    assert end == pytest.approx(0.05)
    assert len(calls) == 50
    np.testing.assert_allclose(np.diff(calls), 0.001, atol=1e-12)


def test_record_thins_and_chooses_columns():
    sim = regolith.Sim(bed())
    sim.record(["t", "contacts"], every=0.005)
    sim.run()
    h = sim.history()
    assert list(h) == ["t", "contacts"]
    assert len(h["t"]) == 5
    with pytest.raises(ValueError, match="no column"):
        sim.record(["nope"])


def test_a_batch_gives_what_one_sim_each_gives():
    frictions = [[0.2], [0.5], [0.8], [1.0]]
    out = regolith.run_batch(bed(), frictions, ["material.friction"], ["t", "kinetic_energy"], workers=2)
    assert out.shape[:2] == (4, 2)
    for k, (mu,) in enumerate(frictions):
        sim = regolith.Sim(regolith.Scenario.builtin("bed", {**BED, "material.friction": mu}))
        sim.run()
        np.testing.assert_array_equal(out[k, 1], sim.history()["kinetic_energy"])
    with pytest.raises(ValueError, match="params\\[0\\]"):
        regolith.run_batch(bed(), [[-1.0]], ["material.friction"], ["t"])


def test_a_failed_case_of_a_batch_raises_or_stays_nan():
    params = [[1e-4], [0.01]]  # the second dt is above the stable step: its bed is refused
    with pytest.raises(ValueError, match="case 1: dt = 0.01"):
        regolith.run_batch(bed(), params, ["dt"], ["t"])
    with pytest.warns(RuntimeWarning, match="case 1 failed"):
        out = regolith.run_batch(bed(), params, ["dt"], ["t"], errors="nan")
    assert not np.isnan(out[0, 0]).any() and np.isnan(out[1, 0]).all()
    with pytest.raises(ValueError, match="errors"):
        regolith.run_batch(bed(), params, ["dt"], ["t"], errors="ignore")


def test_compare_gives_the_figures_of_the_cli_compare_json(cli, tmp_path):
    run = tmp_path / "run"
    regolith.Sim(regolith.Scenario.builtin("bed", BED), threads=1).run(out=str(run))
    # An "experiment" that is the run's own series, scaled by 2: a peak ratio of 1/2.
    exp = tmp_path / "exp"
    exp.mkdir()
    lines = (run / "timeseries.csv").read_text().splitlines()
    header = lines[0].split(",")
    k = header.index("kinetic_energy")
    rows = [line.split(",") for line in lines[1:]]
    body = "".join(f"{r[0]},{2 * float(r[k])}\n" for r in rows)
    (exp / "timeseries.csv").write_text("t,kinetic_energy\n" + body)
    (exp / "source.json").write_text(json.dumps({"kind": "motor", "bed": "bed"}))
    got = regolith.compare(run, [exp], align="start")
    m = [x for x in got["metrics"] if x["quantity"] == "kinetic_energy"][0]
    assert m["peak_ratio"] == pytest.approx(0.5), m
    out = str(tmp_path / "c")
    args = [str(cli), "compare", str(run), str(exp), "--align", "start", "--out", out, "-q"]
    subprocess.run(args, check=True)
    assert got == json.loads((tmp_path / "c" / "compare.json").read_text())
    with pytest.raises(ValueError, match="align"):
        regolith.compare(run, [exp], align="middle")
    with pytest.raises(ValueError, match="not an experiment directory"):
        regolith.compare(run, [run])
