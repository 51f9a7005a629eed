"""regolith from Python: scenarios, simulations paused between calls, numpy state, batches.

The native module (`regolith._regolith`) runs the same scenario layer and run loop as the
`regolith` command, so keys, defaults, error messages and results are the CLI's. This layer
adds what is easier in Python: controllers called at a control rate, recorded observables,
contacts as one structured array, pickling and batches as arrays.

    import regolith
    sc = regolith.Scenario.builtin("wheel").set("duration", 1.0)
    sim = regolith.Sim(sc, threads=2)
    sim.run_until(0.5)
    xy = sim.positions()            # n x 2, stable grain-id order
    summary = sim.run()             # the figures of summary.json
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from . import _regolith
from ._regolith import Scenario, builtins, compare

__all__ = [
    "Scenario",
    "Sim",
    "builtins",
    "compare",
    "run_batch",
    "predict_rft",
    "CONTACT_DTYPE",
    "__version__",
]

__version__: str = _regolith.__version__

#: The fields of `Sim.contacts()`: what touches what, both sides (a grain's stable id, or a
#: wall's or body's index, with `i_kind`/`j_kind` saying which), the contact point, the unit
#: normal from j to i, the force on i, its normal (compression positive) and tangential parts,
#: and the overlap.
CONTACT_DTYPE = np.dtype(
    [
        ("kind", "U11"),
        ("i", "i8"),
        ("i_kind", "U5"),
        ("j", "i8"),
        ("j_kind", "U5"),
        ("point", "f8", (2,)),
        ("normal", "f8", (2,)),
        ("force", "f8", (2,)),
        ("normal_force", "f8"),
        ("tangential_force", "f8"),
        ("overlap", "f8"),
    ]
)


def _restore(
    scenario_toml: str,
    threads: int,
    state: bytes,
    columns: list[str],
    rows: np.ndarray,
    record: tuple[list[str] | None, float | None],
) -> Sim:
    sim = Sim(Scenario.from_toml(scenario_toml), threads=threads, state=state)
    sim._earlier = (columns, rows)
    sim._record = record
    return sim


class Sim:
    """A simulation of a scenario, paused between calls.

    `threads` does not change results (they are bit-identical for any count). `out` also
    writes the run directory that `regolith run --out` writes. `state` continues from bytes of
    `get_state()` (or a file of `regolith state save`) of the same scenario.
    """

    def __init__(
        self,
        scenario: Scenario,
        threads: int = 1,
        out: str | None = None,
        name: str | None = None,
        state: bytes | None = None,
    ) -> None:
        if not isinstance(scenario, Scenario):
            raise TypeError(
                f"argument 'scenario': expected regolith.Scenario, got {type(scenario).__name__}"
            )
        self._native = _regolith.Sim(scenario, threads=threads, out=out, name=name, state=state)
        # Rows before a restored state (pickling keeps the history whole).
        self._earlier: tuple[list[str], np.ndarray] | None = None
        self._record: tuple[list[str] | None, float | None] = (None, None)

    # -- stepping -------------------------------------------------------------------------

    def step(self, n: int = 1) -> float:
        """Takes `n` steps (fewer if the run ends), the GIL released; returns the time [s]."""
        return self._native.step(n)

    def run_until(
        self,
        t: float,
        controller: Callable[[Sim], object] | None = None,
        every: float | None = None,
    ) -> float:
        """Runs until simulated time `t` [s] (or the end of the run).

        With `controller`, calls `controller(sim)` every `every` seconds of simulated time
        (the control rate, not every DEM step; default: every step), starting now; it may read
        the state and call `set_torque`, `set_point`, ... Returns the time reached.
        """
        dt = self.dt
        end = _steps_at(t, dt)
        if controller is None:
            return self._native.step_to(end)
        if every is None:
            every = dt
        if not every > 0:
            raise ValueError(f"every = {every}: must be > 0 s")
        period = max(1, round(every / dt))
        while self.steps < end and not self.finished:
            controller(self)
            self._native.step_to(min(end, self.steps + period))
        return self.time

    def run(self, out: str | None = None) -> dict[str, Any]:
        """Runs to the end; returns the summary (the figures of `summary.json`).

        `out` on a sim that has not stepped yet writes the run directory as the CLI does.
        """
        if out is not None:
            if self.steps > 0 or self.finished:
                raise ValueError(
                    "out: this sim has already stepped; give out= to Sim(...) to write the run "
                    "directory from the start"
                )
            self._native = _regolith.Sim(
                Scenario.from_toml(self._native.scenario_toml()),
                threads=self.threads,
                out=out,
            )
        summary = self._native.run()
        return summary

    # -- where it is ------------------------------------------------------------------------

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self._native.time

    @property
    def steps(self) -> int:
        """Steps done."""
        return self._native.steps

    @property
    def dt(self) -> float:
        """Time step [s]."""
        return self._native.dt

    @property
    def threads(self) -> int:
        """Worker threads."""
        return self._native.threads

    @property
    def finished(self) -> bool:
        """Whether the run has ended."""
        return self._native.finished

    @property
    def drive_start(self) -> int | None:
        """World step at which the drive phase started (None before it)."""
        return self._native.drive_start

    @property
    def warnings(self) -> list[str]:
        """Remarks from building the bed."""
        return self._native.warnings

    @property
    def notes(self) -> list[str]:
        """Remarks about the finished run."""
        return self._native.notes

    @property
    def run_dir(self) -> str | None:
        """The run directory written, once finished (with `out=`)."""
        d = self._native.run_dir
        return None if d is None else str(d)

    def summary(self) -> dict[str, Any] | None:
        """The summary of the finished run (None while it runs)."""
        return self._native.summary()

    def scenario_toml(self) -> str:
        """The resolved scenario of the run."""
        return self._native.scenario_toml()

    # -- state ------------------------------------------------------------------------------

    def positions(self, out: np.ndarray | None = None) -> np.ndarray:
        """Grain centres [m], n x 2, in stable-id order (a copy, or written into `out`)."""
        return self._native.positions(out)

    def velocities(self, out: np.ndarray | None = None) -> np.ndarray:
        """Grain velocities [m/s], n x 2."""
        return self._native.velocities(out)

    def forces(self, out: np.ndarray | None = None) -> np.ndarray:
        """Force on each grain in the last step [N], n x 2."""
        return self._native.forces(out)

    def spins(self, out: np.ndarray | None = None) -> np.ndarray:
        """Grain spins [rad/s], counter-clockwise positive."""
        return self._native.spins(out)

    def radii(self) -> np.ndarray:
        """Grain radii [m]."""
        return self._native.radii()

    def masses(self) -> np.ndarray:
        """Grain masses [kg]."""
        return self._native.masses()

    @property
    def gravity(self) -> tuple[float, float]:
        """Gravity [m/s^2]."""
        return self._native.gravity

    def ids(self) -> np.ndarray:
        """Stable grain ids: row k of every per-grain array is grain k."""
        return self._native.ids()

    def contacts(self) -> np.ndarray:
        """The contacts carrying force, one structured array of `CONTACT_DTYPE`."""
        t = self._native.contact_table()
        a = np.zeros(len(t["i"]), dtype=CONTACT_DTYPE)
        for name in CONTACT_DTYPE.names or ():
            a[name] = t[name]
        return a

    def joints(self) -> list[dict[str, Any]]:
        """The joints of a robot, in its file's order, each with its motor and its state after
        the last step (see the native docstring for the keys)."""
        return self._native.joints()

    def bodies(self) -> list[str]:
        """Names of the rigid bodies."""
        return self._native.bodies()

    def body(self, name: str) -> dict[str, Any]:
        """Pose, twist and wrench of body `name` (see the native docstring for the keys)."""
        return self._native.body(name)

    def set_torque(self, name: str, torque: float | None) -> None:
        """Applies `torque` [N m] to body `name` every step, in place of its drive's."""
        self._native.set_torque(name, torque)

    def set_force(self, name: str, force: tuple[float, float] | None) -> None:
        """Applies `force` [N] to body `name` every step, in place of its drive's."""
        self._native.set_force(name, force)

    def set_velocity(
        self,
        name: str,
        vx: float | None = None,
        vy: float | None = None,
        omega: float | None = None,
    ) -> None:
        """Sets body `name`'s velocity (prescribed: from now on; free: as a start)."""
        self._native.set_velocity(name, vx, vy, omega)

    def set_points(self) -> dict[str, float]:
        """The drives' set points now, each with its value (`{"omega": 2.0, "load": 19.6}`;
        iterating gives the names, as before)."""
        return dict(self._native.set_points())

    def set_point(self, name: str, value: float) -> None:
        """Changes a drive's set point (the wheel's `omega`, `slip`, ...) from the next step."""
        self._native.set_point(name, value)

    # -- observables ------------------------------------------------------------------------

    def record(self, columns: Sequence[str] | None = None, every: float | None = None) -> None:
        """Chooses what `history()` gives: these `timeseries.csv` columns (all: None), one row
        per `every` seconds (every row the bed takes: None)."""
        names = self._columns()
        if columns is not None:
            unknown = [c for c in columns if c not in names]
            if unknown:
                raise ValueError(
                    f"record: no column {', '.join(unknown)}; columns: {', '.join(names)}"
                )
        if every is not None and not every > 0:
            raise ValueError(f"record: every = {every}: must be > 0 s")
        self._record = (None if columns is None else list(columns), every)

    def history(self) -> dict[str, np.ndarray]:
        """The time series so far as a dict of arrays: the columns of `timeseries.csv`, the
        rows the bed has given (the wheel gives them every 256 steps, the pendulum, projectile
        and column at the end of their run)."""
        names, rows = self._table()
        columns, every = self._record
        if every is not None and len(rows):
            slot = np.floor(rows[:, 0] / every + 1e-9)
            keep = np.concatenate(([True], slot[1:] != slot[:-1]))
            rows = rows[keep]
        wanted = names if columns is None else columns
        return {c: rows[:, names.index(c)].copy() for c in wanted}

    def _columns(self) -> list[str]:
        return self._native.columns()

    def _table(self) -> tuple[list[str], np.ndarray]:
        names, rows = self._native.history_table()
        if self._earlier is not None:
            before = self._earlier[1]
            if len(rows):
                before = before[before[:, 0] < rows[0, 0] - 1e-12]
            rows = np.concatenate((before, rows)) if len(before) else rows
        return names, rows

    # -- saving -----------------------------------------------------------------------------

    def get_state(self) -> bytes:
        """The state in the saved-state format (`regolith state save`, `start_from`), taken at
        the bed's next safe point: at once for `bed` and `custom`, within 256 steps for the
        others (the sim moves on to it)."""
        return self._native.get_state()

    def set_state(self, state: bytes) -> None:
        """Continues from `state` (of the same scenario) instead of where this sim is."""
        if not isinstance(state, (bytes, bytearray)):
            raise TypeError(f"argument 'state': expected bytes, got {type(state).__name__}")
        self._native = _regolith.Sim(
            Scenario.from_toml(self._native.scenario_toml()),
            threads=self.threads,
            state=bytes(state),
        )
        self._earlier = None

    def __reduce__(self) -> tuple[Any, ...]:
        # The state is taken at the next safe point, so pickling moves the sim on to it.
        state = self.get_state()
        names, rows = self._table()
        return (
            _restore,
            (self.scenario_toml(), self.threads, state, names, rows, self._record),
        )

    def __repr__(self) -> str:
        return repr(self._native)


def _steps_at(t: float, dt: float) -> int:
    """The step count at time `t` (rounding as the CLI's durations do)."""
    if not math.isfinite(t):
        raise ValueError(f"t = {t}: must be finite")
    return max(0, round(t / dt))


def run_batch(
    scenario: Scenario,
    params: Sequence[Sequence[Any]] | np.ndarray,
    names: Sequence[str],
    observe: Sequence[str],
    workers: int | None = None,
    threads: int = 1,
    errors: str = "raise",
    model: str = "dem",
    maps: str | os.PathLike[str] | None = None,
    zeta: float | None = None,
) -> np.ndarray:
    """Runs one case per row of `params` (`names[k] = params[case][k]`, as `Scenario.set`)
    on `workers` native threads of `threads` threads each, the GIL released.

    Returns an array of shape (cases, len(observe), samples): the `timeseries.csv` columns
    `observe` of each case (cases shorter than the longest are padded with NaN). `errors`:
    "raise" (the first failed case raises) or "nan" (a failed case stays NaN, with a
    RuntimeWarning), for optimisers that should go on.

    `model="rft"` runs the same cases on the resistive-force surrogate instead of the DEM
    (as `regolith rft predict`: the same columns, a thousandth of the time), with the
    medium's maps from `maps` (an `rft.toml` of `regolith rft calibrate`) or the generic
    form scaled by `zeta` [N/m^3]; a design loop screens on it and re-runs the best cases
    with the DEM.
    """
    return _regolith.run_batch(
        scenario,
        params,
        list(names),
        list(observe),
        workers,
        threads,
        errors,
        model,
        None if maps is None else os.fspath(maps),
        zeta,
    )


def predict_rft(
    scenario: Scenario,
    maps: str | os.PathLike[str] | None = None,
    zeta: float | None = None,
    all: bool = False,
    element: float | None = None,
) -> dict[str, Any]:
    """Predicts `scenario` (a pendulum, a wheel or a robot) with resistive force theory, as
    `regolith rft predict` does: the body along its prescribed or integrated motion in a
    flat bed, with the DEM run's columns and summary figures.

    The medium's maps come from `maps` (an `rft.toml` of `regolith rft calibrate`; its
    every-coefficient fit when `all`) or the generic form scaled by `zeta` [N/m^3].
    `element`: the length of the outline's elements [m] (default: the grain radius).
    Returns a dict: "columns" (names), "series" (an array of rows x columns, as
    `timeseries.csv`) and "summary" (the figures of `summary.json`, None where RFT has no
    value).
    """
    columns, series, summary = _regolith.predict_rft(
        scenario, None if maps is None else os.fspath(maps), zeta, all, element
    )
    return {"columns": columns, "series": series, "summary": summary}

