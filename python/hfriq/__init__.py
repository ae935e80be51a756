"""hfriq from Python: FRIQ- and HFRIQ-learning, whose Q-function is a small fuzzy rule base
that you can seed with expert rules, watch being corrected, and read back.

The learning is hfriq's Rust core (``hfriq._core``); these modules turn Gymnasium spaces and
keyword arguments into its calls.

- :class:`Agent`: an agent for any Gymnasium environment with a ``Box`` observation space and a
  ``Discrete`` action space (or a ``Box`` one, given action values).
- :func:`make`: hfriq's built-in environments as ``gymnasium.Env`` s.
- :func:`train`: a whole run on a built-in environment, in Rust with the interpreter released.
- :mod:`hfriq.experiment`: Table 1, sweeps and the Gymnasium comparison, on local threads or
  as Ray tasks.

Errors: :class:`ParseError` (a file that does not read; ``file``, ``line``, ``column``),
:class:`ParameterError` (a ``ValueError`` naming the dotted ``field``), :class:`RunError` (a
run that failed); a missing file is a ``FileNotFoundError``; Ctrl-C raises
``KeyboardInterrupt``.
"""

from ._core import ParameterError, ParseError, RunError, __version__
from .agent import Agent
from .envs import HfriqEnv, environments, make
from .training import train
from . import experiment

__all__ = [
    "Agent",
    "HfriqEnv",
    "ParameterError",
    "ParseError",
    "RunError",
    "__version__",
    "environments",
    "experiment",
    "make",
    "train",
]
