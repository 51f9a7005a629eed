"""Per-pair material tables from Python: as a dotted key or a nested dict, on the bed, the
custom and the robot kinds, checked as the CLI checks them."""

from __future__ import annotations

import pytest

import regolith
from conftest import BED

WALL = {"friction": 0.2, "rolling_friction": 0.1, "restitution": 0.5}


def pair_section(s: regolith.Scenario, pair: str) -> str:
    toml = s.to_toml()
    head = f'[material.pair."{pair}"]\n'
    assert head in toml, toml
    return toml.split(head, 1)[1].split("\n\n", 1)[0]


def test_a_pair_table_as_a_dotted_key_or_a_nested_dict_is_the_same():
    dotted = regolith.Scenario.builtin("bed", {**BED, "material.pair.grain_wall": WALL})
    nested = regolith.Scenario.builtin("bed", {**BED, "material": {"pair": {"grain_wall": WALL}}})
    section = pair_section(dotted, "grain_wall")
    assert "friction = 0.2" in section
    assert "rolling_friction = 0.1" in section
    assert "restitution = 0.5" in section
    assert pair_section(nested, "grain_wall") == section
    # The resolved file reads back to the same scenario.
    again = regolith.Scenario.from_toml(dotted.to_toml())
    assert again.to_toml() == dotted.to_toml()


def test_the_robot_kind_takes_pair_tables():
    s = regolith.Scenario.builtin("hexapod", {"material.pair.grain_body": {"friction": 0.3}})
    assert "friction = 0.3" in pair_section(s, "grain_body")
    sim = regolith.Sim(regolith.Scenario.builtin("hexapod", {
        "settle_time": 0.002,
        "duration": 0.002,
        "material.pair.grain_body": {"friction": 0.3},
    }))
    sim.step(5)
    assert sim.time > 0


def test_a_bad_pair_key_is_a_value_error_naming_it():
    with pytest.raises(ValueError, match=r"material.pair.grain_wall.rolling_friction = -1"):
        regolith.Scenario.builtin("bed", {"material.pair.grain_wall": {"rolling_friction": -1.0}})
    with pytest.raises(ValueError, match="unknown pair `grain_wal`"):
        regolith.Scenario.builtin("bed", {"material": {"pair": {"grain_wal": WALL}}})
