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
    with pytest.raises(ValueError, match="observation of 2 values"):
        agent.greedy_action([0.0, 1.0])
