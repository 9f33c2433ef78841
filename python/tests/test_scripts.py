"""scripts/moving-hits.py on a hand-made trace."""

import importlib.util


def load_moving_hits(source_dir):
    path = source_dir / "scripts" / "moving-hits.py"
    spec = importlib.util.spec_from_file_location("moving_hits", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_moving_hits_finds_the_last_moment_a_full_brake_could_start(source_dir):
    # The robot (r = 0.12) drives along +x at 0.5 m/s, 0.025 m a step (dt = 0.05), at a disc
    # (r = 0.25) standing at x = 1.01: touching once x > 1.01 - 0.37 = 0.64, at step 26
    # (x = 0.65), t = 1.3 s. A full brake (1 m/s^2) goes 0.45, 0.40, ... m/s: 0.11 m while still
    # above 0.05 m/s. Started at step i (x = 0.025 i) it is safe while 0.025 i + 0.11 < 0.64:
    # i = 21 (0.635), not 22 (at 0.20 m/s it reaches 0.6475). So braking had to start
    # 1.3 - 21 * 0.05 = 0.25 s before the contact. The controller warned from step 22 on
    # (0.2 s before): too late to stop.
    moving_hits = load_moving_hits(source_dir)
    disc = [1.01, 0.0, 0.0, 0.0, 0.25, True]
    steps = [{"pose": [0.025 * i, 0.0, 0.0], "command": [0.5, 0.0],
              "diagnostics": {"contact_s": 0.1 if i >= 22 else None}, "obstacles": [disc]}
             for i in range(26)]
    trace = {"dt": 0.05, "steps": steps, "final": {"collided_obstacle": 0, "obstacles": [disc]}}
    limits = {"radius_m": 0.12, "a_max": 1.0, "alpha_max": 1.0}
    x = moving_hits.analyse(trace, limits)
    assert abs(x["contact_s"] - 1.3) < 1e-9
    assert abs(x["last_brake_s"] - 0.25) < 1e-9
    assert abs(x["warned_s"] - 0.2) < 1e-9
    assert x["v_contact"] == 0.5
