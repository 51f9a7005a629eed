"""Saved states and pickling: a run split around a save and restore is the run in one."""

from __future__ import annotations

import pickle

import numpy as np

import regolith
from conftest import bed, wheel


def whole(sc):
    sim = regolith.Sim(sc)
    sim.run()
    return sim


def test_split_and_restore_is_bit_identical():
    for sc in (bed(), wheel()):
        one = whole(sc)
        first = regolith.Sim(sc)
        first.step(one.steps // 2)
        state = first.get_state()
        at = first.time
        second = regolith.Sim(sc, state=state)
        assert second.time == at and second.steps == first.steps
        np.testing.assert_array_equal(second.positions(), first.positions())
        second.run()
        np.testing.assert_array_equal(second.positions(), one.positions())
        h1, h2 = one.history(), second.history()
        later = h1["t"] > at + 1e-12
        for c in h1:
            np.testing.assert_array_equal(h2[c][-later.sum():], h1[c][later], err_msg=c)
        assert second.summary()["sim_time"] == one.summary()["sim_time"]


def test_set_state_continues_from_the_state():
    sc = bed()
    a = regolith.Sim(sc)
    a.step(77)
    state = a.get_state()
    b = regolith.Sim(sc)
    b.set_state(state)
    assert b.steps == a.steps
    a.run()
    b.run()
    np.testing.assert_array_equal(a.positions(), b.positions())


def test_a_pickled_sim_goes_on_as_the_original():
    sc = wheel()
    one = whole(sc)
    sim = regolith.Sim(sc)
    sim.step(one.steps // 3)
    clone = pickle.loads(pickle.dumps(sim))
    assert clone.steps == sim.steps
    clone.run()
    np.testing.assert_array_equal(clone.positions(), one.positions())
    h1, h2 = one.history(), clone.history()
    for c in h1:
        np.testing.assert_array_equal(h2[c], h1[c], err_msg=c)


def test_a_state_is_the_cli_state_format(cli, tmp_path):
    import subprocess

    sim = regolith.Sim(bed())
    sim.step(100)
    path = tmp_path / "mid.state"
    path.write_bytes(sim.get_state())
    scenario = tmp_path / "bed.toml"
    scenario.write_text(bed().to_toml())
    out = subprocess.run(
        [str(cli), "run", str(scenario), "-q", "--out", str(tmp_path / "r"),
         "--set", f"start_from={path}"],
        capture_output=True, text=True,
    )
    assert out.returncode == 0, out.stderr
