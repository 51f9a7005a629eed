"""The resistive-force surrogate from Python: `predict_rft` and `run_batch(model="rft")`
give what `regolith rft predict` writes, and RFT's stresses scale with the medium's zeta."""

from __future__ import annotations

import csv
import json
import subprocess

import numpy as np
import pytest

import regolith

#: The generic form's scale factor for the tests [N/m^3] (any positive value will do).
ZETA = 3.0e5
#: A short slip-controlled wheel.
SLIP = {"settle_time": 0.03, "duration": 0.2, "control.mode": "slip", "control.slip": 0.3}


def wheel(**sets) -> regolith.Scenario:
    return regolith.Scenario.builtin("wheel", {**SLIP, **sets})


def test_prediction_is_the_cli_prediction(cli, tmp_path):
    p = regolith.predict_rft(wheel(), zeta=ZETA)
    out = tmp_path / "cli"
    args = [str(cli), "rft", "predict", "wheel", "-q", "--zeta", str(ZETA), "--out", str(out)]
    for k, v in SLIP.items():
        args += ["--set", f"{k}={json.dumps(v) if isinstance(v, str) else v}"]
    subprocess.run(args, check=True, capture_output=True)
    with open(tmp_path / "cli" / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == p["columns"]
    cli_series = np.array([[float(v) for v in r] for r in rows[1:]])
    assert p["series"].shape == cli_series.shape and len(cli_series) > 10
    np.testing.assert_allclose(p["series"], cli_series, rtol=1e-12, equal_nan=True)
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for k, v in p["summary"].items():
        if isinstance(v, float) and k != "wall_seconds":
            assert summary[k] == pytest.approx(v, rel=1e-12), k
        elif k != "wall_seconds":
            assert summary[k] == v, k


def test_torque_scales_with_zeta():
    # RFT stresses are zeta times the map's shape: a prescribed pendulum's torque doubles.
    sc = regolith.Scenario.builtin("pendulum", {"duration": 0.3})
    a = regolith.predict_rft(sc, zeta=ZETA)
    b = regolith.predict_rft(sc, zeta=2 * ZETA)
    k = a["columns"].index("torque")
    ta, tb = a["series"][:, k], b["series"][:, k]
    assert np.abs(ta).max() > 0.0
    np.testing.assert_allclose(tb, 2.0 * ta, rtol=1e-12, atol=1e-15)


def test_batch_on_the_surrogate_is_each_case_predicted():
    slips = [[0.1], [0.5]]
    out = regolith.run_batch(
        wheel(), slips, ["control.slip"], ["t", "drawbar_pull"], model="rft", zeta=ZETA
    )
    assert out.shape[0] == 2 and out.shape[1] == 2
    for c, (s,) in enumerate(slips):
        p = regolith.predict_rft(wheel(**{"control.slip": s}), zeta=ZETA)
        k = p["columns"].index("drawbar_pull")
        n = len(p["series"])
        np.testing.assert_array_equal(out[c, 1, :n], p["series"][:, k])
    assert not np.allclose(out[0, 1], out[1, 1]), "the slip must change the pull"


def test_bad_surrogate_arguments_are_named():
    with pytest.raises(ValueError, match="model"):
        regolith.run_batch(wheel(), [[0.1]], ["control.slip"], ["t"], model="fem")
    with pytest.raises(ValueError, match="zeta"):
        regolith.run_batch(wheel(), [[0.1]], ["control.slip"], ["t"], model="rft")
    with pytest.raises(ValueError, match="zeta = -1"):
        regolith.predict_rft(wheel(), zeta=-1.0)
    with pytest.raises(ValueError, match="maps"):
        regolith.predict_rft(wheel(), maps="/nonexistent/rft.toml")
    with pytest.raises(ValueError, match="RFT predicts the kinds"):
        regolith.predict_rft(regolith.Scenario.builtin("bed"), zeta=ZETA)


def test_robot_batch_on_the_surrogate_is_each_gait_predicted():
    # The hexapod's gait frequencies as a batch on RFT: each case is its own prediction (the
    # same rows as predict_rft), and the faster gait goes farther.
    def hexapod(**sets) -> regolith.Scenario:
        base = {"settle_time": 0.05, "duration": 0.6, "output.frames": 0}
        return regolith.Scenario.builtin("hexapod", {**base, **sets})

    gaits = [[1.0], [2.0]]
    out = regolith.run_batch(
        hexapod(), gaits, ["controller.frequency"], ["t", "x"], model="rft", zeta=2.6e5
    )
    assert out.shape[:2] == (2, 2)
    travel = []
    for c, (f,) in enumerate(gaits):
        p = regolith.predict_rft(hexapod(**{"controller.frequency": f}), zeta=2.6e5)
        assert p["summary"]["model"] == "rft" and p["summary"]["grains"] == 0
        k = p["columns"].index("x")
        n = len(p["series"])
        np.testing.assert_array_equal(out[c, 1, :n], p["series"][:, k])
        travel.append(p["series"][-1, k] - p["series"][0, k])
    assert 0.0 < travel[0] < travel[1], travel
