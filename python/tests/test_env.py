"""NavEnv: the Gymnasium API's semantics, and a step that is a step of `ofnav run`."""

import numpy as np
import pytest

import ofnav
from ofnav.env import contains


@pytest.fixture(scope="module")
def s2(source_dir):
    return ofnav.load_scenario(source_dir / "scenarios" / "s2.yaml")


def test_reset_and_step_follow_the_gymnasium_signatures(s2):
    env = ofnav.NavEnv(s2, run_seed=7)
    obs, info = env.reset()
    assert isinstance(info, dict) and info["run_seed"] == 7 and info["outcome"] is None
    assert contains(env.observation_space, obs)
    assert obs.dtype == np.float32 and obs.shape == (15,)
    out = env.step(np.array([0.5, 0.0]))
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert contains(env.observation_space, obs)
    assert isinstance(reward, float) and type(terminated) is bool and type(truncated) is bool
    # One step from rest: v is limited to a_max dt = 0.05 m/s (eq. 8).
    assert info["applied"] == pytest.approx((0.05, 0.0))
    assert env.action_space["shape"] == (2,) and env.action_space["high"][0] == 1.0


def drive_with_ofmpc(env):
    obs, info = env.reset()
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(np.array([1.0, 0.0]))
        total += reward
        steps += 1
        if terminated or truncated:
            return info, total, steps


@pytest.mark.parametrize("seed", [3, 7, 11])
def test_the_residual_identity_reproduces_ofnav_run_with_ofmpc(s2, seed):
    # beta_v = 1, delta_omega = 0 sends OFMPC's own command: the episode of
    # `ofnav run --config improved-astar+ofmpc --seed SEED`, step for step.
    env = ofnav.NavEnv(s2, run_seed=seed, controller_base="ofmpc")
    info, total, steps = drive_with_ofmpc(env)
    expected = ofnav.run_episode(s2, seed, config="improved-astar+ofmpc", trace=False)
    assert info["outcome"] == expected.outcome
    assert steps == expected.steps
    # Reward: progress (at most the path's length) + time cost + the outcome's bonus.
    r = env.reward
    bonus = {ofnav.EpisodeOutcome.SUCCESS: r.success, ofnav.EpisodeOutcome.TIMEOUT: r.timeout}
    rest = total - steps * r.time - bonus.get(expected.outcome, r.collision)
    assert -1e-9 <= rest <= info["path_length_m"] + 1e-9


def test_seeds_select_the_episodes_of_ofnav_eval(s2):
    env = ofnav.NavEnv(s2)
    env.reset(seed=5)
    first = env.run_seed
    env.reset()
    second = env.run_seed
    assert (first, second) == (ofnav.run_seed(5, 0), ofnav.run_seed(5, 1))
    env.reset(seed=5)
    assert env.run_seed == first  # reseeding restarts the sequence
    env.reset(options={"run_seed": 42})
    assert env.run_seed == 42
    with pytest.raises(ValueError, match="unknown key"):
        env.reset(options={"seed": 1})


def test_the_same_seed_gives_the_same_trajectory(s2):
    def rollout():
        env = ofnav.NavEnv(s2, run_seed=9, observation="raw")
        obs, _ = env.reset()
        poses = [obs["pose"]]
        rng = np.random.default_rng(0)
        for _ in range(50):
            obs, _, terminated, truncated, _ = env.step(rng.uniform([0, -0.3], [1, 0.3]))
            poses.append(obs["pose"])
            if terminated or truncated:
                break
        return np.array(poses)

    assert np.array_equal(rollout(), rollout())


def test_raw_observations_hold_the_state(s2):
    env = ofnav.NavEnv(s2, run_seed=7, observation="raw")
    obs, _ = env.reset()
    inst = s2.instantiate(7)
    assert np.allclose(obs["pose"], tuple(inst.start))
    assert np.allclose(obs["goal"], inst.goal)
    assert np.array_equal(obs["obstacles"], inst.obstacles)
    assert obs["present"].all()
    assert contains(env.observation_space, {k: obs[k] for k in env.observation_space["spaces"]})


def test_truncation_at_the_step_limit(tmp_path, source_dir):
    short = tmp_path / "short.yaml"
    short.write_text(f"base: {source_dir / 'scenarios' / 's1.yaml'}\nmax_steps: 5\n")
    env = ofnav.NavEnv(short, run_seed=1)
    env.reset()
    flags = [env.step([0.2, 0.0])[2:4] for _ in range(5)]
    assert flags[:4] == [(False, False)] * 4
    assert flags[4] == (False, True)  # truncated, not terminated
    with pytest.raises(RuntimeError, match="call reset"):
        env.step([0.2, 0.0])


def test_a_collision_terminates_with_the_penalty(s2):
    # Drive straight at full speed, ignoring the path: the robot hits something on most seeds.
    for seed in range(20):
        env = ofnav.NavEnv(s2, run_seed=seed)
        obs, info = env.reset()
        while True:
            obs, reward, terminated, truncated, info = env.step([1.0, 0.3])
            if terminated or truncated:
                break
        if info["outcome"] in (ofnav.EpisodeOutcome.COLLISION_STATIC,
                               ofnav.EpisodeOutcome.COLLISION_DYNAMIC):
            assert terminated and not truncated
            assert reward <= env.reward.collision + env.reward.time + 0.05 + 1e-9
            return
    pytest.fail("no collision in 20 seeds while circling")


def test_bad_actions_and_arguments_are_value_errors(s2):
    env = ofnav.NavEnv(s2, run_seed=1)
    env.reset()
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="finite"):
        env.step([np.nan, 0.0])
    with pytest.raises(ValueError, match="controller_base"):
        ofnav.NavEnv(s2, controller_base="mppi")
    with pytest.raises(ValueError, match="observation"):
        ofnav.NavEnv(s2, observation="pixels")
