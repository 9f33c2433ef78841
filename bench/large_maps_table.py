#!/usr/bin/python3
"""The large-map tables of docs/experiments/benchmarks.md from one run of bench_large_maps.cpp.

    build/ofnav_bench --benchmark_filter='(1M|4M|1\\.7M|1\\.5M)(/iterations:1)?$' \\
        --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \\
        --benchmark_out=large.json --benchmark_out_format=json
    bench/large_maps_table.py large.json

Prints, from the medians of the repetitions: the one-off set-up per map, the time and
expansions per query of every planner per map, jps's speed-up over astar and BGL's A*, and
what the ALT landmarks change for improved-astar.
"""
import json
import sys

MAPS = ["random-1M", "maze-4M", "warehouse-1.7M", "rooms-4M", "office-x10-1.5M"]
ALT = "improved-astar-landmarks8"  # improved-astar with planner.sdm.landmarks: 8
PLANNERS = ["jps", "astar", "improved-astar", ALT, "theta-star", "rrt-star", "bgl-astar",
            "bgl-dijkstra"]


def medians(path):
    out = {}
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"].replace("/iterations:1", "")
        out[name] = b
    return out


def ms(seconds):
    if seconds >= 1.0:
        return f"{seconds:.2f} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.1f} ms"
    return f"{seconds * 1e3:.3f} ms"


def count(x):
    return f"{x / 1e6:.2f} M" if x >= 1e6 else f"{x / 1e3:.1f} k" if x >= 1e4 else f"{x:.0f}"


def main():
    m = medians(sys.argv[1])
    print("| map | cells | PlanningMap | astar planner | improved-astar planner (SDM) "
          "| 8 landmarks |")
    print("|---|---:|---:|---:|---:|---:|")
    for mp in MAPS:
        pm = m[f"setup/planning-map/{mp}"]
        a = m[f"setup/astar/{mp}"]
        i = m[f"setup/improved-astar/{mp}"]
        lm = m[f"setup/landmarks8/{mp}"]
        print(f"| `{mp}` | {count(pm['cells'])} | {pm['real_time']:.1f} ms | {a['real_time']:.2f} ms "
              f"| {i['real_time']:.2f} ms | {ms(lm['real_time'] / 1e3)} |")
    print()
    print("Time per query (expansions per query; solved of 8 when not all):")
    print()
    print("| planner | " + " | ".join(f"`{mp}`" for mp in MAPS) + " |")
    print("|---|" + "---:|" * len(MAPS))
    for p in PLANNERS:
        cells = []
        for mp in MAPS:
            b = m.get(f"query/{p}/{mp}")
            if b is None:
                cells.append("–")
                continue
            text = f"{ms(b['t/query'])} ({count(b['exp/query'])})"
            if "solved" in b and b["solved"] < 8:
                text += f", {b['solved']:.0f}/8 solved"
            cells.append(text)
        print(f"| `{p}` | " + " | ".join(cells) + " |")
    print()
    print("| map | astar / jps | BGL A* / jps | BGL A* / astar | Dijkstra / astar |")
    print("|---|---:|---:|---:|---:|")
    for mp in MAPS:
        t = {p: m[f"query/{p}/{mp}"]["t/query"] for p in ["jps", "astar", "bgl-astar", "bgl-dijkstra"]}
        print(f"| `{mp}` | {t['astar'] / t['jps']:.1f}× | {t['bgl-astar'] / t['jps']:.1f}× "
              f"| {t['bgl-astar'] / t['astar']:.1f}× | {t['bgl-dijkstra'] / t['astar']:.1f}× |")
    print()
    print("improved-astar with 8 landmarks against without:")
    print()
    print("| map | time without / with | expansions without / with | path length with |")
    print("|---|---:|---:|---:|")
    for mp in MAPS:
        a, b = m[f"query/improved-astar/{mp}"], m[f"query/{ALT}/{mp}"]
        print(f"| `{mp}` | {a['t/query'] / b['t/query']:.2f}× | {a['exp/query'] / b['exp/query']:.2f}× "
              f"| {100 * (b['len_m/query'] / a['len_m/query'] - 1):+.2f} % |")


if __name__ == "__main__":
    main()
