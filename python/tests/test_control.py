"""Controllers: the built-in ones from Python, and a Python controller run by the C++ runner."""

import math

import numpy as np
import pytest

import ofnav


@pytest.fixture(scope="module")
def open_map():
    # 10 m x 10 m of free space, 0.1 m cells.
    return ofnav.PlanningMap(ofnav.OccupancyGrid.from_numpy(np.zeros((100, 100), np.uint8), 0.1))


@pytest.mark.parametrize("name", ["ofmpc", "neural-ofmpc", "dwa", "rpp", "mppi", "ofnav-mpc"])
def test_every_deployable_controller_drives_along_a_straight_path(open_map, name):
    controller = ofnav.make_controller(name, open_map)
    assert controller.name == name
    controller.reset(np.array([[1.0, 5.0], [9.0, 5.0]]))
    pose, previous = ofnav.Pose2(1.0, 5.0, 0.0), (0.0, 0.0)
    for step in range(40):
        r = controller.compute(pose, previous, None, step)
        # eq. 8 at dt = 0.05: |dv| <= a_max dt = 0.05 m/s, |d omega| <= alpha_max dt = 0.05 rad/s.
        assert abs(r.v - previous[0]) <= 0.05 + 1e-12
        assert abs(r.omega - previous[1]) <= 0.05 + 1e-12
        previous = r.command
    assert previous[0] > 0.5  # speeding up along the free path
    assert sum(controller.stats()["steps"].values()) == 40


def test_obstacles_are_an_m_by_4_or_5_array(open_map):
    c = ofnav.make_controller("ofnav-mpc", open_map)
    c.reset([[1.0, 5.0], [9.0, 5.0]])
    head_on = np.array([[2.0, 5.0, -0.5, 0.0]])
    assert c.compute((1.0, 5.0, 0.0), (0.0, 0.0), head_on).status in set(ofnav.ControlStatus.__members__.values())
    c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.array([[2.0, 5.0, -0.5, 0.0, 0.3]]))
    c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.zeros((0, 4)))
    with pytest.raises(ValueError, match=r"\(M, 4\) or \(M, 5\).*shape \(1, 3\)"):
        c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.zeros((1, 3)))
    with pytest.raises(ValueError, match=r"element \[0, 2\] is nan"):
        c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.array([[2.0, 5.0, np.nan, 0.0]]))
    with pytest.raises(ValueError, match="radius of row 0"):
        c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.array([[2.0, 5.0, 0.0, 0.0, -1.0]]))
    with pytest.raises(ValueError, match="dtype"):
        c.compute((1.0, 5.0, 0.0), (0.0, 0.0), np.array([["a", "b", "c", "d"]]))
    with pytest.raises(ValueError, match="pose"):
        c.compute((1.0, 5.0), (0.0, 0.0))


def test_parameters_are_the_scenario_controller_tables(open_map):
    assert "horizon_s" in ofnav.controller_parameters("ofnav-mpc")
    assert set(ofnav.controller_parameters()) >= {"ofmpc", "mppi", "ofnav-mpc"}
    c = ofnav.make_controller("mppi", open_map, batch_size=64, seed=3)
    assert c.name == "mppi"
    with pytest.raises(ValueError, match="mppi: unknown parameter 'batchsize'.*batch_size"):
        ofnav.make_controller("mppi", open_map, batchsize=64)
    with pytest.raises(ValueError, match="batch_size"):
        ofnav.make_controller("mppi", open_map, batch_size=0)
    with pytest.raises(ValueError, match="limits: unknown parameter 'vmax'"):
        ofnav.make_controller("rpp", open_map, limits={"vmax": 2.0})
    with pytest.raises(ValueError, match="unknown controller 'pid'"):
        ofnav.make_controller("pid", open_map)


class Straight(ofnav.Controller):
    """Drives at a constant speed and counts its calls; asks for more than the robot can do."""

    def __init__(self):
        super().__init__("py-straight")
        self.resets = 0
        self.calls = 0

    def reset(self, path):
        assert isinstance(path, ofnav.ReferencePath) and path.length > 0
        self.resets += 1

    def compute(self, pose, previous, obstacles, step):
        assert obstacles.shape[1] == 5
        self.calls += 1
        return (5.0, 0.0)  # 5 m/s: clamped to v_max = 1 m/s, a_max dt = 0.05 m/s per step


made = []


def straight_factory(context):
    assert context["dt"] == 0.05 and context["limits"]["v_max"] == 1.0
    c = Straight()
    made.append(c)
    return c


ofnav.register_controller("py-straight", straight_factory)


def test_a_python_controller_runs_in_the_cpp_episode_runner(source_dir):
    scenario = ofnav.load_scenario(source_dir / "scenarios" / "s1.yaml")
    episode = ofnav.run_episode(scenario, 2, config="improved-astar+py-straight")
    controller = made[-1]
    assert controller.resets == 1 and controller.calls == episode.steps
    v = episode.trace["command"][:, 0]
    # Clamped by eq. 8: the speed ramps 0.05 m/s a step to v_max.
    assert v[0] == pytest.approx(0.05) and v.max() == pytest.approx(1.0)
    assert np.all(np.diff(v) <= 0.05 + 1e-12)
    assert "py-straight" in ofnav.controller_names()
    # And in the evaluation harness, beside a built-in one, on worker threads.
    result = ofnav.evaluate(scenario, ["improved-astar+py-straight", "improved-astar+rpp"], runs=3,
                            threads=2)
    assert [s["runs"] for s in result.summaries] == [3, 3]


class Broken(ofnav.Controller):
    def __init__(self):
        super().__init__("py-broken")

    def reset(self, path):
        pass

    def compute(self, pose, previous, obstacles, step):
        if step == 5:
            raise ZeroDivisionError("step five")
        return ofnav.ControlResult(0.2, 0.0, ofnav.ControlStatus.OK)


class NoCompute(ofnav.Controller):
    def __init__(self):
        super().__init__("py-no-compute")

    def reset(self, path):
        pass


ofnav.register_controller("py-broken", lambda context: Broken())
ofnav.register_controller("py-no-compute", lambda context: NoCompute())
ofnav.register_controller("py-not-a-controller", lambda context: 42)


def test_errors_in_a_python_controller_reach_the_caller(source_dir):
    scenario = ofnav.load_scenario(source_dir / "scenarios" / "s1.yaml")
    with pytest.raises(ZeroDivisionError, match="step five"):
        ofnav.run_episode(scenario, 1, config="improved-astar+py-broken")
    with pytest.raises(RuntimeError, match="does not define compute"):
        ofnav.run_episode(scenario, 1, config="improved-astar+py-no-compute")
    with pytest.raises(ValueError, match="must return an ofnav.Controller, got 42"):
        ofnav.run_episode(scenario, 1, config="improved-astar+py-not-a-controller")
    with pytest.raises(ValueError, match="already registered"):
        ofnav.register_controller("py-broken", lambda context: Broken())
    with pytest.raises(ValueError, match="built-in"):
        ofnav.register_controller("rpp", lambda context: Broken())


def test_a_wrong_return_value_is_named(source_dir):
    class Bad(ofnav.Controller):
        def __init__(self):
            super().__init__("bad")

        def reset(self, path):
            pass

        def compute(self, pose, previous, obstacles, step):
            return "fast"

    ofnav.register_controller("py-bad-return", lambda context: Bad())
    scenario = ofnav.load_scenario(source_dir / "scenarios" / "s1.yaml")
    with pytest.raises(ValueError, match=r"expected a ControlResult, \(v, omega\).*'fast'"):
        ofnav.run_episode(scenario, 1, config="improved-astar+py-bad-return")


def test_a_controller_that_returns_nan_is_refused(source_dir):
    class Nan(ofnav.Controller):
        def __init__(self):
            super().__init__("py-nan")

        def reset(self, path):
            pass

        def compute(self, pose, previous, obstacles, step):
            return (math.nan, 0.0)

    ofnav.register_controller("py-nan", lambda context: Nan())
    scenario = ofnav.load_scenario(source_dir / "scenarios" / "s1.yaml")
    with pytest.raises(ValueError, match="v: expected a finite number"):
        ofnav.run_episode(scenario, 1, config="improved-astar+py-nan")


def test_the_shipped_model_says_what_it_was_trained_on(source_dir):
    # models/neural_ofmpc.ofnn, re-made on the pinned kernels (docs/neural_ofmpc.md).
    model = ofnav.load_model(source_dir / "models" / "neural_ofmpc.ofnn")
    assert model.training_seed == 1
    assert model.commit == "6e70a81"
    assert model.training_kernels.startswith("ATen AVX2, OpenBLAS Haswell")
