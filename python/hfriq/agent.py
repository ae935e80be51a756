"""The agent: hfriq's learner for a Gymnasium environment."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Callable, Mapping, Optional, Sequence, Union

import numpy as np

from ._core import AgentCore, EnvSpec, LearnerConfig, ParameterError
from ._core import environments as _environments
from ._core import gymnasium_twins as _gymnasium_twins

#: Gymnasium environments hfriq has bit-exact twins of: an agent for one of them takes the
#: twin's presets (``friq-dense`` by default), so it learns as ``hfriq train --env <twin>`` does.
GYMNASIUM_TWINS = dict(_gymnasium_twins())

Experts = Union[str, "os.PathLike[str]", None]


def _settings(params: Optional[Mapping[str, Any]]) -> "tuple[Optional[str], list[tuple[str, str]]]":
    """A full parameter set (a mapping with every group, as ``hfriq params`` prints it) or
    dotted settings such as ``{"update.alpha": 0.2}``."""
    if params is None:
        return None, []
    if not isinstance(params, Mapping):
        raise TypeError(f"params: expected a mapping of settings such as {{'update.alpha': 0.2}}, got {type(params).__name__}")
    if not params:
        return None, []
    if "episode" in params and "update" in params:
        return _json(None, params), []
    return None, [(key, _json(key, value)) for key, value in params.items()]


def _json(key: Optional[str], value: Any) -> str:
    """The setting ``key`` (None: the full parameter set) as JSON: numpy scalars and arrays as
    the Python values they hold. NaN and the infinities are refused by their dotted path, as
    the core names fields: JSON has no such numbers, and the core would report a syntax error
    at column 1."""
    try:
        return json.dumps(value, allow_nan=False, default=_plain)
    except TypeError as e:
        raise TypeError(f"{key or 'params'}: {e}") from None
    except ValueError:
        bad = _non_finite(key, value)
        if bad is None:
            raise
        path, number = bad
        error = ParameterError(f"{path}: {number} is not a finite number")
        error.field = path
        raise error from None


def _plain(value: Any) -> Any:
    """A numpy value as the Python one it holds, for ``json.dumps``."""
    if isinstance(value, (np.generic, np.ndarray)):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} {value!r} is not a JSON value")


def _non_finite(path: Optional[str], value: Any) -> "Optional[tuple[str, float]]":
    """The dotted path (below ``path``) and value of the first NaN or infinity in ``value``."""
    if isinstance(value, (np.generic, np.ndarray)):
        value = value.tolist()
    if isinstance(value, float):
        return None if math.isfinite(value) else (path or "params", value)
    if isinstance(value, Mapping):
        items = [(f"{path}.{k}" if path else str(k), v) for k, v in value.items()]
    elif isinstance(value, (list, tuple)):
        items = [(f"{path}[{i}]", v) for i, v in enumerate(value)]
    else:
        return None
    return next((found for p, v in items if (found := _non_finite(p, v)) is not None), None)


def _experts(experts: Experts) -> "tuple[Optional[str], Optional[str]]":
    """Expert rules as the text of a ``.rules`` file, or a path to one: a path-like, or a
    string of one line that does not begin a rule and is one word, ends in ``.rules`` or names
    a file (``"my.rules"``, ``"experts/x.txt"``)."""
    if experts is None:
        return None, None
    if isinstance(experts, os.PathLike):
        return None, os.fspath(experts)
    if not isinstance(experts, str):
        raise TypeError(f"experts: expected the text of a .rules file or a path to one, got {type(experts).__name__}")
    # Rule text starts as a rule, a comment or `allow conflicts` does; a single word that
    # does not names a file (`x.rules`, `my_rules.txt`); anything else is parsed as text, so
    # that its error points at the line.
    first = experts.strip()
    words = first.split(None, 1)
    if not first or first.startswith("#") or words[0].lower() in ("if", "allow"):
        return experts, None
    if len(words) == 1 or ("\n" not in first and (first.endswith(".rules") or os.path.isfile(experts))):
        return None, experts
    return experts, None


def _learner_args(
    preset: Optional[str],
    params: Optional[Mapping[str, Any]],
    experts: Experts,
    q_init: Optional[float],
    seed: int,
    optimize: bool,
    start_from: Union[str, "os.PathLike[str]", None],
) -> LearnerConfig:
    """How the agent learns, as ``AgentCore.create`` takes it."""
    if q_init is not None and (isinstance(q_init, bool) or not isinstance(q_init, (int, float, np.integer, np.floating))):
        raise TypeError(f"q_init: expected a number, got {type(q_init).__name__}")
    if q_init is not None and experts is None:
        # As `hfriq train --q-init` without `--expert`: a value for rules that are not there.
        error = ParameterError("q_init: the expert rules' initial value needs expert rules (experts=)")
        error.field = "q_init"
        raise error
    params_json, settings = _settings(params)
    text, path = _experts(experts)
    return LearnerConfig(
        preset=preset,
        params=params_json,
        settings=settings,
        experts=text,
        experts_path=path,
        q_init=q_init,
        seed=seed,
        optimize=optimize,
        start_from=None if start_from is None else os.fspath(start_from),
    )


def _env_id(env: Any) -> Optional[str]:
    spec = getattr(getattr(env, "unwrapped", env), "spec", None) or getattr(env, "spec", None)
    return getattr(spec, "id", None)


class Agent:
    """hfriq's learner: a fuzzy rule base as Q-function, its parameters and its run.

    Make one with :meth:`for_env` (any Gymnasium environment), :meth:`for_builtin` (one of
    hfriq's environments) or :meth:`load` (a saved rule base).

    stable-baselines3's names work too: :meth:`learn` (``total_timesteps``), :meth:`predict`
    (``(action, state)``, deterministic), :meth:`save` to ``.zip`` and :meth:`load` without
    an environment.
    """

    def __init__(self, core: AgentCore, gym_actions: Sequence[Any], env: Any = None):
        self._core = core
        self._gym_actions = list(gym_actions)
        self._env = env

    # ----------------------------------------------------------------------------- creation
    @classmethod
    def for_env(
        cls,
        env: Any,
        *,
        preset: Optional[str] = None,
        params: Optional[Mapping[str, Any]] = None,
        experts: Experts = None,
        q_init: Optional[float] = None,
        seed: int = 0,
        optimize: bool = False,
        bounds: Optional[Mapping[Union[int, str], "tuple[float, float]"]] = None,
        names: Optional[Sequence[str]] = None,
        action_values: Optional[Sequence[float]] = None,
        start_from: Union[str, "os.PathLike[str]", None] = None,
    ) -> "Agent":
        """An agent for the Gymnasium environment ``env``.

        The universes come from the ``Box`` observation space; ``bounds`` overrides a
        dimension's ``(lo, hi)`` by index or name, and must where a bound is infinite. The
        actions come from the ``Discrete`` action space, or are ``action_values`` of a ``Box``
        one. For Gymnasium's CartPole-v1, MountainCar-v0, Acrobot-v1 and Pendulum-v1 (without
        ``bounds``), the agent takes the presets of hfriq's bit-exact twin of it.

        ``preset`` names a preset (the environment's default without one), ``params`` is a
        full parameter set or dotted settings (``{"update.alpha": 0.2}``), ``experts`` the
        text of a ``.rules`` file or a path to one (HFRIQ), ``optimize`` turns on the
        knowledge-base optimisation, ``seed`` seeds the first reset and every random stream.

        Raises ``ValueError`` for a space it cannot use (naming the dimension),
        :class:`ParameterError` for a bad parameter, :class:`ParseError` for bad expert rules.
        """
        import gymnasium.spaces as spaces

        if not (hasattr(env, "observation_space") and hasattr(env, "action_space")):
            # Named here rather than as an AttributeError from deep inside.
            raise TypeError(f"env: expected a Gymnasium environment, got {type(env).__name__}")
        twin = GYMNASIUM_TWINS.get(_env_id(env) or "")
        common = _learner_args(preset, params, experts, q_init, seed, optimize, start_from)
        if twin is not None and bounds is None and action_values is None:
            core = AgentCore.create(twin, common)
            n = len(core.spec().actions)
            space = env.action_space
            if isinstance(space, spaces.Discrete):
                gym_actions = [int(space.start) + i for i in range(n)]
            else:
                gym_actions = [np.array([v], dtype=space.dtype) for v in core.spec().actions]
            return cls(core, gym_actions, env)
        observation_space = env.observation_space
        if not isinstance(observation_space, spaces.Box) or len(observation_space.shape) != 1:
            raise ValueError(f"observation_space: {observation_space}: hfriq needs a one-dimensional Box")
        size = observation_space.shape[0]
        if size == 0:
            raise ValueError(f"observation_space: {observation_space} has no dimensions; hfriq needs at least one")
        dims = list(names) if names is not None else [f"x{k}" for k in range(size)]
        if len(dims) != size:
            raise ValueError(f"names: {len(dims)} names for {size} observation dimensions")
        overrides = {}
        for key, value in (bounds or {}).items():
            k = dims.index(key) if isinstance(key, str) and key in dims else key
            if not isinstance(k, int) or not 0 <= k < size:
                raise ValueError(f"bounds: {key!r} is not an observation dimension ({', '.join(dims)})")
            overrides[k] = _pair(f"bounds[{key!r}]", value)
        observation = []
        for k in range(size):
            lo, hi = overrides.get(k, (float(observation_space.low[k]), float(observation_space.high[k])))
            if not (math.isfinite(lo) and math.isfinite(hi)):
                raise ValueError(
                    f"observation dimension {k} ({dims[k]}) has the bound [{lo}, {hi}]: "
                    f"give finite ones, e.g. bounds={{{k}: (lo, hi)}}"
                )
            observation.append((dims[k], lo, hi))
        space = env.action_space
        if isinstance(space, spaces.Discrete):
            values = [float(i) for i in range(int(space.n))]
            gym_actions = [int(space.start) + i for i in range(int(space.n))]
            continuous = None
        elif isinstance(space, spaces.Box) and space.shape in ((1,), ()):
            if action_values is None:
                raise ValueError("a Box action space needs action_values, the actions FRIQ chooses among")
            values = [float(v) for v in action_values]
            continuous = (float(np.min(space.low)), float(np.max(space.high)))
            for i, v in enumerate(values):
                # The environment would get them as they are.
                if not (math.isfinite(v) and continuous[0] <= v <= continuous[1]):
                    raise ValueError(
                        f"action_values[{i}]: {v} is not in the action space [{continuous[0]}, {continuous[1]}]"
                    )
            gym_actions = [np.full(space.shape, v, dtype=space.dtype) for v in values]
        else:
            raise ValueError(f"action space {space}: hfriq needs Discrete, or a one-value Box with action_values")
        limit = getattr(getattr(env, "spec", None), "max_episode_steps", None)
        spec = EnvSpec(
            name=_env_id(env) or type(getattr(env, "unwrapped", env)).__name__,
            observation=observation,
            actions=values,
            continuous=continuous,
            time_limit=limit,
        )
        core = AgentCore.create(spec, common)
        return cls(core, gym_actions, env)

    @classmethod
    def for_builtin(
        cls,
        name: str,
        *,
        preset: Optional[str] = None,
        params: Optional[Mapping[str, Any]] = None,
        experts: Experts = None,
        q_init: Optional[float] = None,
        seed: int = 0,
        optimize: bool = False,
        start_from: Union[str, "os.PathLike[str]", None] = None,
    ) -> "Agent":
        """An agent for hfriq's built-in environment ``name`` (see :func:`hfriq.environments`);
        the arguments as for :meth:`for_env`. Its :meth:`train` runs wholly in Rust."""
        core = AgentCore.create(name, _learner_args(preset, params, experts, q_init, seed, optimize, start_from))
        return cls(core, list(range(len(core.spec().actions))))

    @classmethod
    def load(cls, path: Union[str, "os.PathLike[str]"], env: Any = None, **kwargs: Any) -> "Agent":
        """An agent for ``env`` (a Gymnasium environment or a built-in name) that starts from
        the rule base saved at ``path`` (by :meth:`save` or ``hfriq train --save``, JSON or
        ``.zip``). Without ``env``, the environment the rule base names: a built-in one, or
        else a Gymnasium id, made with ``gymnasium.make``.

        Raises ``ValueError`` when there is no ``env`` and the rule base names none."""
        if env is None:
            env = AgentCore.environment_of(os.fspath(path))
            if env is None:
                raise ValueError(f"{os.fspath(path)}: the rule base names no environment; pass env=")
            if env not in dict(_environments()):
                import gymnasium

                env = gymnasium.make(env)
        if isinstance(env, str):
            return cls.for_builtin(env, start_from=path, **kwargs)
        return cls.for_env(env, start_from=path, **kwargs)

    # ----------------------------------------------------------------------------- learning
    def fit(
        self,
        env: Any,
        max_episodes: Optional[int] = None,
        callback: Optional[Callable[[dict], Any]] = None,
        progress: Optional[bool] = None,
    ) -> "list[dict]":
        """Learn on the Gymnasium environment ``env`` by the FRIQ protocol (the first reset
        with the agent's seed; ``terminated`` and ``truncated`` as Gymnasium means them) until
        the stop test passes, the episode budget is spent, or ``max_episodes`` more have run.
        Returns a record per episode (``episode``, ``steps``, ``reward``, ``rules``,
        ``max_q_change``, ``terminated``, ``truncated``, ``reached_goal``: the goal, on the tasks
        that have one); ``callback`` gets each as it ends. ``progress``
        shows a bar on stderr (by default when stderr is a terminal)."""
        return self._core.fit(env, self._gym_actions, max_episodes, callback, _progress(progress))

    def train(self, max_episodes: Optional[int] = None, progress: Optional[bool] = None) -> "list[dict]":
        """Learn on the built-in environment the agent was made for (:meth:`for_builtin`),
        wholly in Rust with the interpreter released; returns the records as :meth:`fit`."""
        return self._core.train(max_episodes, _progress(progress))

    def learn(
        self,
        total_timesteps: int,
        callback: Optional[Callable[[dict], Any]] = None,
        progress_bar: bool = False,
        env: Any = None,
    ) -> "Agent":
        """Learn for at least ``total_timesteps`` more environment steps (whole episodes), or
        until the stop test passes or the episode budget is spent; stable-baselines3's name.
        The environment is ``env``, else the one the agent was made for (:meth:`for_env`),
        else its built-in one, wholly in Rust. ``callback`` gets each episode's record (with
        a Python environment). Returns the agent.

        ``total_timesteps`` is an integer, 0 or more: a ``TypeError`` names it otherwise, a
        :class:`ParameterError` when it is negative or too large."""
        if total_timesteps is None:
            # The core takes None for no limit; stable-baselines3's budget is required.
            raise TypeError("total_timesteps: expected an integer, got None")
        env = env if env is not None else self._env
        if env is None:
            self._core.train(None, bool(progress_bar), total_timesteps=total_timesteps)
        else:
            self._core.fit(env, self._gym_actions, None, callback, bool(progress_bar), total_timesteps=total_timesteps)
        return self

    def act(self, observation: Any) -> int:
        """The action for ``observation`` in an episode of your own loop: at the episode's
        reset observation the first action; afterwards the one chosen for the last
        ``next_observation`` given to :meth:`observe`. ``observation`` is checked either way
        (a sequence of finite numbers, one per dimension)."""
        return self._core.act(observation)

    def observe(
        self,
        observation: Any,
        action: int,
        reward: float,
        next_observation: Any,
        terminated: bool,
        truncated: bool,
    ) -> Optional[dict]:
        """Learn from one step of your own loop (``action`` must be the one :meth:`act`
        gave); returns the episode's record when the episode has ended. ``terminated`` and
        ``truncated`` are bools (numpy's, or 0 and 1, too)."""
        del observation  # the agent holds the state it chose ``action`` in
        # The action and flags as given: the core names a negative or non-integer action, and
        # a flag that is no bool.
        return self._core.observe(action, float(reward), next_observation, terminated, truncated)

    def gym_action(self, action: int) -> Any:
        """The Gymnasium action of hfriq's action index ``action`` (0 to the number of actions
        less 1; an ``IndexError`` names it otherwise)."""
        n = len(self._gym_actions)
        if isinstance(action, bool) or not isinstance(action, (int, np.integer)) or not 0 <= action < n:
            raise IndexError(f"action: {action!r} is not an action index 0..{n - 1}")
        return self._gym_actions[action]

    # ----------------------------------------------------------------------------- queries
    def greedy_action(self, observation: Any) -> int:
        """The greedy action index at ``observation``, a single observation (learning off)."""
        return self._core.greedy_action(observation)

    def predict(
        self, observation: Any, state: Any = None, episode_start: Any = None, deterministic: bool = True
    ) -> "tuple[Any, None]":
        """stable-baselines3's ``predict``: the greedy Gymnasium action at ``observation``
        and ``None`` for the state (the policy has none). For a batch (a 2-D array, or a
        sequence of observations: one a row) the actions are a numpy array with one per
        row, as in stable-baselines3. hfriq's policy is greedy, so ``deterministic=False`` is
        refused with ``ValueError``."""
        del state, episode_start  # no recurrent state
        if not deterministic:
            raise ValueError("deterministic=False: hfriq's policy is greedy; its exploration is the learner's own")
        action = self._core.predict(observation)
        if isinstance(action, list):
            return np.asarray(self._gym_actions)[np.asarray(action, dtype=np.intp)], None
        return self.gym_action(action), None

    def q_values(self, observation: Any) -> np.ndarray:
        """The Q value of every action at ``observation``, a single observation."""
        return np.asarray(self._core.q_values(observation), dtype=float)

    @property
    def rules(self) -> "list[dict]":
        """The rule base as records: ``id``, ``kind`` (corner, learned, expert), ``antecedent``
        (state then action), ``q``, and ``injected`` for expert rules."""
        return json.loads(self._core.rules_json())["rules"]

    def rule_arrays(self) -> "dict[str, np.ndarray]":
        """The rule base as numpy arrays: ``id``, ``kind``, ``antecedent`` (rules × dimensions)
        and ``q``."""
        rules = self.rules
        return {
            "id": np.array([r["id"] for r in rules], dtype=np.int64),
            "kind": np.array([r["kind"] for r in rules]),
            "antecedent": np.array([r["antecedent"] for r in rules], dtype=float),
            "q": np.array([r["q"] for r in rules], dtype=float),
        }

    @property
    def dimensions(self) -> "list[dict]":
        """The rule base's dimensions: name, range and linguistic terms."""
        return json.loads(self._core.rules_json())["dimensions"]

    @property
    def params(self) -> dict:
        """The parameters, as ``hfriq params`` prints them."""
        return json.loads(self._core.params_json())

    @property
    def episodes(self) -> int:
        """Episodes run so far."""
        return self._core.episodes()

    @property
    def converged(self) -> bool:
        """Whether the stop test has passed."""
        return self._core.summary().converged

    def summary(self) -> dict:
        """The run so far; ``evaluation`` is the stop test's last greedy evaluation on fresh
        seeds (mean and sd of the reward, successes), or None where it made none (episodes
        stepped by your own loop with :meth:`act` and :meth:`observe`: the window of rewards
        decides alone)."""
        s = self._core.summary()
        evaluation = self._core.evaluation_json()
        return dict(
            episodes=s.episodes,
            rules=s.rules,
            converged=s.converged,
            final_steps=s.final_steps,
            final_reward=s.final_reward,
            total_steps=s.total_steps,
            evaluation=None if evaluation is None else json.loads(evaluation),
        )

    def save(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Save the rule base in the CLI's JSON format (written atomically); a name ending in
        ``.zip`` gets a zip archive holding it as ``rules.json``."""
        self._core.save(os.fspath(path))

    def validation(self) -> "list[dict]":
        """The validation report of the injected expert rules: per rule its ``number`` (R#),
        ``id``, ``original`` and ``tuned`` antecedent, ``moved`` (vague distance), ``final_q``,
        ``greedy_action`` and ``fate``: ``{"fate": "confirmed"}``, ``{"fate": "corrected",
        "moved": bool, "prefers": action or None}`` or ``{"fate": "merged", "into": id,
        "into_number": R#}``."""
        return json.loads(self._core.validation_json())

    def write_report(self, path: Union[str, "os.PathLike[str]"], title: Optional[str] = None) -> None:
        """Write the validation report: Markdown at ``path``, CSV and SVG beside it."""
        self._core.write_report(os.fspath(path), title)


def _pair(name: str, value: Any) -> "tuple[float, float]":
    """A ``(low, high)`` pair of numbers, the argument ``name``."""
    try:
        lo, hi = value
        return float(lo), float(hi)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a (low, high) pair of numbers, got {value!r}") from None


def _progress(progress: Optional[bool]) -> bool:
    if progress is not None:
        return progress
    import sys

    return sys.stderr.isatty()
