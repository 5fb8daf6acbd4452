"""Every message of whole recordings validates against its channel's JSON Schema.

The schemas are those the files carry (Foxglove's well-known ones and the recorder's own), read
back with the ``mcap`` package and checked with ``jsonschema``: a scene, a tracking run, a point
stabilizer, the actuated REMUS 100 in a current, line-of-sight missions (with a seabed), and a
run that fails part-way.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import auv
import pytest

mcap_reader = pytest.importorskip("mcap.reader")
jsonschema = pytest.importorskip("jsonschema")

RUNS = [
    ("book-4.3-approximate-linearization", None),
    ("book-4.5-point-stabilization", None),
    ("remus100-actuated-4.4-turn-current", 30.0),
    ("remus100-survey-ilos", 120.0),
    ("remus100-survey-altitude", 60.0),
    ("remus100-waypoints-ilos", 160.0),
]


def validate_file(path: Path) -> dict[str, int]:
    """Validates every message; the number of messages per topic."""
    counts: dict[str, int] = {}
    validators: dict[int, Any] = {}
    with path.open("rb") as f:
        reader = mcap_reader.make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert schema is not None and schema.encoding == "jsonschema"
            if schema.id not in validators:
                s = json.loads(schema.data)
                default = jsonschema.Draft202012Validator
                cls = jsonschema.validators.validator_for(s, default=default)
                cls.check_schema(s)
                validators[schema.id] = cls(s)
            validators[schema.id].validate(json.loads(message.data))
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return counts


@pytest.mark.parametrize(("name", "end"), RUNS)
def test_every_message_validates_against_its_schema(
    name: str, end: float | None, tmp_path: Path
) -> None:
    d = auv.Scenario.builtin(name).to_dict()
    if end is not None:
        d["time"]["end"] = end
    path = tmp_path / f"{name}.mcap"
    auv.simulate(d).to_mcap(path)
    counts = validate_file(path)
    assert counts["/auv/scene"] > 0 and counts["/auv/state"] > 0
    if "survey" in name or "waypoints" in name:
        assert counts["/auv/mission/scene"] == 1 and counts["/auv/guidance"] > 0


def test_a_failed_run_validates_too(tmp_path: Path) -> None:
    fixture = Path(__file__).parent / "scenarios" / "singular-compensator.toml"
    r = auv.simulate(auv.Scenario.from_toml(fixture), ignore_errors=True)
    assert not r.success
    path = tmp_path / "failed.mcap"
    r.to_mcap(path)
    counts = validate_file(path)
    assert counts["/auv/events"] >= 1
