#!/usr/bin/env python3
"""When could the robot still have stopped? One row per run of an `ofnav eval` that ended with
an obstacle hitting the robot while it moved (|v| > 0.05 m/s, eval::kMovingSpeedMps).

Each such run is run again with `ofnav run --trace` (its run seed, its configuration), and two
times before the contact are read from the trace:

  last_brake_s  the latest time before contact at which braking at the robot's full deceleration
                (a_max, alpha_max, exact arcs, as the simulator steps it) would have left the
                robot at rest, or out of reach, when the obstacle's true track (the trace's) got
                there. Braking later still hits it while it moves.
  warned_s      how long before contact the controller's own prediction first had no clear
                maneuver (the trace's `contact_s` diagnostic set without a break up to the
                contact; ofnav-mpc's and the oracle's traces carry it).

warned_s < last_brake_s: the warning came too late for any stop. Where the trace ends before the
obstacle would have reached a braking robot, its track is continued at its last velocity.

Usage: scripts/moving-hits.py --ofnav build/ofnav --scenario scenarios/s2.yaml --eval out/s2
       [--config improved-astar+ofnav-mpc]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

MOVING = 0.05  # [m/s] eval::kMovingSpeedMps


def robot_limits(ofnav, scenario):
    out = subprocess.run([ofnav, "run", "--scenario", scenario, "--print-config"],
                         capture_output=True, text=True, check=True).stdout
    limits, inside = {}, False
    for line in out.splitlines():
        if line.startswith("robot:"):
            inside = True
            continue
        if inside:
            if not line.startswith("  "):
                break
            key, _, value = line.strip().partition(":")
            limits[key] = float(value)
    return limits


def arc(x, y, th, v, w, dt):
    if abs(w) < 1e-9:
        return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
    return (x + v / w * (math.sin(th + w * dt) - math.sin(th)),
            y - v / w * (math.cos(th + w * dt) - math.cos(th)), th + w * dt)


def analyse(trace, limits):
    steps, dt = trace["steps"], trace["dt"]
    j = trace["final"]["collided_obstacle"]
    track = [s["obstacles"][j] for s in steps] + [trace["final"]["obstacles"][j]]
    reach = limits["radius_m"] + track[0][4]

    def obstacle_at(k):
        if k < len(track):
            return track[k][0], track[k][1]
        o, extra = track[-1], k - len(track) + 1
        return o[0] + o[2] * dt * extra, o[1] + o[3] * dt * extra

    def braking_is_safe(i):
        # Trace step i holds the pose before its command; the previous command is the state.
        x, y, th = steps[i]["pose"]
        v, w = steps[i - 1]["command"] if i > 0 else (0.0, 0.0)
        for k in range(int(10.0 / dt)):
            v = max(0.0, v - limits["a_max"] * dt) if v >= 0 else min(0.0, v + limits["a_max"] * dt)
            w -= math.copysign(min(abs(w), limits["alpha_max"] * dt), w)
            x, y, th = arc(x, y, th, v, w, dt)
            ox, oy = obstacle_at(i + k + 1)
            if math.hypot(ox - x, oy - y) < reach:
                return abs(v) <= MOVING
            if abs(v) <= MOVING and (i + k + 1) >= len(track):
                return True  # at rest before the trace's end: any later hit is one at rest
        return True

    n = len(steps)
    last = next((i for i in range(n - 1, -1, -1) if braking_is_safe(i)), None)
    warn = n - 1
    while warn > 0 and steps[warn - 1]["diagnostics"].get("contact_s") is not None:
        warn -= 1
    if steps[n - 1]["diagnostics"].get("contact_s") is None:
        warn = n  # never warned
    contact = n * dt
    heading = lambda k: math.atan2(track[k][3], track[k][2])
    back = max(0, n - int(round(3.0 / dt)))
    return {
        "contact_s": contact,
        "v_contact": steps[-1]["command"][0],
        "last_brake_s": None if last is None else contact - last * dt,
        "warned_s": contact - warn * dt,
        "turn_3s_deg": math.degrees(abs(math.remainder(heading(n) - heading(back), 2 * math.pi))),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--ofnav", default="build/ofnav")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--eval", required=True, help="an `ofnav eval --out` folder")
    ap.add_argument("--config", default="improved-astar+ofnav-mpc")
    a = ap.parse_args()
    runs_csv = os.path.join(a.eval, "runs.csv")
    try:
        rows = list(csv.DictReader(open(runs_csv)))
    except OSError as e:
        sys.exit(f"moving-hits: {runs_csv}: {e.strerror}")
    limits = robot_limits(a.ofnav, a.scenario)
    hits = [r for r in rows if r["config"] == a.config and r["outcome"] == "collision_dynamic"
            and abs(float(r["collision_speed_mps"])) > MOVING]
    print(f"{a.scenario}, {a.config}: {len(hits)} hits while moving in {runs_csv}")
    print("| run | v at contact [m/s] | braking had to start [s before] | "
          "warned [s before] | too late to stop | obstacle's turn in its last 3 s |")
    print("|---:|---:|---:|---:|---|---:|")
    late = 0
    with tempfile.TemporaryDirectory() as tmp:
        for r in hits:
            path = os.path.join(tmp, "trace.json")
            subprocess.run([a.ofnav, "run", "--scenario", a.scenario, "--seed", r["run_seed"],
                            "--config", a.config, "--trace", path], capture_output=True)
            x = analyse(json.load(open(path)), limits)
            too_late = x["last_brake_s"] is None or x["warned_s"] < x["last_brake_s"] - 1e-9
            late += too_late
            lb = "never" if x["last_brake_s"] is None else f"{x['last_brake_s']:.2f}"
            print(f"| {r['run']} | {x['v_contact']:.2f} | {lb} | {x['warned_s']:.2f} | "
                  f"{'yes' if too_late else 'no'} | {x['turn_3s_deg']:.0f}° |")
    print(f"\nwarned too late to stop: {late} of {len(hits)}")


if __name__ == "__main__":
    main()
