"""hfriq's built-in environments as Gymnasium environments."""

from __future__ import annotations

from typing import Any, Optional

import gymnasium
import numpy as np
from gymnasium import spaces

from ._core import BuiltinEnv
from ._core import environments as _environments


def environments() -> "dict[str, str]":
    """The built-in environments: name and a line about each (as ``hfriq env list``)."""
    return dict(_environments())


class HfriqEnv(gymnasium.Env):
    """One of hfriq's built-in environments (the reference framework's Mountain car,
    cart-pole and acrobot; Gymnasium-exact classic control) as a ``gymnasium.Env``.

    Observations are float64 arrays; the action space is ``Discrete`` (the index of one of
    hfriq's action values, ``action_values``) or, for Pendulum, Gymnasium's ``Box``.

    hfriq's environments do not render: ``render_mode`` (which ``gymnasium.make`` passes) is
    None, and any other is a ``ValueError``.
    """

    metadata = {"render_modes": []}

    def __init__(self, name: str, render_mode: Optional[str] = None):
        super().__init__()
        if render_mode is not None:
            supported = ", ".join(self.metadata["render_modes"]) or "none"
            raise ValueError(f"render_mode: {render_mode!r} is not supported (render modes: {supported}); pass None")
        self.render_mode = render_mode
        self._env = BuiltinEnv(name)
        spec = self._env.spec()
        observation, actions, continuous = spec.observation, spec.actions, spec.continuous
        self.name = spec.name
        self.observation_names = [o[0] for o in observation]
        self.action_name = spec.action_name
        self.action_values = list(actions)
        self.time_limit = spec.time_limit
        self.observation_space = spaces.Box(
            low=np.array([o[1] for o in observation], dtype=np.float64),
            high=np.array([o[2] for o in observation], dtype=np.float64),
            dtype=np.float64,
        )
        if continuous is None:
            self.action_space = spaces.Discrete(len(actions))
            self._continuous = False
        else:
            self.action_space = spaces.Box(low=continuous[0], high=continuous[1], shape=(1,), dtype=np.float32)
            self._continuous = True

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None) -> "tuple[np.ndarray, dict]":
        super().reset(seed=seed)
        return np.asarray(self._env.reset(seed), dtype=np.float64), {}

    def step(self, action: Any) -> "tuple[np.ndarray, float, bool, bool, dict]":
        if self._continuous:
            try:
                value = np.asarray(action, dtype=np.float64).reshape(-1)
            except (TypeError, ValueError):
                value = None
            if value is None or value.size != 1:
                raise ValueError(f"action: {action!r} is not a value of the action space {self.action_space}")
            # The core refuses a value outside the space.
            obs, reward, terminated, truncated = self._env.step_continuous(float(value[0]))
        else:
            # As given: the core refuses a negative, non-integer or out-of-range action.
            obs, reward, terminated, truncated = self._env.step(action)
        return np.asarray(obs, dtype=np.float64), float(reward), terminated, truncated, {}


def make(name: str) -> HfriqEnv:
    """The built-in environment ``name`` as a ``gymnasium.Env``: ``hfriq.make("gym-cart-pole")``."""
    return HfriqEnv(name)


def _register() -> None:
    """Put the built-in environments in Gymnasium's registry as ``hfriq/<name>``, so that
    ``gymnasium.make("hfriq/mountain-car")`` makes one; each truncates at its own time limit."""
    for name, _ in _environments():
        if f"hfriq/{name}" not in gymnasium.registry:
            gymnasium.register(id=f"hfriq/{name}", entry_point="hfriq.envs:HfriqEnv", kwargs={"name": name})


_register()
