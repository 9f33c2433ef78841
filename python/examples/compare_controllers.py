"""Compare two controllers on the same 100 episodes of a scenario (paired run seeds).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/compare_controllers.py \
        --scenario scenarios/s2.yaml --runs 100

Prints each configuration's success rate and mean time to goal, and the exact McNemar test on
the runs only one of the two completed (the same test docs/results.md reports).
"""

import argparse
from math import comb

import ofnav


def mcnemar_p(b, c):
    """Exact two-sided McNemar p-value on b and c discordant pairs."""
    n = b + c
    if n == 0:
        return 1.0
    tail = sum(comb(n, i) for i in range(min(b, c) + 1)) / 2.0**n
    return min(1.0, 2.0 * tail)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="scenarios/s2.yaml")
    parser.add_argument("--configs", default="improved-astar+ofnav-mpc,improved-astar+neural-ofmpc")
    parser.add_argument("--runs", type=int, default=100)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--threads", type=int, default=0)
    args = parser.parse_args()
    configs = args.configs.split(",")
    if len(configs) != 2:
        parser.error("--configs: give exactly two PLANNER+CONTROLLER configurations")

    result = ofnav.evaluate(args.scenario, configs, runs=args.runs, seed=args.seed,
                            threads=args.threads)
    for s in result.summaries:
        lo, hi = s["success_ci95"]
        print(f"{s['config']:32s} success {100 * s['success_rate']:5.1f} % "
              f"[{100 * lo:.1f}, {100 * hi:.1f}]  time to goal {s['mean_time_to_goal_s']:.1f} s  "
              f"hit moving {s['failures']['hit_moving']}  hit standing {s['failures']['hit_standing']}")
    cols = result.columns()
    ok = [o == "success" for o in cols["outcome"]]
    first, second = ok[0::2], ok[1::2]  # run-major: the two configurations of each run
    only_first = sum(a and not b for a, b in zip(first, second))
    only_second = sum(b and not a for a, b in zip(first, second))
    print(f"only {configs[0]}: {only_first}, only {configs[1]}: {only_second}, "
          f"McNemar p = {mcnemar_p(only_first, only_second):.3g}")
    print(f"{result.runs * 2} episodes in {result.wall_time_s:.1f} s")


if __name__ == "__main__":
    main()
