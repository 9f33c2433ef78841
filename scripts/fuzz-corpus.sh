#!/bin/bash
# Rebuilds the fuzzers' seed corpora (fuzz/corpus/<target>/) and dictionaries (fuzz/dict/):
# raw seeds from the shipped maps, scenarios, models and configs and from the test fixtures'
# kinds of input, minimised with libFuzzer's -merge=1 (only inputs that add coverage stay).
# usage: scripts/fuzz-corpus.sh   (after scripts/fuzz.sh has built build-fuzz/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build-fuzz/fuzz
[ -x "$bin/fuzz_scenario" ] || { echo "fuzz-corpus: build the fuzzers first (scripts/fuzz.sh 0)" >&2; exit 2; }
raw=$(mktemp -d)
trap 'rm -rf "$raw"' EXIT
mkdir -p "$raw"/{ros_map_yaml,ros_map_pgm,ros_map_png,moving_ai_map,moving_ai_scen,scenario,recorded_trajectories,model_file,training_config,shard_records}

# ROS map YAML: the shipped ones, pointed at the images the harness writes beside them.
for f in maps/*.yaml; do
  n=$(basename "$f" .yaml)
  sed 's/^image: .*/image: map.pgm/' "$f" > "$raw/ros_map_yaml/$n-pgm.yaml"
  sed 's/^image: .*/image: map.png/' "$f" > "$raw/ros_map_yaml/$n-png.yaml"
done
for mode in trinary scale raw; do
  printf 'image: map.pgm\nmode: %s\nresolution: 0.1\norigin: [-1.5, 2.0, 0.3]\nnegate: 1\noccupied_thresh: 0.6\nfree_thresh: 0.2\n' "$mode" \
    > "$raw/ros_map_yaml/mode-$mode.yaml"
done
# PGM: the shipped images, and small ones of every kind the reader takes (P2, P5, 16 bit, comments).
cp maps/*.pgm "$raw/ros_map_pgm/"
printf 'P2\n# a comment\n3 2\n255\n0 128 255\n254 205 0\n' > "$raw/ros_map_pgm/p2.pgm"
printf 'P5\n3 2\n255\n\x00\x80\xff\xfe\xcd\x00' > "$raw/ros_map_pgm/p5.pgm"
printf 'P5 2 1 65535\n\x00\x00\xff\xff' > "$raw/ros_map_pgm/p5-16bit.pgm"
# PNG: grey, grey + alpha, RGB, RGBA, palette and 16-bit grey, 4 x 3, written with zlib.
/usr/bin/python3 - "$raw/ros_map_png" <<'PY'
import struct, sys, zlib
def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
def png(name, colour, depth, channels, extra=b""):
    w, h = 4, 3
    px = bytes(range(0, 256, 256 // (w * channels * depth // 8) or 1))[: w * channels * depth // 8]
    raw = b"".join(b"\0" + px for _ in range(h))
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0))
            + extra + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
    open(f"{sys.argv[1]}/{name}.png", "wb").write(data)
png("grey", 0, 8, 1); png("grey-alpha", 4, 8, 2); png("rgb", 2, 8, 3); png("rgba", 6, 8, 4)
png("grey16", 0, 16, 1)
png("palette", 3, 8, 1, chunk(b"PLTE", bytes(range(48))[:3 * 16]) + chunk(b"tRNS", b"\xff\x80"))
PY
# Moving AI maps and scenarios, as in tests/io/test_moving_ai.cpp.
printf 'type octile\nheight 3\nwidth 4\nmap\n.@GT\nS.W.\nW..@\n' > "$raw/moving_ai_map/small.map"
printf 'type octile\r\nheight 2\r\nwidth 2\r\nmap\r\n..\r\n.@\r\n' > "$raw/moving_ai_map/crlf.map"
printf 'version 1\n0\tmaps/m.map\t4\t3\t0\t0\t3\t2\t4.24264069\n\n1\tmaps/m.map\t4\t3\t1\t2\t2\t0\t2.41421356\n' \
  > "$raw/moving_ai_scen/tabs.scen"
printf 'version 1.0\n0 maps/m.map  4 3 0 0 3 2 4.24264069\n   \n1 maps/m.map 4 3 1 2 2 0 2.41421356' \
  > "$raw/moving_ai_scen/spaces.scen"
# Scenarios: every shipped one, and some that use the files the harness writes beside them.
for f in scenarios/*.yaml scenarios/train/*.yaml scenarios/barn/world_00.yaml; do
  cp "$f" "$raw/scenario/$(echo "$f" | tr / _)"
done
printf 'base: base.yaml\nname: layered\nrobot: {radius_m: 0.2}\n' > "$raw/scenario/base.yaml"
printf 'name: rosmap\nmap: {file: map.yaml}\nstart_goal: {mode: fixed, start: [1, 1, 0], goal: [8, 6]}\n' \
  > "$raw/scenario/map-file.yaml"
printf 'base: base.yaml\nname: rec\nobstacles:\n  - model: recorded\n    recorded: {file: tracks.txt, seconds_per_frame_id: 0.1, offset: [1, 0], scale: 1.0, rotation_deg: 10}\n' \
  > "$raw/scenario/recorded.yaml"
printf 'base: base.yaml\nname: wp\nobstacles:\n  - model: waypoints\n    count: 2\n    speed_mps: [0.3, 0.6]\n    radius_m: 0.2\n' \
  > "$raw/scenario/waypoints.yaml"
# Recorded trajectories, as in tests/io/test_recorded_trajectories.cpp.
printf '780\t1\t8.46\t3.59\n790 1 9.57 3.79\n\n800\t2\t1.0\t2.0\n' > "$raw/recorded_trajectories/eth.txt"
printf '0 1 -1e308 5\n10 1 1e308 5\n' > "$raw/recorded_trajectories/extremes.txt"
# Models and training configurations.
cp models/neural_ofmpc.ofnn "$raw/model_file/paper.ofnn"
cp models/escape_teacher/neural_ofmpc.ofnn "$raw/model_file/escape_teacher.ofnn"
for f in configs/*.yaml; do
  /usr/bin/python3 - "$f" "$raw/training_config/$(basename "$f")" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
# The harness writes one training scenario, s.yaml, beside the config.
text = re.sub(r"scenarios:[^\n]*\n(\s+- [^\n]*\n)+", "scenarios:\n  - s.yaml\n", text)
text = re.sub(r"^base: .*$", "base: base.yaml", text, flags=re.M)
open(sys.argv[2], "w").write(text)
PY
done
# Shard records: small shards of `ofnav eval --shard` (build/ofnav), records.json, a NUL,
# step_times.bin, as the harness splits them.
if [ -x build/ofnav ]; then
  for spec in "s2 0/3 improved-astar+rpp,astar+ofmpc" "s3 1/4 improved-astar+ofnav-mpc" \
              "small_traffic 0/1 improved-astar+dwa"; do
    read -r s shard configs <<< "$spec"
    d="$raw/shard-$s"
    build/ofnav eval --scenario "scenarios/$s.yaml" --runs 3 --configs "$configs" --shard "$shard" \
      --out "$d" --quiet 2> /dev/null
    { cat "$d/records.json"; printf '\0'; cat "$d/step_times.bin"; } > "$raw/shard_records/$s"
    rm -rf "$d"
  done
fi

# Dictionaries: the formats' keywords; for the YAML formats every key of the shipped files and
# of the parameter tables in the docs (the last part of each `a.b.c` name), and their enums.
/usr/bin/python3 - <<'PY'
import glob, re
def write(name, words):
    words = sorted(set(w for w in words if w))
    with open(f"fuzz/dict/{name}.dict", "w") as f:
        f.write(f"# {name}: keywords for libFuzzer's -dict (scripts/fuzz-corpus.sh writes this file)\n")
        for w in words:
            # libFuzzer's escapes: \\, \" and \xNN only.
            b = w.encode("latin-1")
            f.write('"' + "".join(chr(c) if 32 <= c < 127 and c not in (34, 92) else f"\\x{c:02x}"
                                  for c in b) + '"\n')
def yaml_keys(files):
    keys = set()
    for f in files:
        keys |= set(re.findall(r"([A-Za-z_][A-Za-z0-9_]*):", open(f, errors="replace").read()))
    return keys
def doc_words(doc):
    words = set()
    for line in open(doc):
        m = re.match(r"\| `([^`]+)` \|[^|]*\|[^|]*\| ([^|]*) \|", line)
        if not m:
            continue
        words.add(m.group(1).split(".")[-1].replace("[i]", "") + ":")
        choices = m.group(2)
        if "," in choices and not re.search(r"[\[\]]", choices):
            words |= {c.strip() for c in choices.split(",")}
    return words
yaml_common = {": ", "- ", "{", "}", "[", "]", ", ", "~", "null", "true", "false", ".inf", "-.inf",
               ".nan", "&a", "*a", "<<: ", "!!str", "---", "...", "|", ">", "#", "'", "\""}
write("scenario", yaml_common | {k + ":" for k in yaml_keys(glob.glob("scenarios/**/*.yaml", recursive=True))}
      | doc_words("docs/scenarios.md") | {"base.yaml", "map.yaml", "tracks.txt", "/dev/zero", "1e9"})
write("training_config", yaml_common | {k + ":" for k in yaml_keys(glob.glob("configs/*.yaml"))}
      | doc_words("docs/file_formats.md") | {"s.yaml", "base.yaml", "/dev/zero", "1e9"})
write("ros_map_yaml", yaml_common | {"image:", "resolution:", "origin:", "negate:", "occupied_thresh:",
      "free_thresh:", "mode:", "trinary", "scale", "raw", "map.pgm", "map.png", "/dev/zero", "1e9"})
write("ros_map_pgm", {"P2", "P5", "255", "65535", "0", "# ", "\n", " ", "100000"})
write("ros_map_png", {"\x89PNG\r\n\x1a\n", "IHDR", "IDAT", "IEND", "PLTE", "tRNS", "gAMA",
      "\x00\x01\x86\xa0", "\xff\xff\xff\xff", "\x08", "\x10"})
write("moving_ai_map", {"type", "octile", "height", "width", "map", "\n", "\r\n", ".", "@", "T",
      "G", "S", "W", "O", "2000000000"})
write("moving_ai_scen", {"version", "1", "1.0", "\t", ".map", "\n", "2000000000", "nan", "inf", "-1"})
write("recorded_trajectories", {"\t", " ", "\n", "nan", "inf", "-", "e+308", "e-320", "0x1p3", "."})
write("shard_records", {"\"format\"", "ofnav-shard-records", "\"records\"", "\"inf\"", "\"nan\"",
      "\"-inf\"", "\"step_times\"", "\"outcome\"", "collision_dynamic", "timeout", "success",
      "\"controller_counters\"", "\x00OFNAVST1", "OFNAVST1", "\xff\xff\xff\xff\xff\xff\xff\xff\xff\x01",
      "18446744073709551615", "1e308", "-1", "null", "[]", "{}"})
write("model_file", {"OFNAVMLP", "\x02\x00\x00\x00", "\x03\x00\x00\x00",
      "\x04\x00\x00\x00", "\x0f\x00\x00\x00", "\x40\x00\x00\x00", "\xff\xff\xff\xff"})
PY

for t in "$raw"/*; do
  name=$(basename "$t")
  rm -rf "fuzz/corpus/$name"
  mkdir -p "fuzz/corpus/$name"
  "$bin/fuzz_$name" -merge=1 -rss_limit_mb=2048 -timeout=10 "fuzz/corpus/$name" "$t" 2>/dev/null
  echo "fuzz-corpus: $name: $(ls "$t" | wc -l) seeds -> $(ls "fuzz/corpus/$name" | wc -l) kept"
done
