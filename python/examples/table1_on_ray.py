"""Table 1 over 30 seeds as Ray tasks on a local Ray, against the CLI's run of it.

    python python/examples/table1_on_ray.py CLI_RUN_FOLDER

where CLI_RUN_FOLDER was made by `hfriq experiment table1 --seeds 30 --out CLI_RUN_FOLDER`.
Prints the Ray table and whether every run (case, index, seed, episodes, rules, converged,
steps of every episode) is the CLI's. On a cluster, `ray.init(address="auto")` instead.
"""

import json
import pathlib
import sys
import time

import ray

import hfriq


def key(run: dict) -> tuple:
    return (run["case"], run["index"], run["seed"], run["episodes"], run["rules"], run["converged"], tuple(run["steps"]))


def main() -> None:
    folder = pathlib.Path(sys.argv[1])
    cli = [json.loads(line) for line in (folder / "runs.jsonl").read_text().splitlines()]
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    started = time.perf_counter()
    results = hfriq.experiment.table1(seeds=30, executor="ray")
    seconds = time.perf_counter() - started
    ray.shutdown()
    print(results.table)
    same = sorted(map(key, results.runs)) == sorted(map(key, cli))
    print(f"{len(results.runs)} runs on Ray in {seconds:.1f} s; every run the CLI's: {same}")
    sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
