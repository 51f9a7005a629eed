"""Drawbar pull of the default lugged wheel against slip (the seed's Fig. 3.x study), from
Python: one batch of slip-controlled runs on native threads, one plot.

    python examples/slip_sweep.py --out slip_sweep.png            # the full study, minutes
    python examples/slip_sweep.py --settle 0.05 --duration 0.1    # a quick look

Needs matplotlib besides numpy: install the package with its plot extra,
`pip install "./crates/regolith-py[plot]"` (or `pip install matplotlib`).
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import regolith


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--slips", default="0.1,0.2,0.3,0.4,0.5", help="comma-separated set slips")
    p.add_argument("--settle", type=float, default=None, help="settle_time [s] (default: the scenario's)")
    p.add_argument("--duration", type=float, default=None, help="drive duration [s]")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", default="slip_sweep.png")
    args = p.parse_args()

    sc = regolith.Scenario.builtin("wheel").set("control.mode", "slip")
    if args.settle is not None:
        sc.set("settle_time", args.settle)
    if args.duration is not None:
        sc.set("duration", args.duration)
    slips = [float(s) for s in args.slips.split(",")]
    series = regolith.run_batch(
        sc, [[s] for s in slips], ["control.slip"], ["t", "drawbar_pull", "torque_input"],
        workers=args.workers,
    )
    # Mean over the second half of each drive (NaN-padded cases ignored).
    half = series.shape[2] // 2
    pull = np.nanmean(series[:, 1, half:], axis=1)
    torque = np.nanmean(series[:, 2, half:], axis=1)

    fig, ax = plt.subplots(figsize=(5, 3.5), constrained_layout=True)
    ax.plot(slips, pull, "o-", label="drawbar pull [N]")
    ax.plot(slips, torque * 10, "s--", label="torque input x 10 [N m]")
    ax.set_xlabel("slip s*")
    ax.set_title("default wheel, slip control")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(args.out, dpi=120)
    for s, d, t in zip(slips, pull, torque):
        print(f"slip {s:.2f}: drawbar pull {d:7.3f} N, torque {t:6.3f} N m")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
