"""``auv.gym``: Gymnasium's checker, seeded determinism, the vector environment equal to the
single one step for step, the baseline policy against random actions, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import auv  # noqa: E402
from auv.gym import BaselinePolicy, PathFollowEnv, PathFollowVectorEnv  # noqa: E402


def test_the_environments_pass_gymnasiums_checker() -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(PathFollowEnv(), skip_render_check=True)
    check_env(PathFollowEnv("remus100-survey-altitude", obs_noise=0.01), skip_render_check=True)
    env = gymnasium.make("auv/PathFollow-v0", dt=0.2)
    assert isinstance(env.unwrapped, PathFollowEnv)
    vec = gymnasium.make_vec(
        "auv/PathFollow-v0", num_envs=2, vectorization_mode="vector_entry_point"
    )
    assert isinstance(vec.unwrapped, PathFollowVectorEnv) and vec.num_envs == 2


def rollout(env: PathFollowEnv, seed: int, steps: int) -> tuple[np.ndarray, np.ndarray]:
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    observations, rewards = [obs], []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-0.3, 0.3, 5))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards)


def test_seeded_runs_are_reproducible_bit_for_bit() -> None:
    a = rollout(PathFollowEnv(obs_noise=0.05), 7, 200)
    b = rollout(PathFollowEnv(obs_noise=0.05), 7, 200)
    c = rollout(PathFollowEnv(obs_noise=0.05), 8, 200)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    assert not np.array_equal(a[0][0], c[0][0])


def test_the_vector_environment_equals_the_single_ones_step_for_step() -> None:
    seeds = [3, 4, 5]
    # A narrow corridor ends some episodes early, so the autoreset is exercised too.
    kw = {"corridor": 4.0, "start_offset": 6.0}
    vec = PathFollowVectorEnv(3, **kw)
    singles = [PathFollowEnv(**kw) for _ in seeds]
    obs_v, _ = vec.reset(seed=seeds)
    obs_s = [env.reset(seed=s)[0] for env, s in zip(singles, seeds)]
    np.testing.assert_array_equal(obs_v, np.stack(obs_s))
    rng = np.random.default_rng(0)
    done = [False] * 3
    ended = 0
    for _ in range(300):
        actions = rng.uniform(-0.2, 0.2, (3, 5)).astype(np.float32)
        obs_v, rew_v, term_v, trunc_v, _ = vec.step(actions)
        for i, env in enumerate(singles):
            if done[i]:
                # The vector environment restarts this one now: so does the single one.
                obs, _ = env.reset()
                reward, term, trunc = 0.0, False, False
            else:
                obs, reward, term, trunc, _ = env.step(actions[i])
            np.testing.assert_array_equal(obs_v[i], obs)
            assert rew_v[i] == reward and term_v[i] == term and trunc_v[i] == trunc
            done[i] = term or trunc
            ended += int(done[i])
    assert ended > 0


def test_the_baseline_flies_the_mission_and_random_actions_do_not() -> None:
    env = PathFollowEnv(start_offset=0.0, heading_noise=0.0)
    policy = BaselinePolicy(env)
    obs, _ = env.reset(seed=0)
    s0 = env.unwrapped.state[17]
    total, penalty, info, cross = 0.0, 0.0, {}, []
    for _ in range(10_000):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        # The reward's track penalty, from the (noise-free) observation.
        penalty += 0.05 * (float(obs[0]) ** 2 + float(obs[1]) ** 2) * 0.1
        cross.append((info["leg"], abs(obs[0])))
        if terminated or truncated:
            break
    assert info.get("reason") == "done" and info.get("is_success")
    # The return is the progress along the path less the penalty; the whole path was flown,
    # within half a metre of the track on the second half of the last leg (as the Rust test).
    length = env.unwrapped._fleet.task.path_length
    assert info["s"] >= length
    assert total == pytest.approx(info["s"] - s0 - penalty, rel=1e-5)
    last = [e for leg, e in cross if leg == 3]
    assert max(last[len(last) // 2 :]) < 0.5
    rand = PathFollowEnv(start_offset=0.0, heading_noise=0.0)
    rand.action_space.seed(0)
    rand.reset(seed=0)
    random_total = 0.0
    for _ in range(10_000):
        _, reward, terminated, truncated, _ = rand.step(rand.action_space.sample())
        random_total += reward
        if terminated or truncated:
            break
    assert random_total < 0.5 * total


def test_bad_input_is_named() -> None:
    with pytest.raises(ValueError, match="dt"):
        PathFollowEnv(dt=0.0)
    with pytest.raises(ValueError, match="corridor"):
        PathFollowEnv(corridor=-1.0)
    with pytest.raises(auv.ScenarioError, match="controller"):
        PathFollowEnv("book-4.3")
    env = PathFollowEnv()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="actions must be finite"):
        env.step(np.full(5, np.nan))
    with pytest.raises(ValueError, match="num_envs"):
        PathFollowVectorEnv(0)


def test_the_kinematic_environment_passes_the_checker_and_its_baseline_tracks() -> None:
    from auv.gym import TrackEnv
    from gymnasium.utils.env_checker import check_env

    check_env(TrackEnv(), skip_render_check=True)
    check_env(TrackEnv(inputs="chained", obs_noise=0.01), skip_render_check=True)
    check_env(TrackEnv("book-4.5-point-stabilization", dt=0.05), skip_render_check=True)
    assert isinstance(gymnasium.make("auv/Track-v0").unwrapped, TrackEnv)

    def episode(env: TrackEnv, policy: object, seed: int) -> tuple[float, dict]:
        obs, _ = env.reset(seed=seed)
        total = 0.0
        while True:
            obs, reward, terminated, truncated, info = env.step(policy(obs))  # type: ignore[operator]
            total += reward
            if terminated or truncated:
                return total, info

    env = TrackEnv()
    baseline, info = episode(env, BaselinePolicy(env), 0)
    # The whole run, tracked: the position error at the end is small.
    assert info["t"] == pytest.approx(env.tf) and "reason" not in info
    assert np.linalg.norm(env.unwrapped.state[:3] - env._task.reference(env._t)[0][:3]) < 0.05
    env.action_space.seed(0)
    random, _ = episode(env, lambda obs: env.action_space.sample(), 0)
    assert random < baseline <= 0.0
    # Seeded runs repeat bit for bit.
    other = TrackEnv()
    again, _ = episode(other, BaselinePolicy(other), 0)
    assert again == baseline


def test_the_kinematic_environment_ends_at_a_singularity() -> None:
    from auv.gym import TrackEnv

    # Chained inputs need the chained form: heading east, cos ψ cos θ = 0, it is singular.
    env = TrackEnv(inputs="chained")
    env.reset(seed=0, options={"q0": [0.0, 0.0, 1.0, 0.0, 0.0, np.pi / 2]})
    _, _, terminated, truncated, info = env.step(np.array([0.1, 0.0, 0.0, 0.0]))
    assert terminated and not truncated and info["reason"] == "singularity"
    assert isinstance(info["error"], auv.SingularityError)
    # Leaving the box ends the episode too.
    env = TrackEnv(box=0.5)
    env.reset(seed=0)
    _, _, terminated, _, info = env.step(np.array([-1.0, 0.0, 0.0, 0.0]))
    assert terminated and info["reason"] == "box"
    with pytest.raises(ValueError, match="inputs"):
        TrackEnv(inputs="thrust")
    with pytest.raises(auv.ScenarioError, match="model"):
        TrackEnv("remus100-4.3")


def test_the_kinematic_vector_environment_equals_the_single_ones_step_for_step() -> None:
    from auv.gym import TrackEnv, TrackVectorEnv

    seeds = [1, 2, 3, 4]
    # A small box ends episodes under random actions, so the autoreset is exercised too.
    kw = {"box": 0.4, "obs_noise": 0.01, "inputs": "chained"}
    vec = TrackVectorEnv(4, **kw)
    singles = [TrackEnv(**kw) for _ in seeds]
    obs_v, _ = vec.reset(seed=seeds)
    obs_s = [env.reset(seed=s)[0] for env, s in zip(singles, seeds, strict=True)]
    np.testing.assert_array_equal(obs_v, np.stack(obs_s))
    rng = np.random.default_rng(1)
    done = [False] * 4
    ended = 0
    for _ in range(200):
        actions = rng.uniform(-0.5, 0.5, (4, 4)).astype(np.float32)
        obs_v, rew_v, term_v, trunc_v, info_v = vec.step(actions)
        for i, env in enumerate(singles):
            if done[i]:
                obs, _ = env.reset()
                reward, term, trunc, info = 0.0, False, False, {}
            else:
                obs, reward, term, trunc, info = env.step(actions[i])
            np.testing.assert_array_equal(obs_v[i], obs)
            assert rew_v[i] == reward and term_v[i] == term and trunc_v[i] == trunc
            if term:
                assert info_v["_reason"][i] and info_v["reason"][i] == info["reason"]
            done[i] = term or trunc
            ended += int(done[i])
    assert ended > 0
    vec = gymnasium.make_vec("auv/Track-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(vec.unwrapped, TrackVectorEnv)


def test_the_baseline_tracks_on_every_vehicle_of_the_vector_environment() -> None:
    from auv.gym import TrackVectorEnv

    vec = TrackVectorEnv(3)
    policy = BaselinePolicy(vec)
    obs, _ = vec.reset(seed=0)
    steps = int(round((vec._env.tf - vec._env.t0) / vec._env.dt))
    for _ in range(steps):
        obs, _, terminated, truncated, _ = vec.step(policy(obs))
        assert not terminated.any()
    assert truncated.all()
    # At the end every vehicle is on the reference: the position part of the observation.
    assert np.abs(obs[:, :3]).max() < 0.05
    with pytest.raises(ValueError, match="num_envs"):
        TrackVectorEnv(0)
    with pytest.raises(ValueError, match="finite"):
        vec.step(np.full((3, 4), np.nan))
