"""Costs of driving regolith from Python (issue: Python API, "Speed"), by interleaved repeats.

    python bench_api.py --regolith ../../../target/release/regolith [--repeats 3]

1. The default wheel stepped from Python in steps of 1,000 against `regolith run` of the same
   scenario (both at one thread, both writing a run directory).
2. A Python controller called at 1 kHz of simulated time against the same run without one.
3. run_batch of 4 small cases on 2 workers of one thread against the 4 run one by one.
4. The hexapod with its legs' set points from a Python controller at 1 kHz against the same
   motion from its built-in controller.
Prints the medians and ratios as JSON (`--only robot` runs the fourth alone).
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import statistics
import subprocess
import tempfile
import time

import regolith

WHEEL = {"duration": 1.0, "output.frames": 0.0}
SMALL = {"settle_time": 0.3}
ROBOT = {"duration": 0.5, "output.frames": 0.0}


def cli_wheel(binary: str, out: str) -> float:
    args = [binary, "run", "wheel", "-q", "--threads", "1", "--out", out]
    for k, v in WHEEL.items():
        args += ["--set", f"{k}={v}"]
    t0 = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True)
    return time.perf_counter() - t0


def py_wheel(out: str) -> float:
    t0 = time.perf_counter()
    sim = regolith.Sim(regolith.Scenario.builtin("wheel", WHEEL), threads=1, out=out)
    while not sim.finished:
        sim.step(1000)
    return time.perf_counter() - t0


def py_controlled(every: float | None) -> float:
    sc = regolith.Scenario.builtin("wheel", WHEEL)
    t0 = time.perf_counter()
    sim = regolith.Sim(sc, threads=1)
    calls = 0

    def controller(s: regolith.Sim) -> None:
        nonlocal calls
        calls += 1
        b = s.body("wheel")
        if s.drive_start is not None:
            s.set_point("omega", 2.0 + 0.1 * (b["omega"] + 2.0))

    if every is None:
        sim.run()
    else:
        while not sim.finished:
            sim.run_until(sim.time + 1.0, controller, every=every)
    return time.perf_counter() - t0


def py_robot(every: float | None) -> float:
    """The hexapod's legs turned at one revolution a second: by its own `constant` controller
    (`every` None), or by a Python controller called every `every` seconds that reads the
    chassis and sets each leg's angle (the same motion, held over each call's interval)."""
    speed = 2.0 * math.pi
    gait = {"controller.kind": "constant", "controller.speed": speed}
    sets = {**ROBOT, **gait} if every is None else {**ROBOT, "controller.kind": "none"}
    sc = regolith.Scenario.builtin("hexapod", sets)
    t0 = time.perf_counter()
    sim = regolith.Sim(sc, threads=1)
    legs = [j["name"] for j in sim.joints() if j["motor"] is not None]

    def controller(s: regolith.Sim) -> None:
        s.body("chassis")
        if s.drive_start is not None:
            t = (s.steps - s.drive_start) * s.dt
            for name in legs:
                s.set_point(name, speed * t)

    if every is None:
        sim.run()
    else:
        while not sim.finished:
            sim.run_until(sim.time + 1.0, controller, every=every)
    return time.perf_counter() - t0


def batch(workers: int) -> float:
    sc = regolith.Scenario.builtin("bed", SMALL)
    params = [[0.3], [0.5], [0.7], [0.9]]
    t0 = time.perf_counter()
    if workers == 0:
        for p in params:
            regolith.Sim(regolith.Scenario.builtin("bed", {**SMALL, "material.friction": p[0]})).run()
    else:
        regolith.run_batch(sc, params, ["material.friction"], ["t"], workers=workers, threads=1)
    return time.perf_counter() - t0


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--regolith", required=True)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--only", choices=["robot"], default=None)
    p.add_argument("--robot-bed-length", type=float, default=None,
                   help="the hexapod's bed length [m] (1.8: about 10,000 grains)")
    a = p.parse_args()
    if a.robot_bed_length is not None:
        ROBOT["bed.length"] = a.robot_bed_length
    times: dict[str, list[float]] = {k: [] for k in
        ["cli", "python_steps_1000", "no_controller", "controller_1khz", "one_by_one", "batch_2",
         "robot_own_gait", "robot_python_1khz"]}
    tmp = tempfile.mkdtemp()
    try:
        for _ in range(a.repeats):
            times["robot_own_gait"].append(py_robot(None))
            times["robot_python_1khz"].append(py_robot(0.001))
            if a.only == "robot":
                continue
            times["cli"].append(cli_wheel(a.regolith, f"{tmp}/cli"))
            times["python_steps_1000"].append(py_wheel(f"{tmp}/py"))
            times["no_controller"].append(py_controlled(None))
            times["controller_1khz"].append(py_controlled(0.001))
            times["one_by_one"].append(batch(0))
            times["batch_2"].append(batch(2))
    finally:
        shutil.rmtree(tmp)
    med = {k: statistics.median(v) for k, v in times.items() if v}
    ratios = {
        "python_over_cli": ("python_steps_1000", "cli"),
        "controller_over_none": ("controller_1khz", "no_controller"),
        "batch_over_one_by_one": ("batch_2", "one_by_one"),
        "robot_python_over_own_gait": ("robot_python_1khz", "robot_own_gait"),
    }
    out = {"median_seconds": med, "all_seconds": {k: v for k, v in times.items() if v}}
    for name, (a_, b_) in ratios.items():
        if a_ in med and b_ in med:
            out[name] = med[a_] / med[b_]
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
