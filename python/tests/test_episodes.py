"""Episodes and evaluations: the same numbers as `ofnav run` and `ofnav eval`."""

import csv
import io
import json
import math

import numpy as np
import pytest

import ofnav

CONFIGS = ["improved-astar+ofnav-mpc", "improved-astar+neural-ofmpc", "astar+ofmpc",
           "improved-astar+mppi"]


@pytest.fixture(scope="module")
def s2(source_dir):
    return ofnav.load_scenario(source_dir / "scenarios" / "s2.yaml")


@pytest.mark.parametrize("config", CONFIGS)
def test_an_episode_is_the_cli_run_of_the_same_seed(source_dir, cli, s2, tmp_path, config):
    seed = 11
    trace_file = tmp_path / "trace.json"
    proc = cli("run", "--scenario", source_dir / "scenarios" / "s2.yaml", "--seed", seed,
               "--config", config, "--json", "--trace", trace_file)
    expected = json.loads(proc.stdout)
    episode = ofnav.run_episode(s2, run_seed=seed, config=config)
    assert episode.outcome.label == expected["outcome"]
    assert episode.steps == expected["steps"]
    assert proc.returncode == (0 if episode.outcome == ofnav.EpisodeOutcome.SUCCESS else 1)
    m = episode.metrics
    for key in ("sim_time_s", "mean_speed_mps", "path_length_m", "tracking_error_m",
                "collision_speed_mps", "replans"):
        assert m[key] == expected[key], key
    assert m["controller"]["steps"] == expected["controller"]["steps"]
    assert m["controller"]["counters"] == expected["controller"]["counters"]
    assert list(episode.start) == expected["start"] and list(episode.goal) == expected["goal"]
    # The whole trace, bit for bit.
    trace = json.loads(trace_file.read_text())
    poses = np.array([s["pose"] for s in trace["steps"]])
    commands = np.array([s["command"] for s in trace["steps"]])
    obstacles = np.array([s["obstacles"] for s in trace["steps"]])
    assert episode.trace["pose"].shape == (episode.steps, 3)
    assert np.array_equal(episode.trace["pose"], poses)
    assert np.array_equal(episode.trace["command"], commands)
    assert np.array_equal(episode.trace["obstacles"], obstacles[:, :, :5])
    assert np.array_equal(episode.trace["present"], obstacles[:, :, 5].astype(bool))
    assert episode.reference.tolist() == trace["reference"]
    # The controller's own values of each step, as the trace file holds them.
    for name, values in episode.trace["diagnostics"].items():
        expected_values = [s["diagnostics"][name] for s in trace["steps"]]
        assert [None if not np.isfinite(v) else v for v in values] == expected_values, name


def test_trace_can_be_left_out(s2):
    episode = ofnav.run_episode(s2, 3, trace=False)
    assert episode.trace["pose"].shape == (0, 3)
    assert episode.steps > 0


def parse_csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def test_evaluate_gives_eval_runs_csv_rows(source_dir, cli, s2, tmp_path):
    configs = "improved-astar+ofnav-mpc,astar+ofmpc,improved-astar+neural-ofmpc"
    out = tmp_path / "eval"
    cli("eval", "--scenario", source_dir / "scenarios" / "s2.yaml", "--runs", 6, "--seed", 5,
        "--configs", configs, "--threads", 2, "--out", out, "--quiet")
    expected_text = (out / "runs.csv").read_text()
    result = ofnav.evaluate(s2, configs.split(","), runs=6, seed=5, threads=1)
    assert result.runs_csv() == expected_text
    # The columns hold the same values as the rows.
    rows = parse_csv(expected_text)
    cols = result.columns()
    assert len(rows) == 18 and len(cols["run"]) == 18
    for i, row in enumerate(rows):
        for key, value in row.items():
            got = cols[key][i]
            if isinstance(got, str):
                assert got == value, key
            else:
                assert float(got) == float(value) or (math.isnan(float(got)) and value == "nan"), key
    summary = json.loads((out / "summary.json").read_text())
    for mine, theirs in zip(result.summaries, summary["configs"]):
        assert mine["config"] == theirs["name"]
        assert mine["successes"] == theirs["successes"]
        assert mine["success_rate"] == theirs["success_rate"]


def test_run_seeds_pair_the_configurations(s2):
    result = ofnav.evaluate(s2, "astar+ofmpc,improved-astar+rpp", runs=3, seed=9, threads=2)
    cols = result.columns()
    assert list(cols["run_seed"][0::2]) == [ofnav.run_seed(9, i) for i in range(3)]
    assert list(cols["run_seed"][0::2]) == list(cols["run_seed"][1::2])
    assert result.configs == ["astar+ofmpc", "improved-astar+rpp"]
    assert result.summaries[1]["failures"]["unavoidable"] is None


def test_instantiate_draws_the_same_episode_every_time(s2):
    a, b = s2.instantiate(4), s2.instantiate(4)
    assert a.start == b.start and a.goal == b.goal
    assert np.array_equal(a.obstacles, b.obstacles)
    assert a.obstacles.shape == (8, 5)
    assert not np.array_equal(a.obstacles, s2.instantiate(5).obstacles)


def test_to_pandas_needs_pandas_only_when_called(s2):
    result = ofnav.evaluate(s2, ["improved-astar+rpp"], runs=2, threads=1)
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError):
            result.to_pandas()
        return
    frame = result.to_pandas()
    assert len(frame) == 2 and list(frame["run_seed"]) == [ofnav.run_seed(1, i) for i in range(2)]
