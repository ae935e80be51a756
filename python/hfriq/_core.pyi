"""Type stubs of hfriq's Rust core (``hfriq._core``)."""

from typing import Any, Callable, Optional, Sequence, Union

__version__: str
DEFAULT_ENVIRONMENT: str

class ParseError(ValueError):
    file: str
    line: Optional[int]
    column: Optional[int]

class ParameterError(ValueError):
    field: str

class RunError(RuntimeError): ...

class EnvSpec:
    name: str
    observation: list[tuple[str, float, float]]
    action_name: str
    actions: list[float]
    continuous: Optional[tuple[float, float]]
    time_limit: Optional[int]
    terminal: str
    def __init__(
        self,
        *,
        name: str,
        observation: Sequence[tuple[str, float, float]],
        actions: Sequence[float],
        action_name: str = "action",
        continuous: Optional[tuple[float, float]] = None,
        time_limit: Optional[int] = None,
        terminal: str = "goal",
    ) -> None: ...

class LearnerConfig:
    preset: Optional[str]
    params: Optional[str]
    settings: list[tuple[str, str]]
    experts: Optional[str]
    experts_path: Optional[str]
    q_init: Optional[float]
    seed: int
    optimize: bool
    start_from: Optional[str]
    def __init__(
        self,
        *,
        preset: Optional[str] = None,
        params: Optional[str] = None,
        settings: Sequence[tuple[str, str]] = ...,
        experts: Optional[str] = None,
        experts_path: Optional[str] = None,
        q_init: Optional[float] = None,
        seed: int = 0,
        optimize: bool = False,
        start_from: Optional[str] = None,
    ) -> None: ...

class Summary:
    episodes: int
    rules: int
    converged: bool
    final_steps: int
    final_reward: float
    total_steps: int

class BuiltinEnv:
    def __init__(self, name: str) -> None: ...
    def spec(self) -> EnvSpec: ...
    def reset(self, seed: Optional[int] = None) -> list[float]: ...
    def step(self, action: int) -> tuple[list[float], float, bool, bool]: ...
    def step_continuous(self, value: float) -> tuple[list[float], float, bool, bool]: ...

class AgentCore:
    @staticmethod
    def create(env: Union[str, EnvSpec], learner: LearnerConfig) -> "AgentCore": ...
    def spec(self) -> EnvSpec: ...
    def params_json(self) -> str: ...
    def episodes(self) -> int: ...
    def is_done(self) -> bool: ...
    def summary(self) -> Summary: ...
    def evaluation_json(self) -> Optional[str]: ...
    @staticmethod
    def environment_of(path: str) -> Optional[str]: ...
    def fit(
        self,
        env: Any,
        actions: Sequence[Any],
        max_episodes: Optional[int] = None,
        callback: Optional[Callable[[dict], Any]] = None,
        progress: bool = False,
        total_timesteps: Optional[int] = None,
    ) -> list[dict]: ...
    def train(
        self, max_episodes: Optional[int] = None, progress: bool = False, total_timesteps: Optional[int] = None
    ) -> list[dict]: ...
    def act(self, observation: Any) -> int: ...
    def observe(
        self, action: int, reward: float, next_observation: Any, terminated: Union[bool, int], truncated: Union[bool, int]
    ) -> Optional[dict]: ...
    def greedy_action(self, observation: Any) -> int: ...
    def predict(self, observation: Any) -> Union[int, list[int]]: ...
    def q_values(self, observation: Any) -> list[float]: ...
    def rules_json(self) -> str: ...
    def save(self, path: str) -> None: ...
    def validation_json(self) -> str: ...
    def write_report(self, path: str, title: Optional[str] = None) -> None: ...

def environments() -> list[tuple[str, str]]: ...
def gymnasium_twins() -> list[tuple[str, str]]: ...
def plan_table1(seeds: int, base_seed: int = 0, preset_name: Optional[str] = None, correct: Optional[str] = None, reference_preset: Optional[str] = None, q_init: Optional[float] = None, settings: Sequence[tuple[str, str]] = (), optimised_settings: Sequence[tuple[str, str]] = ()) -> list[str]: ...
def plan_sweep(spec: str) -> list[str]: ...
def plan_compare(seeds: int, base_seed: int = 0, envs: Optional[Sequence[str]] = None, settings: Sequence[tuple[str, str]] = ()) -> list[str]: ...
def run_specs(specs: Sequence[str], jobs: int = 0) -> list[str]: ...
def case_table(specs: Sequence[str], results: Sequence[str], title: str = "Results") -> tuple[str, str]: ...
def comparison_table(specs: Sequence[str], results: Sequence[str], title: str = ...) -> tuple[str, str]: ...
