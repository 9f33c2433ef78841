"""Planning: every planner on every bundled map gives the CLI's path, point for point."""

import numpy as np
import pytest

import ofnav

MAPS = ["office", "warehouse", "maze", "cluttered"]


def endpoints(pm):
    """Two traversable cell centres a quarter and three quarters through the traversable cells
    in row-major order, which on every bundled map are far apart."""
    free = np.flatnonzero(pm.traversable().ravel())
    grid = pm.grid
    a, b = free[len(free) // 4], free[(3 * len(free)) // 4]
    return (grid.cell_center(int(a % grid.width), int(a // grid.width)),
            grid.cell_center(int(b % grid.width), int(b // grid.width)))


@pytest.mark.parametrize("map_name", MAPS)
def test_every_planner_matches_the_cli_point_for_point(source_dir, cli_json, map_name):
    map_file = source_dir / "maps" / f"{map_name}.yaml"
    # The CLI's defaults: a 0.12 m robot (--robot-radius).
    pm = ofnav.PlanningMap(ofnav.load_map(map_file), inflation_radius_m=0.12)
    start, goal = endpoints(pm)
    out = cli_json("plan", "--map", map_file, "--planner", "all", "--json",
                   "--start", f"{start[0]!r},{start[1]!r}", "--goal", f"{goal[0]!r},{goal[1]!r}")
    by_name = {p["planner"]: p for p in out["planners"]}
    assert set(by_name) == set(ofnav.planner_names())
    for name in ofnav.planner_names():
        result = ofnav.make_planner(name, pm).plan(start, goal)
        expected = by_name[name]
        assert result.status.label == expected["status"], name
        if name == "rrt-star" and not result.ok:
            continue  # its iteration budget may end it first: the same status as the CLI's
        assert result.ok, name
        assert result.waypoints.shape[1] == 2 and result.waypoints.dtype == np.float64
        # Exactly equal: the same C++ call on the same map; JSON keeps every bit of a double.
        assert result.waypoints.tolist() == expected["waypoints"], name
        for key in ("length_m", "waypoints", "turns", "min_clearance_m", "mean_clearance_m",
                    "expansions"):
            assert result.metrics[key] == expected["metrics"][key], (name, key)
        assert np.allclose(result.dense[0], start) and np.allclose(result.dense[-1], goal)


def test_refused_requests_are_statuses_not_exceptions():
    grid = ofnav.OccupancyGrid.from_numpy(np.zeros((10, 10), dtype=np.uint8), 0.1)
    planner = ofnav.make_planner("astar", ofnav.PlanningMap(grid))
    assert planner.plan((0.55, 0.55), (5.0, 5.0)).status == ofnav.PlanStatus.GOAL_OUT_OF_BOUNDS
    assert not planner.plan((-1.0, 0.5), (0.5, 0.5))
    ok = planner.plan((0.15, 0.15), (0.85, 0.15))
    assert ok.ok and ok.metrics["length_m"] == pytest.approx(0.7)
    # A path of 8-connected cells, first and last the endpoints' cells.
    assert ok.cells[0].tolist() == [1, 1] and ok.cells[-1].tolist() == [8, 1]


def test_settings_are_the_scenario_keys(source_dir):
    pm = ofnav.PlanningMap(ofnav.load_map(source_dir / "maps" / "office.yaml"), inflation_radius_m=0.12)
    assert ofnav.planner_parameters()["sdm"]["safety_distance_m"] == pytest.approx(0.4)
    four = ofnav.make_planner("astar", pm, connectivity="4").plan((1, 1), (8, 6))
    eight = ofnav.make_planner("astar", pm).plan((1, 1), (8, 6))
    assert four.metrics["length_m"] > eight.metrics["length_m"]
    with pytest.raises(ValueError, match="unknown parameter 'conectivity'"):
        ofnav.make_planner("astar", pm, conectivity="4")
    with pytest.raises(ValueError, match="connectivity: expected one of 4, 8"):
        ofnav.make_planner("astar", pm, connectivity=4)
    with pytest.raises(ValueError, match="unknown planner 'a-star'"):
        ofnav.make_planner("a-star", pm)
    with pytest.raises(ValueError, match="max_time_s"):
        ofnav.make_planner("astar", pm).plan((1, 1), (8, 6), max_time_s=0.0)
    with pytest.raises(ValueError, match=r"start: expected \(x, y\)"):
        ofnav.make_planner("astar", pm).plan((1, 1, 1), (8, 6))
    with pytest.raises(ValueError, match="finite"):
        ofnav.make_planner("astar", pm).plan((float("nan"), 1), (8, 6))
