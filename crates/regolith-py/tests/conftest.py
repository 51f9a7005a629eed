"""Shared fixtures: the `regolith` binary to compare with, and short scenarios."""

from __future__ import annotations

import os
import pathlib

import pytest

import regolith

REPO = pathlib.Path(__file__).resolve().parents[3]

#: A bed of about a thousand grains that settles in 200 steps (about 0.1 s).
BED = {"settle_time": 0.02, "output.interval": 0.002}
#: The default wheel, settled and driven briefly (about a second).
WHEEL = {"settle_time": 0.03, "duration": 0.06, "output.interval": 0.005}


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `regolith` binary (REGOLITH_BIN, as the cargo test that runs pytest sets it)."""
    path = pathlib.Path(os.environ.get("REGOLITH_BIN", REPO / "target/release/regolith"))
    assert path.is_file(), f"{path}: build it with cargo build --release (or set REGOLITH_BIN)"
    return path


def bed() -> regolith.Scenario:
    return regolith.Scenario.builtin("bed", BED)


def wheel() -> regolith.Scenario:
    return regolith.Scenario.builtin("wheel", WHEEL)
