#!/usr/bin/env python3
"""Reruns the figures of docs/src/performance.md into studies/results/performance.json.

    python3 studies/performance_figures.py [--regolith BIN] [--work DIR] [--repeats N]

bench: `regolith bench --grains 10000 --steps 2000 --json` on 1 and 2 threads, alternated
REPEATS times (default 3), the best and the median of each; state: the size of the wheel's
saved state and what its checkpoints took in a short run. Timings are of the machine it runs
on (the file records its CPU count); needs only python3 and the regolith binary.
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results", "performance.json")
COMMAND = "python3 studies/performance_figures.py"


def run(args, cwd):
    p = subprocess.run(args, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    return p


def bench(reg, work, repeats):
    """Grain-steps per second of the peer bed, 1 and 2 threads alternated."""
    rates = {1: [], 2: []}
    for _ in range(repeats):
        for threads in (1, 2):
            out = run([reg, "bench", "--grains", "10000", "--steps", "2000", "--json",
                       "--threads", str(threads)], work).stdout
            rates[threads].append(json.loads(out)["grain_steps_per_second"])
    out = {f"threads_{t}": {"best": max(r), "median": statistics.median(r), "all": r}
           for t, r in rates.items()}
    one, two = out["threads_1"], out["threads_2"]
    out["table"] = [["regolith, 1 thread", one["best"], one["median"]],
                    ["regolith, 2 threads", two["best"], two["median"]],
                    ["speed-up, 1 to 2 threads", two["best"] / one["best"],
                     two["median"] / one["median"]]]
    return out


def state(reg, work):
    """Bytes of the wheel's end state and its checkpoints' cost in a short run."""
    d = os.path.join(work, "wheel_state")
    p = run([reg, "run", "wheel", "--out", d, "--set", "settle_time=0.05", "--set",
             "duration=0.2", "--set", 'output.save_state=["end"]', "--set",
             "output.checkpoint=0.1", "--set", "output.frames=0"], work)
    with open(os.path.join(d, "summary.json")) as f:
        grains = json.load(f)["grains"]
    size = os.path.getsize(os.path.join(d, "end.state"))
    m = re.search(r"checkpoints: (\d+) written in (\S+) s", p.stdout + p.stderr)
    out = {"grains": grains, "state_mb": size / 1e6, "mb_per_10000_grains": size / 1e6 * 1e4 / grains}
    if m and int(m.group(1)) > 0:
        out["checkpoints"] = int(m.group(1))
        out["ms_per_checkpoint"] = 1000 * float(m.group(2)) / int(m.group(1))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--regolith", default="regolith")
    ap.add_argument("--work", default="runs/performance_figures")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    work = os.path.abspath(a.work)
    reg = a.regolith if "/" not in a.regolith else os.path.abspath(a.regolith)
    # The machine's load before the runs: timings on a busy machine are low.
    new = {"command": COMMAND, "cpus": os.cpu_count(), "load_average": os.getloadavg()[0],
           "bench": bench(reg, work, a.repeats), "state": state(reg, work)}
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as f:
        json.dump(new, f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"wrote {os.path.relpath(RESULTS, os.path.dirname(HERE))}")


if __name__ == "__main__":
    main()
