#!/usr/bin/env python3
"""Tables of studies/rft_validation.sh: RFT against the DEM of the same scenarios.

    python3 studies/rft_validation.py OUT RESULTS T0 T1 T2
    python3 studies/rft_validation.py OUT RESULTS robot

OUT is the script's output directory (calibrations cal_*, sweeps pendulum_{dem,scale,all},
wheel_{dem,scale,all} and robot_{dem,rft}, timed runs); RESULTS the JSON file to write (the
docs' tables cite studies/results/rft_validation.json); T0..T2 the clock around the timed
DEM and RFT runs of the default wheel. `robot` replaces only the robot's rows of RESULTS.
Also writes OUT/results.md, the same tables in Markdown.
"""

import csv
import json
import math
import os
import sys

COMMAND = "studies/rft_validation.sh target/release/regolith"
# The pendulum's torque "at the bottom": the mean within this angle of the vertical [rad],
# where the bar is deepest and RFT's quasi-static resistance is largest.
BOTTOM = 0.1


def sweep(out, name):
    """The rows of a sweep's summary.csv, each with its case's timeseries rows."""
    d = os.path.join(out, name)
    with open(os.path.join(d, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        with open(os.path.join(d, "cases", r["case"], "timeseries.csv")) as f:
            r["series"] = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    return rows


def err(model, dem):
    """Relative error of `model` against `dem` [%]."""
    return 100.0 * (model - dem) / abs(dem) if dem else float("nan")


def bottom_torque(series):
    """Mean torque while the bar is within BOTTOM of the vertical [N m]."""
    v = [r["torque"] for r in series if abs(r["angle"]) < BOTTOM]
    return sum(v) / len(v) if v else float("nan")


def rms_diff(a, b):
    """RMS difference of two torque traces on the same rows [N m]."""
    n = min(len(a), len(b))
    return math.sqrt(sum((x["torque"] - y["torque"]) ** 2 for x, y in zip(a[:n], b[:n])) / n)


def pendulum_table(out):
    dem, scale, full = (sweep(out, f"pendulum_{m}") for m in ("dem", "scale", "all"))
    table = []
    for d, s, a in zip(dem, scale, full):
        f = lambda r, k: float(r[k])
        table.append([
            f(d, "pendulum.omega"),
            f(d, "peak_torque"),
            f(s, "peak_torque"),
            err(f(s, "peak_torque"), f(d, "peak_torque")),
            1e3 * (f(d, "peak_torque_time") - f(d, "impact_time")),
            f(d, "mean_torque"),
            f(s, "mean_torque"),
            err(f(s, "mean_torque"), f(d, "mean_torque")),
            err(f(a, "mean_torque"), f(d, "mean_torque")),
            bottom_torque(d["series"]),
            bottom_torque(s["series"]),
            rms_diff(d["series"], s["series"]),
        ])
    return table


def wheel_table(out):
    dem, scale, full = (sweep(out, f"wheel_{m}") for m in ("dem", "scale", "all"))
    table = []
    for d, s, a in zip(dem, scale, full):
        f = lambda r, k: float(r[k])
        table.append([
            f(d, "control.slip"),
            f(d, "mean_drawbar_pull"),
            f(s, "mean_drawbar_pull"),
            err(f(s, "mean_drawbar_pull"), f(d, "mean_drawbar_pull")),
            err(f(a, "mean_drawbar_pull"), f(d, "mean_drawbar_pull")),
            1e3 * f(d, "mean_sinkage"),
            1e3 * f(s, "mean_sinkage"),
            err(f(s, "mean_sinkage"), f(d, "mean_sinkage")),
            err(f(a, "mean_sinkage"), f(d, "mean_sinkage")),
        ])
    return table


def wheel_shallow_table(out):
    """The wheel with the maps measured 20 mm deep (scale fit) against the DEM."""
    table = []
    for d, s in zip(sweep(out, "wheel_dem"), sweep(out, "wheel_shallow")):
        f = lambda r, k: float(r[k])
        table.append([
            f(d, "control.slip"),
            f(s, "mean_drawbar_pull"),
            err(f(s, "mean_drawbar_pull"), f(d, "mean_drawbar_pull")),
            1e3 * f(s, "mean_sinkage"),
            err(f(s, "mean_sinkage"), f(d, "mean_sinkage")),
        ])
    return table


def robot_table(out):
    """The hexapod against gait frequency: speed, leg penetration, slip and height, DEM and
    RFT (scale fit)."""
    table = []
    for d, r in zip(sweep(out, "robot_dem"), sweep(out, "robot_rft")):
        f = lambda row, k: float(row[k])
        table.append([
            f(d, "controller.frequency"),
            1e3 * f(d, "mean_speed"),
            1e3 * f(r, "mean_speed"),
            err(f(r, "mean_speed"), f(d, "mean_speed")),
            1e3 * f(d, "mean_penetration"),
            1e3 * f(r, "mean_penetration"),
            f(d, "mean_slip"),
            f(r, "mean_slip"),
            1e3 * f(d, "final_height"),
            1e3 * f(r, "final_height"),
            f(d, "cost_of_transport"),
            f(r, "cost_of_transport"),
        ])
    return table


ROBOT_HEADER = ["f [Hz]", "DEM speed [mm/s]", "RFT speed [mm/s]", "error",
                "DEM penetration [mm]", "RFT penetration [mm]", "DEM slip", "RFT slip",
                "DEM height [mm]", "RFT height [mm]", "DEM cost of transport",
                "RFT cost of transport"]
ROBOT_FORMATS = ["{:g}", "{:.0f}", "{:.0f}", "{:+.0f}%", "{:.1f}", "{:.1f}", "{:.2f}", "{:.2f}",
                 "{:.1f}", "{:.1f}", "{:.2f}", "{:.2f}"]


def write(results, data):
    os.makedirs(os.path.dirname(os.path.abspath(results)), exist_ok=True)
    with open(results, "w") as f:
        json.dump(finite(data), f, indent=1)
        f.write("\n")


def robot_only(out, results):
    """Replaces the robot's rows of `results`, keeping every other table."""
    data = {"command": COMMAND}
    if os.path.exists(results):
        with open(results) as f:
            data = json.load(f)
    data["robot"] = robot_table(out)
    write(results, data)
    lines = markdown("Hexapod against gait frequency", ROBOT_HEADER, data["robot"],
                     ROBOT_FORMATS)
    with open(os.path.join(out, "results_robot.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


def fits(out):
    """Per calibration: the scale fit's zeta and R^2, the all-coefficient fit's R^2."""
    table = []
    calibrations = (
        ("pendulum", "pendulum", 40),
        ("wheel", "wheel", 50),
        ("wheel_shallow", "wheel", 20),
        ("wheel_random", "wheel, random packings", 50),
    )
    for medium, name, depth in calibrations:
        with open(os.path.join(out, f"cal_{medium}", "rft.toml")) as f:
            text = f.read()
        head, _, rest = text.partition("\n[all]")
        value = lambda part, key: float(
            next(l for l in part.splitlines() if l.startswith(key + " ")).split("=")[1].split("#")[0]
        )
        table.append([name, depth, value(head, "zeta"), value(head, "r2"), value(rest, "r2")])
    return table


def cell(fmt, v):
    """`v` formatted, `e` notation as the guide writes it (1.13e6, 7.4e-3)."""
    text = fmt.format(v)
    if "e" in text and not isinstance(v, str):
        mantissa, exp = text.split("e")
        text = f"{mantissa}e{int(exp)}"
    if text.startswith("-") and not any(ch in "123456789" for ch in text):
        text = text[1:]  # -0% reads 0%
    return text


def markdown(title, header, rows, formats):
    lines = [f"## {title}", "", "| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        lines.append("| " + " | ".join(cell(fmt, v) for fmt, v in zip(formats, r)) + " |")
    return lines + [""]


def finite(v):
    """`v` with every NaN as None (JSON has no NaN)."""
    if isinstance(v, float) and math.isnan(v):
        return None
    if isinstance(v, (list, tuple)):
        return [finite(x) for x in v]
    if isinstance(v, dict):
        return {k: finite(x) for k, x in v.items()}
    return v


def main():
    out, results = sys.argv[1], sys.argv[2]
    if sys.argv[3:] == ["robot"]:
        robot_only(out, results)
        return
    t0, t1, t2 = map(float, sys.argv[3:6])
    data = {
        "command": COMMAND,
        "maps": fits(out),
        "pendulum": pendulum_table(out),
        "wheel": wheel_table(out),
        "wheel_shallow": wheel_shallow_table(out),
        "speed": [[t1 - t0, t2 - t1, (t2 - t1) / (t1 - t0)]],
        "robot": robot_table(out),
    }
    write(results, data)
    lines = ["# RFT against the DEM", ""]
    lines += markdown("Maps", ["medium", "plate depth [mm]", "zeta [N/m^3]", "R^2, scale fit",
                               "R^2, all coefficients"],
                      data["maps"], ["{}", "{}", "{:.2e}", "{:.2f}", "{:.2f}"])
    lines += markdown(
        "Pendulum torque",
        ["omega [rad/s]", "DEM peak [N m]", "RFT peak [N m]", "error", "DEM peak after impact [ms]",
         "DEM mean [N m]", "RFT mean [N m]", "error", "error, all coefficients",
         "DEM at the bottom [N m]", "RFT at the bottom [N m]", "RMS difference [N m]"],
        data["pendulum"],
        ["{:g}", "{:.3f}", "{:.3f}", "{:+.0f}%", "{:.0f}", "{:.3f}", "{:.3f}", "{:+.0f}%",
         "{:+.0f}%", "{:.3f}", "{:.3f}", "{:.3f}"])
    lines += markdown(
        "Wheel against slip",
        ["slip", "DEM pull [N]", "RFT pull [N]", "error", "error, all coefficients",
         "DEM sinkage [mm]", "RFT sinkage [mm]", "error", "error, all coefficients"],
        data["wheel"],
        ["{:g}", "{:.2f}", "{:.2f}", "{:+.0f}%", "{:+.0f}%", "{:.2f}", "{:.2f}", "{:+.0f}%",
         "{:+.0f}%"])
    lines += markdown(
        "Wheel with the maps measured 20 mm deep",
        ["slip", "RFT pull [N]", "error", "RFT sinkage [mm]", "error"],
        data["wheel_shallow"], ["{:g}", "{:.2f}", "{:+.0f}%", "{:.2f}", "{:+.0f}%"])
    lines += markdown("Speed", ["DEM [s]", "RFT [s]", "RFT / DEM"], data["speed"],
                      ["{:.1f}", "{:.3f}", "{:.1e}"])
    lines += markdown("Hexapod against gait frequency", ROBOT_HEADER, data["robot"],
                      ROBOT_FORMATS)
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
