"""``Result.to_mcap``: the recording holds exactly the numbers of ``auv.simulate``.

Read back with the ``mcap`` package from PyPI (the reader Foxglove's own tools use).
"""

from __future__ import annotations

import json
from pathlib import Path

import auv
import numpy as np
import pytest

mcap_reader = pytest.importorskip("mcap.reader")

Q_FIELDS = ("x", "y", "z", "roll", "pitch", "yaw")


def read(path: Path) -> dict[str, list[tuple[int, dict]]]:
    out: dict[str, list[tuple[int, dict]]] = {}
    with path.open("rb") as f:
        reader = mcap_reader.make_reader(f)
        for _schema, channel, message in reader.iter_messages():
            out.setdefault(channel.topic, []).append((message.log_time, json.loads(message.data)))
        summary = reader.get_summary()
    assert summary is not None and summary.statistics is not None
    return out


BOOK = ["book-4.3-approximate-linearization", "book-4.4-dynamic-feedback"]
TOPICS = {"/tf", "/auv/pose", "/auv/path", "/auv/reference_path", "/auv/events", "/auv/state"}


@pytest.mark.parametrize("name", BOOK)
def test_recording_equals_simulate(name: str, tmp_path: Path) -> None:
    result = auv.simulate(auv.Scenario.builtin(name))
    path = tmp_path / f"{name}.mcap"
    info = result.to_mcap(path)
    assert info["samples"] == len(result.t) and info["messages"] > 3 * len(result.t)
    topics = read(path)
    assert set(topics) >= TOPICS
    states = topics["/auv/state"]
    assert len(states) == len(result.t)
    times = np.array([t for t, _ in states]) / 1e9
    np.testing.assert_allclose(times, result.t, atol=1e-9)
    q = np.array([[m["q"][k] for k in Q_FIELDS] for _, m in states])
    np.testing.assert_array_equal(q, result.q)
    x = np.array([[m["x"][f"x{i}"] for i in range(1, 7)] for _, m in states])
    np.testing.assert_array_equal(x, result.x)
    u = np.array([[m["u"][f"u{i}"] for i in range(1, 5)] for _, m in states])
    np.testing.assert_array_equal(u, result.u)
    err_y = np.array([m["error"]["y"] for _, m in states])
    np.testing.assert_allclose(err_y, result.q_error[:, 1], atol=1e-15)


def test_a_failed_run_records_its_data_and_the_singularity(tmp_path: Path) -> None:
    fixture = Path(__file__).parent / "scenarios" / "singular-compensator.toml"
    with pytest.raises(auv.SingularityError) as info:
        auv.simulate(auv.Scenario.from_toml(fixture))
    partial = info.value.result
    path = tmp_path / "failed.mcap"
    partial.to_mcap(path)
    topics = read(path)
    assert len(topics["/auv/state"]) == len(partial.t) > 0
    events = [m["message"] for _, m in topics["/auv/events"]]
    assert any("zeta1_zero" in e for e in events), events


def test_unwritable_path_is_an_os_error(tmp_path: Path) -> None:
    result = auv.simulate(auv.Scenario.builtin("book-4.3"), t_eval=[0.0, 1.0])
    with pytest.raises(OSError):
        result.to_mcap(tmp_path / "no-such-dir" / "x.mcap")
