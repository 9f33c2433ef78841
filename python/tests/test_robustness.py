"""Bad arguments raise Python exceptions (never crash the interpreter); strided arrays work."""

import numpy as np
import pytest

import ofnav

EXPECTED = (TypeError, ValueError, RuntimeError, OSError, OverflowError)


@pytest.fixture(scope="module")
def pm():
    return ofnav.PlanningMap(ofnav.OccupancyGrid.from_numpy(np.zeros((50, 50), np.uint8), 0.1))


def test_strided_and_fortran_arrays_are_read_like_contiguous_ones(pm):
    cells = np.zeros((6, 8), dtype=np.uint8)
    cells[2, 3] = 1
    a = ofnav.OccupancyGrid.from_numpy(cells, 0.1).to_numpy()
    assert np.array_equal(ofnav.OccupancyGrid.from_numpy(np.asfortranarray(cells), 0.1).to_numpy(), a)
    wide = np.zeros((6, 16), dtype=np.uint8)
    wide[:, ::2] = cells
    assert np.array_equal(ofnav.OccupancyGrid.from_numpy(wide[:, ::2], 0.1).to_numpy(), a)

    c1 = ofnav.make_controller("ofnav-mpc", pm)
    c2 = ofnav.make_controller("ofnav-mpc", pm)
    path = np.array([[0.5, 2.5], [4.5, 2.5]])
    c1.reset(path)
    c2.reset(np.asfortranarray(path))
    obstacles = np.array([[2.0, 2.5, -0.4, 0.0, 0.3], [3.0, 1.0, 0.0, 0.4, 0.3]])
    strided = np.zeros((2, 10))
    strided[:, ::2] = obstacles
    for _ in range(5):
        r1 = c1.compute((0.5, 2.5, 0.0), (0.1, 0.0), obstacles)
        r2 = c2.compute((0.5, 2.5, 0.0), (0.1, 0.0), strided[:, ::2])
        assert r1.command == r2.command


def calls(pm):
    planner = ofnav.make_planner("astar", pm)
    controller = ofnav.make_controller("rpp", pm)
    return [
        lambda: ofnav.load_map(None),
        lambda: ofnav.load_map(42),
        lambda: ofnav.load_map("/dev/null"),
        lambda: ofnav.load_scenario(""),
        lambda: ofnav.load_model("/"),
        lambda: ofnav.OccupancyGrid(-1, 5, 0.1),
        lambda: ofnav.OccupancyGrid(10**6, 10**6, 0.1),
        lambda: ofnav.OccupancyGrid(5, 5, 0.0),
        lambda: ofnav.OccupancyGrid(5, 5, 0.1, origin=(0, 0)),
        lambda: ofnav.OccupancyGrid.from_numpy("cells", 0.1),
        lambda: ofnav.OccupancyGrid.from_numpy(np.zeros((2, 2, 2), np.uint8), 0.1),
        lambda: ofnav.OccupancyGrid.from_numpy(np.zeros((2, 2), np.uint8), 0.1, origin=(np.inf, 0, 0)),
        lambda: ofnav.PlanningMap(None),
        lambda: ofnav.PlanningMap(pm.grid, inflation_radius_m=-1.0),
        lambda: ofnav.PlanningMap(pm.grid, inflation_radius_m=float("nan")),
        lambda: ofnav.make_planner(None, pm),
        lambda: ofnav.make_planner("astar", None),
        lambda: ofnav.make_planner("astar", pm, sdm=5),
        lambda: ofnav.make_planner("astar", pm, sdm={"weight": "heavy"}),
        lambda: ofnav.make_planner("astar", pm, dense_spacing_m=True),
        lambda: planner.plan("ab", "cd"),
        lambda: planner.plan((0, 0), (1, 1), max_expansions=-5),
        lambda: planner.plan((0, 0), (1, 1), max_time_s=float("inf") * 0),
        lambda: ofnav.make_controller("rpp", None),
        lambda: ofnav.make_controller("rpp", pm, limits=3),
        lambda: ofnav.make_controller("rpp", pm, dt=0.0),
        lambda: ofnav.make_controller("rpp", pm, settings={"rpp": {"lookahead": 1}}),
        lambda: ofnav.make_controller("neural-ofmpc", pm, model="/nonexistent.ofnn"),
        lambda: controller.reset([]),
        lambda: controller.reset(np.full((3, 2), np.nan)),
        lambda: controller.compute(None),
        lambda: controller.compute((0, 0, 0), obstacles="many"),
        lambda: controller.compute((0, 0, 0), previous=(np.nan, 0)),
        lambda: ofnav.ReferencePath(np.zeros((0, 2))),
        lambda: ofnav.generate_map("random", width_m=1e9, height_m=1e9),
        lambda: ofnav.generate_map("random", density="high"),
        lambda: ofnav.generate_map("barn", fill_fraction=0.9, max_attempts=1),
        lambda: ofnav.register_controller("", lambda c: None),
        lambda: ofnav.register_controller("a+b", lambda c: None),
        lambda: ofnav.evaluate("/nonexistent.yaml"),
        lambda: ofnav.run_seed(-1, 0),
        lambda: ofnav.controller_parameters("nothing"),
        lambda: ofnav.Controller(None),
    ]


def test_bad_arguments_raise_and_do_not_crash(pm):
    import inspect

    for call in calls(pm):
        source = inspect.getsource(call).strip()
        try:
            call()
        except EXPECTED:
            continue
        except Exception as e:  # noqa: BLE001 - any other type is a finding
            pytest.fail(f"{source} raised {type(e).__name__}: {e}")
        pytest.fail(f"{source} did not raise")


@pytest.mark.parametrize("name", ["ofmpc", "rpp", "mppi", "ofnav-mpc"])
def test_compute_before_reset_is_refused(pm, name):
    c = ofnav.make_controller(name, pm)
    with pytest.raises(RuntimeError, match=r"reset\(path\) first"):
        c.compute((1.0, 1.0, 0.0))
    c.reset([[1.0, 1.0], [4.0, 1.0]])
    assert np.isfinite(c.compute((1.0, 1.0, 0.0)).v)
