"""Errors arrive as documented Python exceptions."""

import pytest

import hfriq


def test_a_bad_parameter_names_its_field():
    with pytest.raises(hfriq.ParameterError) as e:
        hfriq.Agent.for_builtin("mountain-car", params={"update.alpha": 2.0})
    assert e.value.field == "update.alpha" and isinstance(e.value, ValueError)
    with pytest.raises(hfriq.ParameterError) as e:
        hfriq.Agent.for_builtin("mountain-car", params={"update.nope": 1})
    assert e.value.field == "update.nope"
    with pytest.raises(hfriq.ParameterError, match="unknown preset"):
        hfriq.Agent.for_builtin("mountain-car", preset="nope")
    with pytest.raises(hfriq.ParameterError, match="unknown environment"):
        hfriq.make("nope")


def test_bad_expert_rules_are_located(tmp_path):
    with pytest.raises(hfriq.ParseError) as e:
        hfriq.Agent.for_builtin("mountain-car", experts="if position is -0.5 and speed is 0 then force is 1\n")
    assert (e.value.line, e.value.column) == (1, 27) or e.value.line == 1
    assert e.value.file == "<experts>"
    bad = tmp_path / "bad.rules"
    bad.write_text("\nif position is -0.5 and velocity is 0.0 then force is 7\n")
    with pytest.raises(hfriq.ParseError) as e:
        hfriq.Agent.for_builtin("mountain-car", experts=bad)
    assert e.value.file == str(bad) and e.value.line == 2
    with pytest.raises(FileNotFoundError):
        hfriq.Agent.for_builtin("mountain-car", experts=tmp_path / "missing.rules")
    # One word that is no rule names a file, whatever its extension; other types are named.
    with pytest.raises(FileNotFoundError):
        hfriq.Agent.for_builtin("mountain-car", experts=str(tmp_path / "missing.txt"))
    # One line of rule text is text, a comment naming a file or a tab in it notwithstanding,
    # and text that is no rule is located as text.
    for text in ("if position is -0.5 and velocity is 0.0 then force is 1  # from correct.rules",
                 "if\tposition is -0.5 and velocity is 0.0 then force is 1"):
        assert hfriq.Agent.for_builtin("mountain-car", experts=text).rules
    with pytest.raises(hfriq.ParseError) as e:
        hfriq.Agent.for_builtin("mountain-car", experts="iff position is -0.5 and velocity is 0 then force is 1")
    assert (e.value.file, e.value.line) == ("<experts>", 1)
    for experts in (b"if", 3):
        with pytest.raises(TypeError, match="experts: expected the text of a .rules file or a path"):
            hfriq.Agent.for_builtin("mountain-car", experts=experts)
    with pytest.raises(TypeError, match="params: expected a mapping"):
        hfriq.Agent.for_builtin("mountain-car", params=[("update.alpha", 0.2)])
    with pytest.raises(TypeError, match="q_init: expected a number, got str"):
        hfriq.Agent.for_builtin("mountain-car", experts=bad, q_init="1")
    with pytest.raises(hfriq.ParameterError, match="needs expert rules") as e:
        hfriq.Agent.for_builtin("mountain-car", q_init=10.0)
    assert e.value.field == "q_init"


def test_a_bad_rule_base_file_is_located(tmp_path):
    path = tmp_path / "base.json"
    path.write_text('{"format": "hfriq-rule-base", "version": 1,\n "dimensions": 3')
    with pytest.raises(hfriq.ParseError) as e:
        hfriq.Agent.load(path, "mountain-car")
    assert e.value.file == str(path) and e.value.line == 2


def test_errors_raised_by_the_environment_come_through():
    import gymnasium

    class Broken(gymnasium.Env):
        observation_space = gymnasium.spaces.Box(-1.0, 1.0, (1,))
        action_space = gymnasium.spaces.Discrete(2)

        def reset(self, *, seed=None, options=None):
            return [0.0], {}

        def step(self, action):
            raise RuntimeError("the environment broke")

    agent = hfriq.Agent.for_env(Broken())
    with pytest.raises(RuntimeError, match="the environment broke"):
        agent.fit(Broken(), max_episodes=1)

    class Returning(Broken):
        # What step returns, in place of Gymnasium's five values.
        returns = ()

        def step(self, action):
            return self.returns

    # An old four-value step: its info dict must not be read as `truncated`.
    for returns, message in [
        (([0.0], -1.0, False, {"x": 1}), "step\\(\\) returned 4 values: expected Gymnasium's five"),
        (([0.0], -1.0, False, False, {}, None), "returned 6 values"),
        ([[0.0], -1.0, False, False, {}], "returned a list"),
        (([0.0], -1.0, False, "no", {}), "step\\(\\)'s truncated: expected a bool, got str"),
        (([0.0], "much", False, False, {}), "step\\(\\)'s reward: expected a number, got str"),
    ]:
        env = Returning()
        env.returns = returns
        with pytest.raises(TypeError, match=message):
            hfriq.Agent.for_env(env).fit(env, max_episodes=1)
    with pytest.raises(ValueError, match="observation of 2 values"):
        agent.greedy_action([0.0, 1.0])


class Overflowing:
    """An environment of episodes of 20 steps whose rewards are ordinary in the first episode
    and then 1e308, which overflows the Q values: learning fails inside the second episode."""

    def __new__(cls):
        import gymnasium
        import numpy as np

        class Env(gymnasium.Env):
            observation_space = gymnasium.spaces.Box(-1.0, 1.0, (1,))
            action_space = gymnasium.spaces.Discrete(2)
            episode = 0

            def reset(self, *, seed=None, options=None):
                super().reset(seed=seed)
                self.episode, self.t = self.episode + 1, 0
                return np.array([0.0]), {}

            def step(self, action):
                self.t += 1
                reward = -1.0 if self.episode == 1 else 1e308
                return np.array([self.t / 20]), reward, self.t == 20, False, {}

        return Env()


def test_a_failing_fit_leaves_the_agent_after_its_last_whole_episode(tmp_path):
    import numpy as np

    agent = hfriq.Agent.for_env(Overflowing())
    with pytest.raises(hfriq.RunError, match="numerical failure at episode 2"):
        agent.fit(Overflowing(), max_episodes=3)
    assert agent.episodes == 1
    assert np.isfinite(agent.q_values([0.5])).all()
    assert all(r["q"] is not None and np.isfinite(r["q"]) for r in agent.rules)
    # As if it had run its first episode alone.
    once = hfriq.Agent.for_env(Overflowing())
    once.fit(Overflowing(), max_episodes=1)
    assert agent.rules == once.rules and agent.summary() == once.summary()
    agent.save(tmp_path / "after.json")
    loaded = hfriq.Agent.load(tmp_path / "after.json", Overflowing())
    assert loaded.rules == agent.rules


def test_builtin_environments_refuse_actions_outside_their_space():
    import numpy as np

    pendulum = hfriq.make("gym-pendulum")
    start, _ = pendulum.reset(seed=0)
    for bad in (np.nan, np.inf, -np.inf, 2.5, -5.0):
        with pytest.raises(ValueError, match=r"action: .* is not in the action space \[-2, 2\]"):
            pendulum.step(np.array([bad], dtype=np.float32))
    for bad in (np.array([0.0, 1.0]), np.array([]), "x"):
        with pytest.raises(ValueError, match="action: .* is not a value of the action space"):
            pendulum.step(bad)
    # A refused action does not step: the episode goes on as it would have.
    fresh = hfriq.make("gym-pendulum")
    fresh.reset(seed=0)
    a, b = pendulum.step(np.array([2.0], dtype=np.float32)), fresh.step(np.array([2.0], dtype=np.float32))
    np.testing.assert_array_equal(a[0], b[0])
    assert np.isfinite(a[0]).all() and np.isfinite(a[1])
    cart = hfriq.make("mountain-car")
    cart.reset(seed=0)
    with pytest.raises(ValueError, match=r"action: 3 is not one of the 3 actions \(0 to 2\)"):
        cart.step(3)
    with pytest.raises(ValueError, match="action: -1 must be 0 or more"):
        cart.step(-1)
    with pytest.raises(TypeError, match="action: expected an integer, got float"):
        cart.step(1.5)
    assert len(cart.step(np.int64(2))) == 5


def _agent():
    return hfriq.Agent.for_builtin("mountain-car")


def _observed(action):
    agent = _agent()
    agent.act([-0.5, 0.0])
    agent.observe(None, action, -1.0, [-0.5, 0.0], False, False)


@pytest.mark.parametrize(
    "name, call",
    [
        ("seed", lambda v: hfriq.Agent.for_builtin("mountain-car", seed=v)),
        ("seed", lambda v: hfriq.train("mountain-car", seed=v)),
        ("max_episodes", lambda v: _agent().train(max_episodes=v)),
        ("max_episodes", lambda v: hfriq.Agent.for_env(Overflowing()).fit(Overflowing(), max_episodes=v)),
        ("action", _observed),
        ("jobs", lambda v: hfriq.experiment.table1(1, jobs=v)),
        ("seeds", lambda v: hfriq.experiment.table1(v)),
        ("base_seed", lambda v: hfriq.experiment.compare(1, base_seed=v)),
        ("action", lambda v: hfriq.make("cart-pole").step(v)),
        ("seed", lambda v: hfriq._core.BuiltinEnv("cart-pole").reset(v)),
        ("time_limit", lambda v: hfriq._core.EnvSpec(name="x", observation=[("a", 0, 1)], actions=[0.0], time_limit=v)),
        ("total_timesteps", lambda v: _agent().learn(total_timesteps=v)),
        ("total_timesteps", lambda v: hfriq.Agent.for_env(Overflowing()).learn(total_timesteps=v)),
    ],
)
def test_a_negative_count_or_seed_is_named(name, call):
    with pytest.raises(hfriq.ParameterError, match=f"^{name}: -1 must be 0 or more$") as e:
        call(-1)
    assert e.value.field == name and isinstance(e.value, ValueError)
    with pytest.raises(hfriq.ParameterError, match=f"^{name}: {2**64} is too large$"):
        call(2**64)
    with pytest.raises(TypeError, match=f"^{name}: expected an integer, got float$"):
        call(1.5)
    # True is an int to Python, but no count.
    with pytest.raises(TypeError, match=f"^{name}: expected an integer, got bool$"):
        call(True)


def test_what_is_no_observation_or_environment_is_said_in_python_terms():
    import gymnasium

    agent = _agent()
    for call in (agent.greedy_action, agent.act, agent.q_values, lambda o: agent.predict(o)):
        with pytest.raises(TypeError, match="^observation: expected a sequence of numbers, got str$"):
            call("ab")
    with pytest.raises(TypeError, match=r"^observation\[1\]: expected a number, got None$"):
        agent.q_values([0.0, None])

    class Strings(gymnasium.Env):
        observation_space = gymnasium.spaces.Box(-1.0, 1.0, (1,))
        action_space = gymnasium.spaces.Discrete(2)

        def reset(self, *, seed=None, options=None):
            return "ab", {}

    with pytest.raises(TypeError, match="^observation: expected a sequence of numbers, got str$"):
        hfriq.Agent.for_env(Strings()).fit(Strings(), max_episodes=1)
    with pytest.raises(TypeError, match=r"^env: expected the name of a built-in environment \(one of .*\), got None$"):
        hfriq.Agent.for_builtin(None)
    with pytest.raises(TypeError, match="^env: expected a Gymnasium environment, got NoneType$"):
        hfriq.Agent.for_env(None)


def test_a_report_is_not_written_where_its_csv_or_svg_goes(tmp_path, repo):
    agent = hfriq.Agent.for_builtin("mountain-car", experts=repo / "experts/mountain_car/correct.rules")
    agent.train(max_episodes=2)
    for name in ("r.csv", "r.svg"):
        with pytest.raises(OSError, match="name a .md file"):
            agent.write_report(tmp_path / name)
    assert list(tmp_path.iterdir()) == []


def test_a_missing_file_is_not_read_as_its_text(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(FileNotFoundError, match="correct: no such file: 'nope.rules'"):
        hfriq.experiment.table1(1, correct="nope.rules")
    with pytest.raises(FileNotFoundError, match="correct: no such file"):
        hfriq.experiment.table1(1, correct=tmp_path / "nope")
    with pytest.raises(FileNotFoundError, match="spec: no such file: 'nope.toml'"):
        hfriq.experiment.sweep("nope.toml")
    # Text of one line is still text.
    with pytest.raises(hfriq.ParameterError, match="<correct>:1"):
        hfriq.experiment.table1(1, correct="if position is -0.5 and velocity is 0.0 then force is 7")
    with pytest.raises(hfriq.ParameterError, match="sweep spec"):
        hfriq.experiment.sweep('name = "x"')


def test_bounds_and_action_values_are_checked():
    import gymnasium

    class Box(gymnasium.Env):
        observation_space = gymnasium.spaces.Box(-1.0, 1.0, (1,))
        action_space = gymnasium.spaces.Box(-1.0, 1.0, (1,))

    for bad in ((0,), 1.0, (0, 1, 2), ("a", 1)):
        with pytest.raises(ValueError, match=r"bounds\[0\]: expected a \(low, high\) pair of numbers"):
            hfriq.Agent.for_env(Box(), bounds={0: bad}, action_values=[0.0])
    with pytest.raises(ValueError, match=r"action_values\[1\]: 5.0 is not in the action space \[-1.0, 1.0\]"):
        hfriq.Agent.for_env(Box(), action_values=[-1, 5])
    with pytest.raises(ValueError, match=r"action_values\[0\]: nan is not in the action space"):
        hfriq.Agent.for_env(Box(), action_values=[float("nan")])
    assert len(hfriq.Agent.for_env(Box(), action_values=[-1, 0, 1]).rules) > 0
    # An EnvSpec made by hand is checked as well.
    with pytest.raises(hfriq.ParameterError, match=r"actions\[0\]: 3 must be a finite number within the action space"):
        hfriq._core.EnvSpec(name="x", observation=[("a", 0.0, 1.0)], actions=[3.0], continuous=(-1.0, 1.0))


EXCEPTIONS = [getattr(hfriq, name) for name in hfriq.__all__ if isinstance(getattr(hfriq, name), type)
              and issubclass(getattr(hfriq, name), BaseException)]


def test_the_package_exports_its_three_exception_classes():
    assert {e.__name__ for e in EXCEPTIONS} == {"ParameterError", "ParseError", "RunError"}


@pytest.mark.parametrize("cls", EXCEPTIONS, ids=lambda c: c.__name__)
def test_every_exception_class_pickles_by_its_module_path(cls):
    """Pickle finds a class by `__module__`, so errors cross processes (multiprocessing, Ray)
    and tracebacks name them `hfriq.ParseError`."""
    import pickle
    import traceback

    assert cls.__module__ == "hfriq" and getattr(hfriq, cls.__name__) is cls
    assert f"{cls.__module__}.{cls.__qualname__}" == f"hfriq.{cls.__name__}"
    error = cls("a message")
    error.field, error.file, error.line = "update.alpha", "f.rules", 3
    copy = pickle.loads(pickle.dumps(error))
    assert type(copy) is cls and copy.args == ("a message",)
    assert (copy.field, copy.file, copy.line) == ("update.alpha", "f.rules", 3)
    assert traceback.format_exception_only(cls, error)[-1] == f"hfriq.{cls.__name__}: a message\n"


def test_raised_errors_pickle_with_their_fields():
    import pickle

    with pytest.raises(hfriq.ParameterError) as parameter:
        hfriq.Agent.for_builtin("mountain-car", params={"update.alpha": 2.0})
    with pytest.raises(hfriq.ParseError) as parse:
        hfriq.Agent.for_builtin("mountain-car", experts="if position is -0.5 and speed is 0 then force is 1\n")
    with pytest.raises(hfriq.RunError) as run:
        hfriq.Agent.for_env(Overflowing()).fit(Overflowing(), max_episodes=3)
    for e, fields in ((parameter, ("field",)), (parse, ("file", "line", "column")), (run, ())):
        copy = pickle.loads(pickle.dumps(e.value))
        assert type(copy) is e.type and str(copy) == str(e.value)
        assert [getattr(copy, f) for f in fields] == [getattr(e.value, f) for f in fields]


def _empty_rule_base(tmp_path):
    import json

    path = tmp_path / "mc.json"
    hfriq.Agent.for_builtin("mountain-car").save(path)
    base = json.loads(path.read_text())
    base["rules"] = []
    zero = tmp_path / "zero.json"
    zero.write_text(json.dumps(base))
    return zero


def test_a_rule_base_without_rules_is_refused_at_load(tmp_path):
    zero = _empty_rule_base(tmp_path)
    for load in (
        lambda: hfriq.Agent.load(zero),
        lambda: hfriq.Agent.load(zero, "mountain-car"),
        lambda: hfriq.Agent.for_builtin("mountain-car", start_from=zero),
    ):
        with pytest.raises(hfriq.ParseError, match="^" + str(zero) + ": rules: the rule base holds no rules$") as e:
            load()
        assert e.value.file == str(zero) and e.value.line is None


def test_an_observation_space_without_dimensions_is_refused():
    import gymnasium

    class Empty(gymnasium.Env):
        observation_space = gymnasium.spaces.Box(-1.0, 1.0, (0,))
        action_space = gymnasium.spaces.Discrete(2)

    with pytest.raises(ValueError, match=r"^observation_space: Box\(.*\) has no dimensions"):
        hfriq.Agent.for_env(Empty())
    # An EnvSpec made by hand too.
    with pytest.raises(hfriq.ParameterError, match="^observation: no dimensions") as e:
        hfriq._core.EnvSpec(name="x", observation=[], actions=[0.0, 1.0])
    assert e.value.field == "observation"


def test_a_failed_save_names_the_path_given_not_its_temporary_file(tmp_path):
    import os

    agent = _agent()
    for name in ("m.zip", "m.json"):
        path = tmp_path / "missing" / name
        with pytest.raises(FileNotFoundError) as e:
            agent.save(path)
        assert str(e.value) == f"{path}: the folder {path.parent} does not exist"
    # A folder that takes no new file (/proc): the error of the temporary file made there.
    if os.path.isdir("/proc"):
        with pytest.raises(OSError) as e:
            agent.save("/proc/hfriq-m.zip")
        assert str(e.value).startswith("/proc/hfriq-m.zip: ") and ".tmp-" not in str(e.value)


def test_numpy_settings_are_taken_and_non_finite_ones_named():
    import numpy as np

    agent = hfriq.Agent.for_builtin(
        "mountain-car", params={"update.alpha": np.float32(0.25), "episode.max_episodes": np.int64(7)}
    )
    assert agent.params["update"]["alpha"] == 0.25 and agent.params["episode"]["max_episodes"] == 7
    full = agent.params
    full["update"]["gamma"] = np.float64(0.5)
    assert hfriq.Agent.for_builtin("mountain-car", params=full).params["update"]["gamma"] == 0.5
    for bad, shown in ((float("nan"), "nan"), (np.float32("inf"), "inf"), (-np.inf, "-inf")):
        with pytest.raises(hfriq.ParameterError, match=f"^update.alpha: {shown} is not a finite number$") as e:
            hfriq.Agent.for_builtin("mountain-car", params={"update.alpha": bad})
        assert e.value.field == "update.alpha"
    # In a full parameter set, by the path the core names fields with.
    full["update"]["gamma"] = float("nan")
    with pytest.raises(hfriq.ParameterError, match="^update.gamma: nan is not a finite number$") as e:
        hfriq.Agent.for_builtin("mountain-car", params=full)
    assert e.value.field == "update.gamma"
    with pytest.raises(TypeError, match="^update.alpha: set .* is not a JSON value$"):
        hfriq.Agent.for_builtin("mountain-car", params={"update.alpha": {0.1}})
