"""Plan on a ROS map with two planners and plot both paths with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/plan_ros_map.py \
        --map maps/office.yaml --start 1,1 --goal 8,6 --out office_paths.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ofnav  # noqa: E402


def point(text):
    x, y = (float(v) for v in text.split(","))
    return x, y


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="maps/office.yaml")
    parser.add_argument("--start", type=point, default=(1.0, 1.0))
    parser.add_argument("--goal", type=point, default=(8.0, 6.0))
    parser.add_argument("--robot-radius", type=float, default=0.12)
    parser.add_argument("--planners", default="astar,improved-astar")
    parser.add_argument("--out", default="paths.png")
    args = parser.parse_args()

    grid = ofnav.load_map(args.map)
    pm = ofnav.PlanningMap(grid, inflation_radius_m=args.robot_radius)
    res, (ox, oy, _) = grid.resolution, tuple(grid.origin)
    extent = (ox, ox + grid.width * res, oy, oy + grid.height * res)

    fig, ax = plt.subplots(figsize=(8, 8 * grid.height / grid.width))
    # Row 0 is the bottom row: origin="lower" draws it there.
    ax.imshow(grid.to_numpy() == 1, cmap="Greys", origin="lower", extent=extent)
    for name in args.planners.split(","):
        result = ofnav.make_planner(name, pm).plan(args.start, args.goal)
        if not result.ok:
            print(f"{name}: {result.status.label}")
            continue
        m = result.metrics
        print(f"{name}: {m['length_m']:.2f} m, {m['waypoints']} waypoints, "
              f"min clearance {m['min_clearance_m']:.2f} m, {1e3 * m['planning_time_s']:.2f} ms")
        ax.plot(result.dense[:, 0], result.dense[:, 1], lw=2, label=f"{name} ({m['length_m']:.1f} m)")
        ax.plot(result.waypoints[:, 0], result.waypoints[:, 1], "o", ms=3)
    ax.plot(*args.start, "g^", ms=10, label="start")
    ax.plot(*args.goal, "r*", ms=12, label="goal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper left")
    fig.savefig(args.out, dpi=100, bbox_inches="tight")
    print(f"wrote {args.out}")
    return 0 if np.isfinite(extent).all() else 1


if __name__ == "__main__":
    raise SystemExit(main())
