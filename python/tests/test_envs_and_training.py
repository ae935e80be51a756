"""hfriq's environments as Gymnasium environments, and whole runs in Rust."""

import signal
import threading

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import hfriq


@pytest.mark.parametrize("name", sorted(hfriq.environments()))
def test_every_builtin_environment_passes_gymnasiums_checker(name):
    env = hfriq.make(name)
    check_env(env, skip_render_check=True)
    obs, _ = env.reset(seed=1)
    assert obs in env.observation_space


@pytest.mark.parametrize("name", sorted(hfriq.environments()))
def test_every_builtin_environment_is_in_gymnasiums_registry(name):
    import gymnasium

    env = gymnasium.make(f"hfriq/{name}")
    check_env(env.unwrapped, skip_render_check=True)
    ours, made = hfriq.make(name), env
    a, _ = ours.reset(seed=3)
    b, _ = made.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    action = np.array([1.0], dtype=np.float32) if name == "gym-pendulum" else 0
    for _ in range(5):
        (x, r, term, trunc, _), (y, s, term2, trunc2, _) = ours.step(action), made.step(action)
        np.testing.assert_array_equal(x, y)
        assert (r, term, trunc) == (s, term2, trunc2)
    env.close()


def test_render_mode_is_taken_and_only_none_supported():
    import warnings

    import gymnasium

    assert hfriq.HfriqEnv.metadata["render_modes"] == []
    env = gymnasium.make("hfriq/gym-cart-pole", render_mode=None)
    assert env.unwrapped.render_mode is None and env.render_mode is None
    assert hfriq.HfriqEnv("cart-pole", render_mode=None).render_mode is None
    for mode in ("rgb_array", "human"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # Gymnasium's own, that the mode is not in render_modes
            with pytest.raises(ValueError, match=f"^render_mode: '{mode}' is not supported \\(render modes: none\\); pass None$"):
                gymnasium.make("hfriq/gym-cart-pole", render_mode=mode)


def test_builtin_gym_environments_are_gymnasiums():
    import gymnasium

    ours, theirs = hfriq.make("gym-cart-pole"), gymnasium.make("CartPole-v1")
    a, _ = ours.reset(seed=5)
    b, _ = theirs.reset(seed=5)
    np.testing.assert_array_equal(a, b)
    for action in [0, 1, 1, 0, 1]:
        a, ra, ta, _, _ = ours.step(action)
        b, rb, tb, _, _ = theirs.step(action)
        np.testing.assert_array_equal(a, b)
        assert (ra, ta) == (rb, tb)


def test_train_gives_the_reference_run():
    run = hfriq.train("mountain-car", preset="friq-reference")
    assert (run["summary"]["episodes"], run["summary"]["rules"]) == (29, 110)
    assert [r["rules"] for r in run["episodes"][:5]] == [20, 29, 29, 42, 69]
    cart_pole = hfriq.train("cart-pole")
    assert (cart_pole["summary"]["episodes"], cart_pole["summary"]["rules"]) == (58, 182)


def test_ctrl_c_interrupts_a_long_rust_run_promptly(interrupt):
    interrupt.after(0.5)
    with pytest.raises(KeyboardInterrupt):
        # A run that cannot pass its stop test: it goes on until interrupted.
        hfriq.train("gym-acrobot", params={"episode.max_episodes": 100000, "convergence.min_reward": 1e9})
    interrupt.assert_prompt()


def test_an_interrupted_agent_is_left_after_its_last_whole_episode():
    params = {"episode.max_episodes": 100000, "convergence.min_reward": 1e9}
    agent = hfriq.Agent.for_builtin("gym-acrobot", params=params)
    timer = threading.Timer(0.3, lambda: signal.raise_signal(signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        agent.train()
    episodes = agent.summary()["episodes"]
    assert episodes > 0, "whole episodes ran before the interrupt"
    again = hfriq.Agent.for_builtin("gym-acrobot", params=params)
    again.train(max_episodes=episodes)
    assert again.summary() == agent.summary()
    assert again.rules == agent.rules, "no learning of the interrupted episode is kept"


def test_ctrl_c_interrupts_fit_on_a_python_environment(interrupt):
    import gymnasium

    class CountingSteps(gymnasium.Wrapper):
        steps = 0

        def step(self, action):
            CountingSteps.steps += 1
            return self.env.step(action)

    env = CountingSteps(gymnasium.make("CartPole-v1"))
    agent = hfriq.Agent.for_env(env, seed=1, params={"episode.max_episodes": 100000, "convergence.min_reward": 1e9})
    interrupt.after(0.5, note=lambda: CountingSteps.steps)
    with pytest.raises(KeyboardInterrupt):
        agent.fit(env)
    # The signal is looked at before every step: at most the step under way when it came ends.
    assert CountingSteps.steps - interrupt.noted <= 1
    # What it learned up to the interrupt is kept, and learning goes on from it.
    assert agent.episodes > 0
    assert len(agent.fit(env, max_episodes=2)) == 2
