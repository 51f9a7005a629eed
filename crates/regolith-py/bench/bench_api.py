"""Costs of driving regolith from Python (issue: Python API, "Speed"), by interleaved repeats.

    python bench_api.py --regolith ../../../target/release/regolith [--repeats 3]

1. The default wheel stepped from Python in steps of 1,000 against `regolith run` of the same
   scenario (both at one thread, both writing a run directory).
2. A Python controller called at 1 kHz of simulated time against the same run without one.
3. run_batch of 4 small cases on 2 workers of one thread against the 4 run one by one.
4. The hexapod's legs on velocity motors at a revolution a second: turned by a Python
   controller called at 1 kHz of simulated time (it reads the chassis and sets both legs'
   speed, the set point the built-in `constant` controller sets) against the same run under
   the built-in controller alone. The engine work is the same to the bit (the bench stops if
   the summaries differ), so the ratio is the cost of the crossings alone; it also prints
   what one crossing costs in microseconds, in all and in the controller's `body` and
   `set_point` calls. A third row times the set-point path of a position gait (the file's PD
   motors, each leg's angle set at 1 kHz and held between calls), a different motion from
   the built-in gait's, timed alone.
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
ROBOT = {"duration": 0.5, "settle_time": 0.2, "output.frames": 0.0}
#: The legs' speed of the robot rows: a revolution a second [rad/s], clockwise (the built-in
#: controller multiplies its set points by `controller.direction`; clockwise walks to +x).
LEG_SPEED = -2.0 * math.pi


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


def robot_scenario(kind: str, mode: str) -> regolith.Scenario:
    """The hexapod under `controller.kind = kind`, its hip motors in `mode` (`velocity`: the
    servo of the engine holds the speed set; `position`: the file's PD motors)."""
    sets = {**ROBOT, "controller.kind": kind, "controller.speed": abs(LEG_SPEED),
            "controller.direction": math.copysign(1.0, LEG_SPEED)}
    text = regolith.Scenario.builtin("hexapod", sets).to_toml()
    if mode == "velocity":
        pd = 'kd = 0.2, kp = 20.0, max_effort = 10.0, mode = "position"'
        assert text.count(pd) == 2, "the hexapod's hips are no longer the PD motors expected"
        text = text.replace(pd, 'max_effort = 10.0, mode = "velocity"')
    return regolith.Scenario.from_toml(text)


#: Figures of a robot run that depend on the clock, not on the simulation.
CLOCK_FIGURES = {"wall_seconds", "grain_steps_per_second", "name"}


def py_robot(row: str) -> tuple[float, float, dict, dict[str, float]]:
    """One run of the hexapod, its legs turned at one revolution a second, per `row`:

    - `own_gait`: velocity motors, the built-in `constant` controller, `Sim.run()`: no call
      into Python while it runs;
    - `python_1khz`: the same motors under `controller.kind = "none"`, driven by a Python
      controller called every 1 ms of simulated time through `run_until(..., every=0.001)`
      that reads the chassis (`body`) and sets both legs' speed (`set_point`) from the end of
      the settle on: what the built-in controller sets, so the engine does the same work to
      the bit (the bench checks that the summaries agree) and the difference is the crossings' cost;
    - `setpoints_1khz`: the PD position motors of the file under `none`, the controller
      setting each leg's angle `speed t`, held over its 1 ms (the set-point path of a
      position gait; a different motion from the built-in gait's angle set every step, so
      it is timed alone, not compared).

    Returns the wall time, the CPU time of the process (all its threads: on a busy machine
    steadier than the wall time, though it leaves out waits for a core), the summary without
    its clock figures, and what the controller's own calls took (seconds, summed over the
    run; absent for `own_gait`).
    """
    velocity = row != "setpoints_1khz"
    sc = robot_scenario("constant" if row == "own_gait" else "none",
                        "velocity" if velocity else "position")
    t0, cpu0 = time.perf_counter(), time.process_time()
    sim = regolith.Sim(sc, threads=1)
    legs = [j["name"] for j in sim.joints() if j["motor"] is not None]
    settle_end = round(ROBOT["settle_time"] / sim.dt)
    parts = {"crossings": 0.0, "controller": 0.0, "body": 0.0, "set_point": 0.0}
    clock = time.perf_counter

    def controller(s: regolith.Sim) -> None:
        c0 = clock()
        s.body("chassis")
        c1 = clock()
        done = s.steps - settle_end
        if done >= 0:
            for name in legs:
                s.set_point(name, LEG_SPEED if velocity else LEG_SPEED * done * s.dt)
        c2 = clock()
        parts["crossings"] += 1
        parts["body"] += c1 - c0
        parts["set_point"] += c2 - c1
        parts["controller"] += c2 - c0

    if row == "own_gait":
        summary = sim.run()
    else:
        while not sim.finished:
            sim.run_until(sim.time + 1.0, controller, every=0.001)
        summary = sim.summary()
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    figures = {k: v for k, v in summary.items() if k not in CLOCK_FIGURES}
    return wall, cpu, figures, (parts if row != "own_gait" else {})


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


def robot_rows(times: dict[str, list[float]], parts: list[dict[str, float]]) -> None:
    """One interleaved repeat of the three robot rows; stops if the Python-driven run is not
    the built-in run to the bit."""
    wall, cpu, own, _ = py_robot("own_gait")
    times["robot_own_gait"].append(wall)
    times["robot_own_gait_cpu"].append(cpu)
    wall, cpu, py, p = py_robot("python_1khz")
    times["robot_python_1khz"].append(wall)
    times["robot_python_1khz_cpu"].append(cpu)
    if py != own:
        differ = sorted(k for k in own.keys() | py.keys() if own.get(k) != py.get(k))
        raise SystemExit(f"robot_python_1khz is not the built-in run: {', '.join(differ)}")
    parts.append({**p, "overhead": times["robot_python_1khz"][-1] - times["robot_own_gait"][-1]})
    times["robot_setpoints_1khz"].append(py_robot("setpoints_1khz")[0])


def per_crossing(parts: list[dict[str, float]]) -> dict[str, float]:
    """Medians over the repeats of what one crossing costs [us]: in all (the Python run less
    the built-in one, repeat by repeat), in the controller, and in its calls."""
    def us(key: str) -> float:
        return statistics.median(1e6 * p[key] / p["crossings"] for p in parts)
    out = {k: us(k) for k in ["overhead", "controller", "body", "set_point"]}
    out["crossings"] = parts[0]["crossings"]
    return out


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
         "robot_own_gait", "robot_python_1khz", "robot_setpoints_1khz", "robot_own_gait_cpu",
         "robot_python_1khz_cpu"]}
    parts: list[dict[str, float]] = []
    tmp = tempfile.mkdtemp()
    try:
        for _ in range(a.repeats):
            robot_rows(times, parts)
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
        "robot_python_over_own_gait_cpu": ("robot_python_1khz_cpu", "robot_own_gait_cpu"),
    }
    out = {"median_seconds": med, "all_seconds": {k: v for k, v in times.items() if v}}
    for name, (a_, b_) in ratios.items():
        if a_ in med and b_ in med:
            out[name] = med[a_] / med[b_]
    out["robot_ratio_of_each_repeat"] = [
        py / own for py, own in zip(times["robot_python_1khz"], times["robot_own_gait"])]
    out["robot_per_crossing_us"] = per_crossing(parts)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
