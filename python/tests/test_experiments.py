"""Experiments from Python, locally and on Ray, against the CLI's."""

import json
import subprocess

import hfriq


def _cli_runs(binary, tmp_path, seeds):
    out = tmp_path / "cli"
    subprocess.run(
        [binary, "experiment", "table1", "--seeds", str(seeds), "--out", str(out)],
        check=True,
        capture_output=True,
    )
    runs = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    return sorted((r["case"], r["index"], r["seed"], r["episodes"], r["rules"], r["converged"]) for r in runs)


def _runs(results):
    return sorted((r["case"], r["index"], r["seed"], r["episodes"], r["rules"], r["converged"]) for r in results.runs)


def test_table1_locally_and_on_ray_gives_the_cli_runs(hfriq_binary, tmp_path, repo, monkeypatch):
    monkeypatch.chdir(repo)
    cli = _cli_runs(hfriq_binary, tmp_path, 2)
    local = hfriq.experiment.table1(seeds=2, jobs=2)
    assert _runs(local) == cli
    assert "II.a" in local.table and "II.0" in local.table and len(local.rows) == 10
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        on_ray = hfriq.experiment.table1(seeds=2, executor="ray")
    finally:
        ray.shutdown()
    assert _runs(on_ray) == cli
    assert on_ray.table == local.table


def test_a_sweep(tmp_path):
    spec = tmp_path / "s.toml"
    spec.write_text('name = "alpha"\nenv = "mountain-car"\nseeds = 1\n[grid]\n"update.alpha" = [0.4, 0.5]\n')
    results = hfriq.experiment.sweep(spec)
    assert len(results.runs) == 2
    by_alpha = {r["case"]: (r["episodes"], r["rules"]) for r in results.runs}
    assert by_alpha["update.alpha=0.5"] == (29, 110)


def test_ctrl_c_interrupts_an_experiment_promptly(interrupt):
    import pytest

    interrupt.after(0.5)
    with pytest.raises(KeyboardInterrupt):
        hfriq.experiment.table1(seeds=200, jobs=2)
    interrupt.assert_prompt()


def test_the_comparison_gives_the_clis_runs_and_table(hfriq_binary, tmp_path):
    out = tmp_path / "cli"
    subprocess.run(
        [hfriq_binary, "experiment", "compare", "--seeds", "1", "--env", "gym-pendulum", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    cli = [json.loads(line) for line in (out / "runs.jsonl").read_text().splitlines()]
    results = hfriq.experiment.compare(seeds=1, envs=["gym-pendulum"], jobs=2)
    key = lambda r: (r["case"], r["index"], r["seed"], r["episodes"], r["rules"], r["total_steps"])  # noqa: E731
    assert sorted(map(key, results.runs)) == sorted(map(key, cli))
    assert [row["case"] for row in results.rows] == [
        f"gym-pendulum/{learner}" for learner in ("friq", "friq-dense", "hfriq", "tile-sarsa")
    ]
    # The table is comparison.md's but for the wall times.
    strip = lambda table: [line.rsplit("|", 2)[0] for line in table.splitlines()]  # noqa: E731
    assert strip(results.table) == strip((out / "comparison.md").read_text())


def test_table1_plan_takes_the_cli_settings(hfriq_binary):
    """``set``, ``set_optimised`` and ``q_init`` plan what the CLI's flags plan, run for run."""
    out = subprocess.run(
        [hfriq_binary, "experiment", "plan", "table1", "--seeds", "2", "--q-init", "900",
         "--set", "update.alpha=0.4", "--set-optimised", "pruning.q_tolerance=20"],
        check=True, capture_output=True, text=True,
    )
    cli = [json.loads(line) for line in out.stdout.splitlines()]
    ours = [json.loads(s) for s in hfriq._core.plan_table1(
        2, q_init=900.0, settings=[("update.alpha", "0.4")], optimised_settings=[("pruning.q_tolerance", "20")])]
    assert ours == cli
    optimised = [s for s in ours if s["case"].startswith("III")]
    assert optimised and all(s["learner"]["friq"]["pruning"]["q_tolerance"] == 20 for s in optimised)
    assert all(s["learner"]["friq"]["update"]["alpha"] == 0.4 for s in ours)
