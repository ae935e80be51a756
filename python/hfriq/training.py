"""Whole runs on a built-in environment, in Rust."""

from __future__ import annotations

import os
from typing import Any, Mapping, Optional, Union

from ._core import DEFAULT_ENVIRONMENT
from .agent import Agent, Experts


def train(
    env: str = DEFAULT_ENVIRONMENT,
    *,
    preset: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    experts: Experts = None,
    q_init: Optional[float] = None,
    seed: int = 0,
    optimize: bool = False,
    max_episodes: Optional[int] = None,
    progress: Optional[bool] = None,
    save: Union[str, "os.PathLike[str]", None] = None,
) -> dict:
    """Train on hfriq's built-in environment ``env`` as ``hfriq train --env ENV`` does, wholly in
    Rust with the interpreter released (Ctrl-C raises ``KeyboardInterrupt``).

    Returns ``{"episodes": [record, ...], "summary": {...}, "agent": Agent}``; ``save`` writes
    the rule base. ``hfriq.train("mountain-car", preset="friq-reference")`` converges after 29
    episodes with 110 rules.
    """
    agent = Agent.for_builtin(
        env, preset=preset, params=params, experts=experts, q_init=q_init, seed=seed, optimize=optimize
    )
    episodes = agent.train(max_episodes=max_episodes, progress=progress)
    if save is not None:
        agent.save(save)
    return {"episodes": episodes, "summary": agent.summary(), "agent": agent}
