"""Monte Carlo studies that travel: pickled results, and studies split over an executor (a
thread or process pool, a Dask cluster) that give the local study's numbers bit for bit."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from pathlib import Path
from typing import Any

import auv
import numpy as np
import pytest

COLUMNS = [
    "q0",
    "final_error",
    "max_error",
    "integral_squared_error",
    "control_effort",
    "t_end",
    "nfev",
    "added_mass_scale",
    "damping_scale",
    "failed",
]


def failing_study() -> dict[str, Any]:
    """book-4.4 started near its singularity: some runs of the study fail, others do not."""
    d = auv.Scenario.builtin("book-4.4").to_dict()
    d["time"]["end"] = 1.0
    d["initial"] = {"chained": [0.0, 8.0, 1.0, 0.0, 0.0, 0.0]}
    return {"scenario": d, "runs": 9, "seed": 4, "initial_spread": [0, 0, 0, 0.5, 0.5, 0.5]}


def assert_same_study(a: auv.MonteCarloResult, b: auv.MonteCarloResult) -> None:
    assert len(a) == len(b) and a.scenario == b.scenario
    for name in COLUMNS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for ea, eb in zip(a.errors, b.errors):
        assert (ea is None) == (eb is None)
        if ea is not None:
            assert type(ea) is type(eb) and str(ea) == str(eb)
            assert vars(ea).keys() == vars(eb).keys()
    sa, sb = a.summary(), b.summary()
    assert sa.keys() == sb.keys()
    for k in sa:
        assert sa[k] == sb[k] or (np.isnan(sa[k]) and np.isnan(sb[k])), k


def test_a_study_pickles_with_its_failures() -> None:
    study = auv.monte_carlo(**failing_study())
    assert 0 < study.failed.sum() < len(study)
    back = pickle.loads(pickle.dumps(study))
    assert_same_study(study, back)
    assert isinstance(back.errors[int(np.argmax(study.failed))], auv.AuvError)
    assert repr(back) == repr(study)
    pd = pytest.importorskip("pandas")
    pd.testing.assert_frame_equal(back.to_pandas(), study.to_pandas())


def test_a_remus100_study_pickles_its_plant_scales() -> None:
    d = auv.Scenario.builtin("remus100-4.3").to_dict()
    d["time"]["end"] = 1.0
    study = auv.monte_carlo(d, runs=3, seed=2, hydrodynamics_spread=0.1)
    back = pickle.loads(pickle.dumps(study))
    assert_same_study(study, back)
    assert np.isfinite(back.damping_scale).all()


@pytest.mark.parametrize("chunk_size", [None, 1, 4, 20])
def test_a_study_on_a_thread_pool_is_the_local_study(chunk_size: int | None) -> None:
    local = auv.monte_carlo(**failing_study())
    with ThreadPoolExecutor(max_workers=2) as pool:
        spread = auv.monte_carlo(**failing_study(), executor=pool, chunk_size=chunk_size)
    assert_same_study(local, spread)


def test_a_study_on_a_process_pool_is_the_local_study() -> None:
    local = auv.monte_carlo(**failing_study())
    with ProcessPoolExecutor(max_workers=2) as pool:
        spread = auv.monte_carlo(**failing_study(), executor=pool, chunk_size=2)
    assert_same_study(local, spread)


def test_bad_studies_are_rejected_before_anything_is_submitted() -> None:
    class Refuses:
        def submit(self, *args: Any) -> Any:
            raise AssertionError("submitted")

    s = auv.Scenario.builtin("book-4.3")
    with pytest.raises(ValueError, match="mass_spread"):
        auv.monte_carlo(s, runs=2, mass_spread=1.5, executor=Refuses())
    with pytest.raises(ValueError, match="hydrodynamics_spread"):
        auv.monte_carlo(s, runs=2, hydrodynamics_spread=0.2, executor=Refuses())
    with pytest.raises(ValueError, match="chunk_size"):
        auv.monte_carlo(s, runs=2, executor=Refuses(), chunk_size=0)


def test_a_study_on_a_dask_local_cluster_is_the_local_study(tmp_path: Path) -> None:
    distributed = pytest.importorskip("dask.distributed")
    import dask

    local = auv.monte_carlo(**failing_study())
    with (
        # The workers' scratch space, which would otherwise stay in /tmp/dask-scratch-space.
        dask.config.set({"temporary-directory": str(tmp_path)}),
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        spread = auv.monte_carlo(**failing_study(), executor=client, chunk_size=3)
    assert_same_study(local, spread)
