"""The GIL is released while episodes, evaluations and plans run."""

import os
import signal
import threading
import time

import pytest

import ofnav


@pytest.fixture(scope="module")
def s3(source_dir):
    return ofnav.load_scenario(source_dir / "scenarios" / "s3.yaml")


def test_python_runs_while_an_evaluation_runs(s3):
    # With the GIL held for the whole call, the loop below could not run until it returned.
    done = threading.Event()
    thread = threading.Thread(target=lambda: (ofnav.evaluate(s3, ["improved-astar+mppi"], runs=2,
                                                             threads=1), done.set()))
    start = time.perf_counter()
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    thread.join()
    elapsed = time.perf_counter() - start
    # Sleeping 1 ms a tick, the loop runs for nearly the whole call: at least a quarter of
    # the ticks it could have made (loose: the machine is shared).
    assert elapsed > 0.05
    assert ticks >= 0.25 * elapsed / 0.0011


def episodes(scenario, seeds):
    for seed in seeds:
        ofnav.run_episode(scenario, seed, config="improved-astar+ofmpc", trace=False)


@pytest.mark.serial
def test_two_threads_run_episodes_faster_than_one(s3):
    # 80 OFMPC episodes of S3 (about 5 ms each): some 0.4 s of work a pass, long enough that
    # thread start-up and timer noise do not decide the ratio.
    seeds = list(range(80))
    ratios = []
    for _ in range(3):  # the machine is shared: best of three
        t0 = time.perf_counter()
        episodes(s3, seeds)
        one = time.perf_counter() - t0
        threads = [threading.Thread(target=episodes, args=(s3, seeds[i::2])) for i in range(2)]
        t0 = time.perf_counter()
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        two = time.perf_counter() - t0
        ratios.append(two / one)
        if ratios[-1] < 0.9:
            break
    # On two free cores the ratio is about 0.5; with the GIL held it would be about 1.
    assert min(ratios) < 0.9, ratios


@pytest.mark.parametrize("call", ["evaluate", "run_episode"])
def test_ctrl_c_stops_a_long_call_with_keyboard_interrupt(s3, call):
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        if call == "evaluate":
            ofnav.evaluate(s3, ["improved-astar+mppi"], runs=50, threads=1)
        else:  # mppi takes about a millisecond a step: 12000 steps would take several seconds
            for seed in range(20):
                ofnav.run_episode(s3, seed, config="improved-astar+mppi", trace=False)
    timer.join()
    # 50 MPPI runs take about a minute; the stop comes within a control step of the signal.
    assert time.perf_counter() - start < 3.0
    # And the next call runs normally.
    assert ofnav.run_episode(s3, 1, config="improved-astar+rpp", trace=False).steps > 0
