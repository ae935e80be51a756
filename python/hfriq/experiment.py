"""Experiments from Python: Table 1, sweeps and the Gymnasium comparison, run on local
threads or as Ray tasks.

A plan is a list of run specs (JSON, one per run, each with its own seed); any executor runs
them and the results are the same: ``executor="local"`` runs them on ``jobs`` threads in Rust,
``executor="ray"`` as one Ray task per shard (run ``k`` of shard ``i`` is run ``i + k·shards``
of the plan, as ``hfriq experiment run --shard i/n``). On a Ray cluster, call
``ray.init(address="auto")`` first (or set ``RAY_ADDRESS``); the same code then spreads the
shards over the cluster's machines, each of which needs ``hfriq`` installed.
"""

from __future__ import annotations

import errno
import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Optional, Union

from . import _core


@dataclass
class Results:
    """What an experiment gave: every run's record (``case``, ``index``, ``seed``,
    ``episodes``, ``rules``, ``converged``, …, ``steps`` and ``rewards`` per episode), the
    table of the cases (Markdown, as ``hfriq experiment table1`` writes it, or for
    :func:`compare` its ``comparison.md``) and its rows."""

    runs: "list[dict]"
    table: str
    rows: "list[dict]" = field(default_factory=list)


def _run(specs: "list[str]", jobs: int, executor: str, shards: Optional[int]) -> "list[str]":
    if shards is not None and shards < 0:
        # It would make no shards, and no results.
        raise ValueError(f"shards: {shards} must be 0 or more")
    if executor == "local":
        return _core.run_specs(specs, jobs)
    if executor != "ray":
        raise ValueError(f"executor {executor!r}: 'local' or 'ray'")
    import ray

    if not ray.is_initialized():
        ray.init()
    n = shards or max(1, min(len(specs), int(ray.cluster_resources().get("CPU", 1))))
    task = ray.remote(_run_shard)
    futures = [task.remote(specs[i::n]) for i in range(n)]
    results: "list[Optional[str]]" = [None] * len(specs)
    for i, shard in enumerate(ray.get(futures)):
        results[i::n] = shard
    return [r for r in results if r is not None]


def _run_shard(specs: "list[str]") -> "list[str]":
    # One run at a time: Ray gives each task its CPU.
    from hfriq import _core as core

    return core.run_specs(specs, 1)


def _results(specs: "list[str]", results: "list[str]", title: Optional[str], tabulate=_core.case_table) -> Results:
    # Without a title, the table's own (the comparison's is the CLI's).
    table, rows = tabulate(specs, results) if title is None else tabulate(specs, results, title)
    return Results(runs=[json.loads(r) for r in results], table=table, rows=json.loads(rows))


def _text(value: Union[str, "os.PathLike[str]"], name: str, looks_like_text: "Callable[[str], bool]") -> str:
    """The text of the argument ``name``: a file's, for a path (``os.PathLike``, or a string of
    one line that does not read as the text itself), or else the string. A missing file is a
    ``FileNotFoundError`` naming it, not text that fails to parse."""
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name}: expected a path or a file's text, got {type(value).__name__}")
    if isinstance(value, str) and ("\n" in value or (not os.path.exists(value) and looks_like_text(value))):
        return value
    path = os.fspath(value)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, f"{name}: no such file", path)
    with open(path) as f:
        return f.read()


def _pairs(settings: Optional[Mapping[str, Any]]) -> "list[tuple[str, str]]":
    """Settings by dotted path, each value as JSON."""
    return [(key, json.dumps(value)) for key, value in (settings or {}).items()]


def table1(
    seeds: int = 30,
    *,
    jobs: int = 0,
    executor: str = "local",
    shards: Optional[int] = None,
    base_seed: int = 0,
    preset: Optional[str] = None,
    reference_preset: Optional[str] = None,
    correct: Union[str, "os.PathLike[str]", None] = None,
    q_init: Optional[float] = None,
    set: Optional[Mapping[str, Any]] = None,
    set_optimised: Optional[Mapping[str, Any]] = None,
) -> Results:
    """The run cases of the paper's Table 1 on Mountain car, with the neutral control II.0,
    ``seeds`` runs each, as ``hfriq experiment table1 --seeds N`` runs them (the same runs,
    the same table). ``preset`` is the learner of the cases with expert rules (``hfriq`` by
    default), ``reference_preset`` case I's (``friq-reference``); ``correct`` is the correct
    expert base (a path or the text of a ``.rules`` file; the repository's by default);
    ``q_init``, ``set`` and ``set_optimised`` (``{"pruning.q_tolerance": 20}``) are the CLI's
    ``--q-init``, ``--set`` and ``--set-optimised``."""
    # One line of rule text begins with `if` (or is a comment).
    text = None if correct is None else _text(correct, "correct", lambda s: s.lstrip().startswith(("if ", "#")))
    specs = _core.plan_table1(
        seeds, base_seed, preset, text, reference_preset, q_init, _pairs(set), _pairs(set_optimised)
    )
    title = f"Table 1: {seeds} runs per case (base seed {base_seed})"
    return _results(specs, _run(specs, jobs, executor, shards), title)


def sweep(
    spec: Union[str, "os.PathLike[str]"],
    *,
    jobs: int = 0,
    executor: str = "local",
    shards: Optional[int] = None,
) -> Results:
    """A sweep from a TOML spec (a path, or its text), as ``hfriq experiment sweep`` runs it."""
    # One line of TOML sets a key.
    specs = _core.plan_sweep(_text(spec, "spec", lambda s: "=" in s))
    return _results(specs, _run(specs, jobs, executor, shards), "Sweep")


def compare(
    seeds: int = 10,
    *,
    envs: Optional["list[str]"] = None,
    jobs: int = 0,
    executor: str = "local",
    shards: Optional[int] = None,
    base_seed: int = 0,
    set: Optional[Mapping[str, Any]] = None,
) -> Results:
    """FRIQ (presets ``friq`` and ``friq-dense``), HFRIQ with the expert rules of
    ``experts/gym/`` and the tile-coding Sarsa(λ) baseline on the Gymnasium tasks of ``envs``
    (all four by default), ``seeds`` paired runs each, as ``hfriq experiment compare`` runs
    them (the same runs, the table of its ``comparison.md``); ``set`` is its ``--set``, in
    every FRIQ learner."""
    specs = _core.plan_compare(seeds, base_seed, envs, _pairs(set))
    return _results(specs, _run(specs, jobs, executor, shards), None, _core.comparison_table)
