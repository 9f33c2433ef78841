"""What the Python bindings cost, measured in one run (docs/python.md#performance).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bindings.py [--runs 100] [--repeats 5]

1. One compute() call from Python: ofnav-mpc on S3's first episode state (16 obstacles),
   against the same controller's step inside the C++ runner (the harness's step p50).
2. A Python controller run by the C++ episode runner: a trivial Controller subclass against
   the C++ rpp on the same episodes, per step.
3. evaluate() of RUNS S3 runs from Python against `ofnav eval` with the same configurations,
   seed and thread count (printing its table, without --out: no files to fsync), alternated
   REPEATS times; medians and their ratio. One more CLI run with --out checks that runs.csv is
   the same.
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import ofnav

ROOT = Path(__file__).resolve().parents[1]
CLI = os.environ.get("OFNAV_CLI", str(ROOT / "build" / "ofnav"))


def compute_cost(scenario, name, calls=20000):
    inst = scenario.instantiate(ofnav.run_seed(1, 0))
    planner = ofnav.make_planner("improved-astar", scenario.map)
    path = planner.plan(tuple(inst.start)[:2], inst.goal)
    controller = ofnav.make_controller(name, scenario.map, settings=scenario.controller_settings)
    controller.reset(path.dense)
    pose, obstacles = tuple(inst.start), inst.obstacles
    for _ in range(100):
        controller.compute(pose, (0.0, 0.0), obstacles)
    samples = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(calls // 5):
            controller.compute(pose, (0.0, 0.0), obstacles)
        samples.append((time.perf_counter() - t0) / (calls // 5))
    return statistics.median(samples), obstacles.shape[0]


class Hold(ofnav.Controller):
    """Drives at 0.5 m/s straight: the cheapest possible Python controller."""

    def __init__(self):
        super().__init__("bench-hold")

    def reset(self, path):
        pass

    def compute(self, pose, previous, obstacles, step):
        return (0.5, 0.0)


def python_controller_cost(scenario, runs):
    ofnav.register_controller("bench-hold", lambda context: Hold())
    r = ofnav.evaluate(scenario, ["improved-astar+bench-hold", "improved-astar+rpp"], runs=runs,
                       threads=1)
    cols = r.columns()
    per_step = {}
    for name in r.configs:
        idx = [i for i, c in enumerate(cols["config"]) if c == name]
        steps = sum(int(cols["steps"][i]) for i in idx)
        per_step[name] = sum(float(cols["controller_time_s"][i]) for i in idx) / steps
    return per_step


def evaluate_vs_cli(scenario_file, runs, repeats, threads):
    configs = "improved-astar+ofnav-mpc,astar+ofmpc,improved-astar+ofmpc"
    scenario = ofnav.load_scenario(scenario_file)
    py, cli = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeats):
            t0 = time.perf_counter()
            subprocess.run([CLI, "eval", "--scenario", scenario_file, "--runs", str(runs),
                            "--configs", configs, "--threads", str(threads), "--quiet"],
                           check=True, capture_output=True)
            cli.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            result = ofnav.evaluate(scenario, configs.split(","), runs=runs, threads=threads)
            result.runs_csv()
            py.append(time.perf_counter() - t0)
        subprocess.run([CLI, "eval", "--scenario", scenario_file, "--runs", str(runs),
                        "--configs", configs, "--threads", str(threads), "--quiet",
                        "--out", f"{tmp}/e"], check=True, capture_output=True)
        same = (Path(f"{tmp}/e/runs.csv").read_text() == result.runs_csv())
    return statistics.median(py), statistics.median(cli), py, cli, same


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    s3_file = str(ROOT / "scenarios" / "s3.yaml")
    s3 = ofnav.load_scenario(s3_file)

    harness = ofnav.evaluate(s3, ["improved-astar+ofnav-mpc", "improved-astar+rpp"], runs=10,
                             threads=1).summaries
    for name, summary in zip(("ofnav-mpc", "rpp"), harness):
        call, m = compute_cost(s3, name)
        print(f"compute() from Python, {name}, {m} obstacles: {1e6 * call:.2f} us a call "
              f"(median of 5 batches of the first state); the C++ step inside the runner: p50 "
              f"{summary['step_time_us_p50']:.2f} us (10 runs)")

    per_step = python_controller_cost(s3, 20)
    hold, rpp = per_step["improved-astar+bench-hold"], per_step["improved-astar+rpp"]
    print(f"Python controller in the C++ runner: {1e6 * hold:.2f} us a step "
          f"(C++ rpp: {1e6 * rpp:.2f} us a step; 20 S3 runs, 1 thread)")

    py, cli, pys, clis, same = evaluate_vs_cli(s3_file, args.runs, args.repeats, args.threads)
    print(f"evaluate {args.runs} S3 runs x 3 configs, {args.threads} thread(s): Python "
          f"{py:.2f} s, CLI {cli:.2f} s (medians of {args.repeats}); Python / CLI = "
          f"{py / cli:.3f}; runs.csv identical: {same}")
    print("  Python:", " ".join(f"{t:.2f}" for t in pys))
    print("  CLI:   ", " ".join(f"{t:.2f}" for t in clis))


if __name__ == "__main__":
    main()
