"""The agent on Gymnasium environments: hfriq's twins, one it does not ship, and its own loop."""

import json
import subprocess

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces

import hfriq


class Corridor(gymnasium.Env):
    """A corridor hfriq does not ship: walk from 0 to 1 in steps of ±0.1; reward -1 a step,
    +10 at the end."""

    def __init__(self):
        self.observation_space = spaces.Box(low=np.array([0.0]), high=np.array([1.0]), dtype=np.float64)
        self.action_space = spaces.Discrete(2)
        self.x = 0.0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x = float(self.np_random.uniform(0.0, 0.2))
        return np.array([self.x]), {}

    def step(self, action):
        self.x = min(1.0, max(0.0, self.x + (0.1 if action == 1 else -0.1)))
        done = self.x >= 1.0
        return np.array([self.x]), (10.0 if done else -1.0), done, False, {}


def test_learning_on_gymnasium_cartpole_gives_the_cli_episodes(hfriq_binary):
    env = gymnasium.make("CartPole-v1")
    agent = hfriq.Agent.for_env(env, seed=1)
    records = agent.fit(env)
    out = subprocess.run(
        [hfriq_binary, "train", "--env", "gym-cart-pole", "--seed", "1", "-q", "--jsonl", "-"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    cli = [json.loads(line) for line in out.splitlines() if line.startswith('{"episode"')]
    assert [(r["steps"], r["reward"], r["rules"]) for r in records] == [
        (r["steps"], r["reward"], r["rules"]) for r in cli
    ]
    assert agent.converged and agent.summary()["episodes"] == len(cli)


def test_an_environment_hfriq_does_not_ship():
    env = Corridor()
    agent = hfriq.Agent.for_env(env, seed=3, params={"episode.max_steps": 100, "convergence.min_reward": 0.0})
    records = agent.fit(env, max_episodes=60)
    assert 1 <= len(records) <= 60
    # It learns to walk right: the last episodes are short.
    assert records[-1]["steps"] < 20, records[-5:]
    assert agent.greedy_action(np.array([0.5])) == 1
    assert agent.predict(np.array([0.5])) == (1, None), "stable-baselines3's (action, state)"
    q = agent.q_values(np.array([0.5]))
    assert q.shape == (2,) and q[1] > q[0]


def test_infinite_bounds_need_an_override():
    env = gymnasium.make("CartPole-v1").unwrapped
    env.spec = None  # not recognised as the twin: its own spaces
    with pytest.raises(ValueError, match=r"dimension 1 \(x1\)"):
        hfriq.Agent.for_env(env)
    agent = hfriq.Agent.for_env(env, bounds={1: (-3, 3), 3: (-3.5, 3.5)}, params={"episode.max_episodes": 2})
    rules = agent.params["rules"]
    # Not a twin: the generic friq-dense, a 4^4 grid for both actions, optimistic from its rewards.
    assert rules["grid_start"] and rules["optimistic_start"] and len(agent.rules) == 4**4 * 2
    assert len(agent.fit(env)) == 2
    assert min(r["q"] for r in agent.rules) > 100, "CartPole's +1 a step raised every rule to about 200"


def test_observations_must_be_finite_and_boxes_not_too_large():
    agent = hfriq.Agent.for_builtin("mountain-car")
    assert agent.train(max_episodes=0) == [] and agent.summary()["episodes"] == 0, "no episode"
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(ValueError, match=r"observation\[1\] is .*must be finite"):
            agent.greedy_action(np.array([-0.5, bad]))
        with pytest.raises(ValueError, match="must be finite"):
            agent.q_values(np.array([bad, 0.0]))
    for n in (24, 63, 64):
        box = gymnasium.spaces.Box(-1.0, 1.0, shape=(n,))
        env = gymnasium.make("CartPole-v1").unwrapped
        env.spec, env.observation_space = None, box
        with pytest.raises(ValueError, match=f"{n + 1} dimensions make 2\\^{n + 1} corner rules; at most 20"):
            hfriq.Agent.for_env(env)


def test_own_loop_with_act_and_observe_gives_the_same_episodes_as_fit():
    env = gymnasium.make("CartPole-v1")
    fitted = hfriq.Agent.for_env(env, seed=0)
    expected = fitted.fit(env, max_episodes=5)
    agent = hfriq.Agent.for_env(env, seed=0)
    records = []
    seed = 0
    for _ in range(5):
        obs, _ = env.reset(seed=seed)
        seed = None
        while True:
            action = agent.act(obs)
            next_obs, reward, terminated, truncated, _ = env.step(agent.gym_action(action))
            record = agent.observe(obs, action, reward, next_obs, terminated, truncated)
            obs = next_obs
            if record is not None:
                records.append(record)
                break
    assert records == expected
    with pytest.raises(ValueError, match="no episode under way"):
        agent.observe(obs, 0, 0.0, obs, False, False)


def test_rules_save_and_load(tmp_path):
    agent = hfriq.Agent.for_builtin("mountain-car")
    agent.train()
    rules = agent.rules
    assert len(rules) == 110 and {r["kind"] for r in rules} == {"corner", "learned"}
    arrays = agent.rule_arrays()
    assert arrays["antecedent"].shape == (110, 3) and arrays["q"].dtype == float
    path = tmp_path / "rules.json"
    agent.save(path)
    loaded = hfriq.Agent.load(path, "mountain-car")
    assert loaded.rules == rules
    state = np.array([-0.5, 0.0])
    assert loaded.greedy_action(state) == agent.greedy_action(state)
    np.testing.assert_array_equal(loaded.q_values(state), agent.q_values(state))


def test_experts_optimisation_and_the_validation_report(tmp_path, repo):
    agent = hfriq.Agent.for_builtin(
        "mountain-car", experts=repo / "experts/mountain_car/random.rules", optimize=True
    )
    agent.train()
    # With expert rules, Mountain car learns with its expert preset, hfriq.
    assert agent.summary()["episodes"] == 18 and agent.summary()["rules"] == 104
    fates = agent.validation()
    assert len(fates) == 17
    kinds = [f["fate"]["fate"] for f in fates]
    counts = tuple(kinds.count(k) for k in ("confirmed", "unverified", "corrected", "merged"))
    assert counts == (3, 4, 7, 3)
    agent.write_report(tmp_path / "r.md")
    assert "3 of 17 expert rules confirmed, 4 unverified, 7 corrected, 3 merged." in (tmp_path / "r.md").read_text()
    assert (tmp_path / "r.csv").exists() and (tmp_path / "r.svg").read_text().startswith("<svg")
    text = "if position is -0.5 and velocity is 0.0 then force is 1\n"
    assert len(hfriq.Agent.for_builtin("mountain-car", experts=text).rules) > 8


def test_stable_baselines3_names(tmp_path):
    import gymnasium

    env = gymnasium.make("CartPole-v1")
    agent = hfriq.Agent.for_env(env, seed=2)
    assert agent.learn(total_timesteps=600) is agent
    steps = agent.summary()["total_steps"]
    assert 600 <= steps < 600 + 500, "whole episodes, stopping at the first past the budget"
    observation, _ = env.reset(seed=5)
    action, state = agent.predict(observation, deterministic=True)
    assert state is None and action in (0, 1) and action == agent.gym_action(agent.greedy_action(observation))
    with pytest.raises(ValueError, match="deterministic=False"):
        agent.predict(observation, deterministic=False)
    with pytest.raises(ValueError, match="total_timesteps"):
        agent.learn(total_timesteps=-1)
    agent.learn(total_timesteps=0)
    assert agent.summary()["total_steps"] == steps, "no steps asked for, none taken"
    for bad in (-1, 2, 1.0, True):
        with pytest.raises(IndexError, match="is not an action index 0..1"):
            agent.gym_action(bad)
    # A .zip is a zip archive, and loads without naming the environment.
    path = tmp_path / "model.zip"
    agent.save(path)
    assert path.read_bytes()[:4] == b"PK\x03\x04"
    loaded = hfriq.Agent.load(path)
    assert loaded.rules == agent.rules
    assert loaded.predict(observation) == agent.predict(observation)
    # A built-in environment learns wholly in Rust by the same name.
    builtin = hfriq.Agent.for_builtin("gym-mountain-car", seed=1)
    builtin.learn(total_timesteps=1000)
    assert builtin.summary()["total_steps"] >= 1000


def test_the_core_speaks_by_field():
    """An environment's description and a run's summary are read by name, and a description
    Python gives is checked where it is made."""
    spec = hfriq._core.BuiltinEnv("gym-cart-pole").spec()
    assert (spec.name, spec.action_name, spec.actions, spec.time_limit, spec.terminal) == (
        "gym-cart-pole", "push", [-1.0, 1.0], 500, "failure")
    assert [o[0] for o in spec.observation][:2] == ["cart_position", "cart_velocity"]
    with pytest.raises(hfriq.ParameterError) as e:
        hfriq._core.EnvSpec(name="x", observation=[("a", 0.0, 1.0)], actions=[0.0, 1.0], terminal="sometimes")
    assert e.value.field == "terminal"
    agent = hfriq.Agent.for_builtin("mountain-car")
    agent.train(max_episodes=2)
    assert agent.summary()["episodes"] == 2 and agent.converged is False


def test_advising_expert_rules_choose_and_are_kept_by_save_and_load(tmp_path, repo):
    # On gym-cart-pole the expert rules advise (docs/design.md §5.8): no value changes, but
    # near an expert's state its push wins the greedy choice, and a saved agent keeps that.
    experts = repo / "experts/gym/cart-pole.rules"
    advised = hfriq.Agent.for_builtin("gym-cart-pole", experts=experts)
    alone = hfriq.Agent.for_builtin("gym-cart-pole")
    leaning_right = np.array([0.0, 0.0, 0.1, 0.0])
    leaning_left = np.array([0.0, 0.0, -0.1, 0.0])
    np.testing.assert_array_equal(advised.q_values(leaning_right), alone.q_values(leaning_right))
    assert alone.greedy_action(leaning_right) == 0, "a tie goes to the first push"
    assert (advised.greedy_action(leaning_right), advised.greedy_action(leaning_left)) == (1, 0)
    path = tmp_path / "advised.zip"
    advised.save(path)
    loaded = hfriq.Agent.load(path)
    assert loaded.greedy_action(leaning_right) == 1
    advised.train()
    assert advised.summary()["converged"] and advised.summary()["episodes"] <= 25


def test_predict_takes_a_single_observation_or_a_batch():
    env = gymnasium.make("CartPole-v1")
    agent = hfriq.Agent.for_env(env, seed=2)
    agent.learn(total_timesteps=300)
    batch = np.stack([env.reset(seed=s)[0] for s in range(5)])
    actions, state = agent.predict(batch)
    single = [agent.predict(row)[0] for row in batch]
    assert state is None and isinstance(actions, np.ndarray) and actions.shape == (5,)
    assert actions.tolist() == single and all(isinstance(a, int) for a in single)
    assert agent.predict(batch)[0].tolist() == single, "the same batch, the same actions"
    assert agent.predict(batch.tolist())[0].tolist() == single, "a list of rows is a batch"
    assert agent.predict(list(batch))[0].tolist() == single, "and a list of arrays"
    one, _ = agent.predict(batch[:1])
    assert one.shape == (1,) and one.tolist() == single[:1], "(1, 4) is a batch of one"
    assert agent.predict(np.zeros((0, 4)))[0].shape == (0,)
    # Rows are named by index.
    bad = batch.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match=r"^observation\[3\]\[2\] is NaN: observations must be finite$"):
        agent.predict(bad)
    with pytest.raises(ValueError, match=r"^observation\[1\]: an observation of 3 values where the environment has 4$"):
        agent.predict([[0.0] * 4, [0.0] * 3])
    # Single-observation queries say so.
    for call in (agent.greedy_action, agent.q_values):
        with pytest.raises(ValueError, match="^observation: a single observation of 4 values; predict takes a batch$"):
            call(batch)


def test_predict_on_a_batch_gives_box_actions_row_by_row():
    env = gymnasium.make("Pendulum-v1")
    agent = hfriq.Agent.for_env(env)
    batch = np.stack([env.reset(seed=s)[0] for s in range(3)])
    actions, _ = agent.predict(batch)
    assert actions.shape == (3, 1) and actions.dtype == env.action_space.dtype
    for row, action in zip(batch, actions):
        np.testing.assert_array_equal(action, agent.predict(row)[0])
        assert action in env.action_space


@pytest.mark.parametrize("bad, kind", [("10", "str"), (None, "None"), (float("nan"), "float"), (True, "bool")])
def test_total_timesteps_is_a_count(bad, kind):
    with pytest.raises(TypeError, match=f"^total_timesteps: expected an integer, got {kind}$"):
        hfriq.Agent.for_builtin("mountain-car").learn(total_timesteps=bad)
    with pytest.raises(hfriq.ParameterError, match="^total_timesteps: .* is too large$") as e:
        hfriq.Agent.for_builtin("mountain-car").learn(total_timesteps=2**70)
    assert e.value.field == "total_timesteps"


def test_total_timesteps_takes_numpy_integers():
    agent = hfriq.Agent.for_builtin("gym-mountain-car", seed=1)
    agent.learn(total_timesteps=np.int64(300))
    again = hfriq.Agent.for_builtin("gym-mountain-car", seed=1)
    again.learn(total_timesteps=300)
    assert agent.summary() == again.summary() and agent.summary()["total_steps"] >= 300


def test_act_checks_its_observation_mid_episode_too():
    agent = hfriq.Agent.for_builtin("mountain-car")
    first = agent.act([-0.5, 0.0])
    with pytest.raises(TypeError, match="^observation: expected a sequence of numbers, got str$"):
        agent.act("zz")
    with pytest.raises(ValueError, match=r"^observation\[0\] is NaN: observations must be finite$"):
        agent.act([float("nan"), 0.0])
    with pytest.raises(ValueError, match="^observation: an observation of 1 values where the environment has 2$"):
        agent.act((0.3,))
    assert agent.act([-0.5, 0.0]) == first, "a refused call leaves the episode as it was"


def test_observe_takes_only_bool_like_flags():
    agent = hfriq.Agent.for_builtin("mountain-car")
    obs = [-0.5, 0.0]
    action = agent.act(obs)
    for name, bad, error, said in (
        ("terminated", "yes", TypeError, "expected a bool, got str"),
        ("truncated", [], TypeError, "expected a bool, got list"),
        ("terminated", 0.0, TypeError, "expected a bool, got float"),
        ("truncated", None, TypeError, "expected a bool, got None"),
        ("terminated", 2, ValueError, r"2 is no bool \(True, False, 1 or 0\)"),
    ):
        flags = {"terminated": False, "truncated": False, name: bad}
        with pytest.raises(error, match=f"^{name}: {said}$"):
            agent.observe(obs, action, -1.0, obs, **flags)
    assert agent.summary()["total_steps"] == 0, "a refused step is not taken"
    # bools, numpy's, and 0 and 1 are flags.
    for terminated, truncated in ((False, np.bool_(False)), (0, np.int64(0)), (np.False_, 0)):
        assert agent.observe(obs, action, -1.0, obs, terminated, truncated) is None
        action = agent.act(obs)
    record = agent.observe(obs, action, -1.0, obs, np.True_, 0)
    assert record["terminated"] is True and record["truncated"] is False
    assert (record["episode"], record["steps"]) == (1, 4)
    action = agent.act(obs)
    assert agent.observe(obs, action, -1.0, obs, 0, 1)["truncated"] is True
