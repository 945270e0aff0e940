"""opapack.Env (the Gymnasium API) and opapack.Planner."""

import threading

import numpy as np
import pytest

import opapack


def check_observation(env, obs):
    space = env.observation_space
    assert set(obs) == set(space)
    for key, array in obs.items():
        assert array.shape == space[key]["shape"], key
        assert array.dtype == np.dtype(space[key]["dtype"]), key
        assert (array >= space[key]["low"]).all() and (array <= space[key]["high"] + 1e-6).all(), key


def check_candidates(env, obs, info):
    c = info["candidates"]
    n = len(c["slot"])
    for key in ("orientation", "z_m", "cell", "position_m"):
        assert len(c[key]) == n, key
    if n:
        assert c["slot"].max() < len(info["buffer"])
        assert obs["fits"][np.unique(c["slot"])].all()  # only objects that fit have candidates
        assert (c["z_m"] >= 0).all() and (c["z_m"] <= env.container_m[2]).all()
        np.testing.assert_allclose(c["position_m"][:, :2], c["cell"] * env.cell_m, rtol=1e-6)


def random_episode(env, seed, rng_seed):
    rng = np.random.default_rng(rng_seed)
    obs, info = env.reset(seed=seed)
    rewards, actions = [], []
    terminated = False
    while not terminated:
        check_observation(env, obs)
        check_candidates(env, obs, info)
        action = int(rng.integers(len(info["candidates"]["slot"])))
        obs, reward, terminated, truncated, info = env.step(action)
        assert truncated is False
        assert np.isfinite(reward)
        assert reward == pytest.approx(sum(info["reward_terms"].values()))
        rewards.append(reward)
        actions.append(action)
    assert info["steps"] == len(rewards) == len(env.placements())
    assert len(info["candidates"]["slot"]) == 0
    return rewards, obs


def test_a_random_policy_plays_a_whole_episode():
    env = opapack.Env(subset="kitchen", seed=5, sequence_length=40)
    rewards, obs = random_episode(env, 5, 1)
    assert len(rewards) >= 5
    assert obs["H_C"].max() > 0
    with pytest.raises(opapack.UsageError, match="terminated"):
        env.step(0)


def test_candidate_features_are_the_learned_policies_inputs():
    env = opapack.Env(subset="kitchen", seed=6, sequence_length=20)
    obs, info = env.reset()
    features = env.candidate_features()
    n = len(info["candidates"]["slot"])
    assert features["pose"].shape == (n, 5) and features["place"].shape == (n, 16)
    # place feature 2 is z / H and feature 9 "on the floor", for every candidate
    np.testing.assert_allclose(features["place"][:, 2], info["candidates"]["z_m"] / env.container_m[2], rtol=1e-5, atol=1e-7)
    np.testing.assert_array_equal(features["place"][:, 9], (info["candidates"]["z_m"] <= 0.001).astype(np.float32))
    assert env.candidate_features()["place"].tobytes() == features["place"].tobytes()
    obs, reward, terminated, truncated, info = env.step(0)
    assert len(env.candidate_features()["pose"]) == len(info["candidates"]["slot"])  # recomputed for the new step


def test_the_same_seeds_give_the_same_episode():
    a = random_episode(opapack.Env(subset="kitchen", sequence_length=40), 9, 2)
    b = random_episode(opapack.Env(subset="kitchen", sequence_length=40), 9, 2)
    assert a[0] == b[0]
    for key in a[1]:
        np.testing.assert_array_equal(a[1][key], b[1][key])


def test_resets_walk_through_the_runs_sequences():
    env = opapack.Env(subset="kitchen", seed=3, sequence_length=20)
    env.reset()
    first = env.sequence()
    _, info = env.reset()
    assert info["sequence_index"] == 1 and env.sequence() != first
    _, info = env.reset(seed=3)
    assert info["sequence_index"] == 0 and env.sequence() == first


def test_an_hm_episode_matches_opapack_pack():
    env = opapack.Env(subset="kitchen", seed=7)
    planner = opapack.Planner("hm")
    obs, info = env.reset()
    terminated = False
    while not terminated:
        action = planner.decide(env)
        assert action is not None
        obs, reward, terminated, truncated, info = env.step(action)
    assert planner.decide(env) is None
    packed = opapack.pack("hm", subset="kitchen", seed=7)["placements"]
    ours = env.placements()
    assert [(p["object"], p["orientation"], tuple(p["cell"]), p["z_m"]) for p in packed] == \
           [(p["object"], p["orientation"], p["cell"], p["z_m"]) for p in ours]


def test_a_learned_planner_chooses_among_the_candidates():
    env = opapack.Env(subset="kitchen", seed=4, sequence_length=20)
    planner = opapack.Planner("opa")
    obs, info = env.reset()
    action = planner.decide(env)
    assert isinstance(action, int) and 0 <= action < len(info["candidates"]["slot"])
    env.step(action)
    with pytest.raises(opapack.UsageError, match="unknown method"):
        opapack.Planner("nope")


def test_placement_actions_and_their_errors():
    env = opapack.Env(subset="kitchen", seed=2, sequence_length=20)
    obs, info = env.reset()
    c = info["candidates"]
    slot, orientation, (x, y) = int(c["slot"][0]), int(c["orientation"][0]), c["cell"][0]
    with pytest.raises(opapack.UsageError, match="orientation 99"):
        env.step((slot, 99, int(x), int(y)))
    with pytest.raises(opapack.UsageError, match=r"outside the \d+ x \d+ grid"):
        env.step((slot, orientation, 1000, 0))
    with pytest.raises(opapack.UsageError, match="action=-1"):
        env.step(-1)
    with pytest.raises(opapack.UsageError, match="outside the"):
        env.step(len(c["slot"]))
    with pytest.raises(opapack.UsageError, match="neither an index"):
        env.step("left")
    obs, reward, terminated, truncated, info = env.step((slot, orientation, int(x), int(y)))
    assert env.placements()[0]["cell"] == (int(x), int(y))


def test_reward_weights_and_keywords_are_checked():
    env = opapack.Env(subset="kitchen", seed=1, sequence_length=30, reward_weights={"theta": 1.0, "lambda": 0.0, "beta": 0.0})
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(0)
    assert info["reward_terms"]["fragility"] == 0 and info["reward_terms"]["avoidance"] == 0
    assert reward == pytest.approx(info["reward_terms"]["compactness"]) and reward > 0
    with pytest.raises(opapack.UsageError, match="unknown keyword 'gamma'"):
        opapack.Env(reward_weights={"gamma": 1})
    with pytest.raises(opapack.UsageError, match=r"beta=-1 is not"):
        opapack.Env(reward_weights={"beta": -1})
    with pytest.raises(opapack.UsageError, match="unknown keyword 'safety'"):
        opapack.Env(safety="hard")
    with pytest.raises(opapack.UsageError, match="buffer=0"):
        opapack.Env(buffer=0)
    with pytest.raises(opapack.UsageError, match="reset"):
        opapack.Planner("hm").decide(opapack.Env(subset="kitchen"))


def test_physics_settles_every_placement():
    env = opapack.Env(subset="kitchen", seed=8, sequence_length=6, physics="bullet")
    obs, info = env.reset()
    for _ in range(3):
        if not len(info["candidates"]["slot"]):
            break
        obs, reward, terminated, truncated, info = env.step(0)
        assert info["fallen"] >= 0 and info["moved"] >= 0
    assert len(env.placements()) >= 1 and obs["H_C"].max() > 0


def test_environments_step_in_parallel_threads_with_the_same_results():
    def run(out, index):
        out[index] = random_episode(opapack.Env(subset="kitchen", sequence_length=30), 21 + index, index)[0]

    sequential = [None, None]
    for i in range(2):
        run(sequential, i)
    parallel = [None, None]
    threads = [threading.Thread(target=run, args=(parallel, i)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == sequential
