// Scenario YAML loader: every error the loader reports (unknown keys in each section, wrong
// types, out-of-range values, structural rules such as "exactly one of map.file and
// map.generator", model-specific keys on the wrong model, missing or malformed map and recorded
// files, invalid YAML), each asserting io::FormatError and that its message names the file, the
// field path or line, the offending value and the allowed range; and the positive side: the
// shipped scenarios load and instantiate, every key lands in the spec with its exact value
// (degrees converted to radians), relative file names resolve against the scenario's folder,
// and recorded groups replay their tracks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "io_test_util.hpp"
#include "ofnav/io/format_error.hpp"
#include "ofnav/io/scenario_loader.hpp"
#include "ofnav/scenario/scenario.hpp"

namespace ofnav::io {
namespace {

namespace fs = std::filesystem;
using test::formatErrorOf;
using test::TempDir;
using test::writeFile;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// Two lines; every case below that starts with kHead has its own lines from line 3 on.
const std::string kHead =
    "name: t\n"
    "map: {generator: {kind: random, width_m: 10, height_m: 10, seed: 1, density: 0.05}}\n";

// A two-track ETH/UCY file (rows `frame_id track_id x y`); the blank line is skipped.
const std::string kTwoTracks =
    "0 1 1.0 1.0\n"
    "10 1 2.0 1.0\n"
    "20 1 3.0 1.0\n"
    "\n"
    "0 2 8.0 2.0\n"
    "10 2 8.0 3.0\n";

// --- Every error case: FormatError naming the file, the field or line, the value, the range --

struct BadSpecCase {
  const char* name;
  std::string yaml;
  std::vector<std::string> expected;  ///< substrings of what()
};

class ScenarioLoaderBadSpec : public ::testing::TestWithParam<BadSpecCase> {};

TEST_P(ScenarioLoaderBadSpec, ThrowsFormatErrorNamingFileFieldAndValue) {
  TempDir dir;
  const fs::path file = writeFile(dir / "scenario.yaml", GetParam().yaml);
  const std::string msg = formatErrorOf([&] { parseScenarioSpec(file); });
  // what() = "<file>: <location>: <message>".
  EXPECT_THAT(msg, StartsWith(file.string() + ": "));
  for (const auto& s : GetParam().expected) EXPECT_THAT(msg, HasSubstr(s));
  // loadScenario parses first, so it reports the same error.
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }), msg);
}

// clang-format off
INSTANTIATE_TEST_SUITE_P(
    ScenarioLoader, ScenarioLoaderBadSpec,
    ::testing::Values(
        // --- Unknown keys: the key, where it is, the known keys and the line.
        BadSpecCase{"UnknownTopLevelKey", kHead + "colour: red\n",
                    {"line 3: unknown key 'colour' at the top level (known: name, description, "
                     "dt, max_steps, goal_tolerance_m, map, robot, start_goal, obstacles, "
                     "perception, planner, controller, recovery)"}},
        BadSpecCase{"UnknownMapKey",
                    "name: t\nmap:\n  generator: {kind: random, width_m: 10, height_m: 10}\n"
                    "  colour: red\n",
                    {"line 4: unknown key 'colour' in 'map' (known: file, generator, unknown)"}},
        BadSpecCase{"UnknownGeneratorKey",
                    "name: t\nmap:\n  generator:\n    kind: random\n    sede: 1\n",
                    {"line 5: unknown key 'sede' in 'map.generator' (known: kind, width_m, "
                     "height_m, resolution, seed, border_walls, density, obstacle_min_m, "
                     "obstacle_max_m, room_min_m, door_width_m, corridor_width_m, "
                     "wall_thickness_m, block_m, fill_fraction, smoothing_iterations, cell_m, "
                     "field_cells, path_radius_m, max_attempts)"}},
        BadSpecCase{"UnknownRobotKey", kHead + "robot:\n  radius_m: 0.1\n  vmax: 1\n",
                    {"line 5: unknown key 'vmax' in 'robot' (known: radius_m, v_min, v_max, "
                     "omega_max, a_max, alpha_max)"}},
        BadSpecCase{"UnknownStartGoalKey",
                    kHead + "start_goal:\n  mode: sampled\n  min_dist: 3\n",
                    {"line 5: unknown key 'min_dist' in 'start_goal' (known: mode, "
                     "min_clearance_m, min_distance_m, max_attempts, goal, start)"}},
        BadSpecCase{"UnknownObstacleKey",
                    kHead + "obstacles:\n  - model: linear\n  - model: linear\n    colour: red\n",
                    {"line 6: unknown key 'colour' in 'obstacles[1]' (known: name, model, count, "
                     "speed_mps, radius_m, spawn, heading, crossing_spread_deg, reaction, "
                     "random_walk, waypoints, recorded)"}},
        BadSpecCase{"UnknownSpawnKey",
                    kHead + "obstacles:\n  - model: linear\n    spawn:\n      keepout_m: 1\n",
                    {"line 6: unknown key 'keepout_m' in 'obstacles[0].spawn' (known: region, "
                     "near_route_m, keep_out_m, separation_m)"}},
        BadSpecCase{"UnknownRandomWalkKey",
                    kHead + "obstacles:\n  - model: random_walk\n    random_walk:\n"
                            "      turn_std: 1\n",
                    {"line 6: unknown key 'turn_std' in 'obstacles[0].random_walk' (known: "
                     "turn_rate_std, turn_reversion, speed_std, speed_reversion)"}},
        BadSpecCase{"UnknownRecordedKey",
                    kHead + "obstacles:\n  - model: recorded\n    recorded:\n"
                            "      file: t.txt\n      fps: 2.5\n",
                    {"line 7: unknown key 'fps' in 'obstacles[0].recorded' (known: file, "
                     "seconds_per_frame_id, offset, rotation_deg, scale, start_time_s, "
                     "max_gap_s)"}},
        BadSpecCase{"UnknownPerceptionKey", kHead + "perception:\n  position_std: 0.1\n",
                    {"line 4: unknown key 'position_std' in 'perception' (known: position_std_m, "
                     "velocity_std_mps)"}},
        BadSpecCase{"UnknownPlannerKey", kHead + "planner:\n  conectivity: 8\n",
                    {"line 4: unknown key 'conectivity' in 'planner' (known: connectivity, "
                     "dense_spacing_m, sdm, key_turning_nodes, rrt_star, max_time_s, "
                     "max_expansions)"}},
        BadSpecCase{"UnknownPlannerSdmKey", kHead + "planner:\n  sdm:\n    wieght: 1\n",
                    {"line 5: unknown key 'wieght' in 'planner.sdm' (known: safety_distance_m, "
                     "weight, mode, heuristic_weight, landmarks)"}},
        BadSpecCase{"UnknownKeyTurningNodesKey",
                    kHead + "planner:\n  key_turning_nodes:\n    margin: 0.1\n",
                    {"line 5: unknown key 'margin' in 'planner.key_turning_nodes' (known: "
                     "margin_m, sample_step_m)"}},
        BadSpecCase{"UnknownRrtStarKey", kHead + "planner:\n  rrt_star:\n    iters: 10\n",
                    {"line 5: unknown key 'iters' in 'planner.rrt_star' (known: range_m, "
                     "goal_bias, rewire_factor, iterations, max_time_s, simplify)"}},
        BadSpecCase{"RrtStarGoalBiasOutOfRange",
                    kHead + "planner:\n  rrt_star:\n    goal_bias: 2\n",
                    {"field 'planner.rrt_star.goal_bias' (line 5): '2' is outside the allowed "
                     "range [0, 1]"}},
        BadSpecCase{"UnknownControllerKey", kHead + "controller:\n  mpc: {}\n",
                    {"line 4: unknown key 'mpc' in 'controller' (known: ofmpc, neural-ofmpc, dwa, "
                     "rpp, mppi, ofnav-mpc, oracle)"}},
        BadSpecCase{"UnknownNeuralOfmpcKey",
                    kHead + "controller:\n  neural-ofmpc:\n    shield_steps: 3\n",
                    {"line 5: unknown key 'shield_steps' in 'controller.neural-ofmpc' (known: "
                     "shield_enabled, shield, features)"}},
        BadSpecCase{"UnknownShieldKey",
                    kHead + "controller:\n  neural-ofmpc:\n    shield: {steps: 3}\n",
                    {"line 5: unknown key 'steps' in 'controller.neural-ofmpc.shield' (known: "
                     "horizon_steps, static_margin_m, check_braking, allow_evasion, "
                     "dwell_steps)"}},
        BadSpecCase{"ShieldHorizonOutOfRange",
                    kHead + "controller:\n  neural-ofmpc:\n    shield:\n      horizon_steps: 0\n",
                    {"field 'controller.neural-ofmpc.shield.horizon_steps' (line 6): '0' is "
                     "outside the allowed range [1, 100]"}},
        BadSpecCase{"NeuralShieldNotOnOff",
                    kHead + "controller:\n  neural-ofmpc:\n    shield_enabled: 1\n",
                    {"field 'controller.neural-ofmpc.shield_enabled' (line 5): expected one "
                     "of on, off, got '1'"}},
        BadSpecCase{"NeuralBaseRetired",
                    kHead + "controller:\n  neural-ofmpc:\n    base: ofmpc\n",
                    {"line 5: unknown key 'base' in 'controller.neural-ofmpc' (known: "
                     "shield_enabled, shield, features)"}},
        BadSpecCase{"DwaSamplesOutOfRange", kHead + "controller:\n  dwa:\n    v_samples: 0\n",
                    {"field 'controller.dwa.v_samples' (line 5): '0' is outside the allowed "
                     "range [1, 1000]"}},
        BadSpecCase{"DwaRolloutLongerThanHorizon",
                    kHead + "controller:\n  dwa:\n    horizon_s: 1\n    rollout_dt: 2\n",
                    {"field 'controller.dwa' (line 5)",
                     "dwa.rollout_dt = 2 is outside the allowed range [0.001, 1]"}},
        BadSpecCase{"RppUnknownKey", kHead + "controller:\n  rpp:\n    lookahead: 1\n",
                    {"line 5: unknown key 'lookahead' in 'controller.rpp' (known: "
                     "desired_linear_vel, lookahead_dist,"}},
        BadSpecCase{"MppiCriticWeightNegative",
                    kHead + "controller:\n  mppi:\n    obstacles: {critical_weight: -1}\n",
                    {"field 'controller.mppi.obstacles.critical_weight' (line 5): '-1' is "
                     "outside the allowed range [0, 1e+09]"}},
        BadSpecCase{"DuplicateControllerKey",
                    kHead + "controller:\n  dwa:\n    w_path: 1\n    w_path: 2\n",
                    {"line 6: key 'w_path' appears twice in 'controller.dwa'"}},
        BadSpecCase{"UnknownOfmpcKey", kHead + "controller:\n  ofmpc:\n    lookahead: 1\n",
                    {"line 5: unknown key 'lookahead' in 'controller.ofmpc' (known: lookahead_m, "
                     "turn_in_place_rad, heading_gain, goal_decel, goal_tolerance_m, "
                     "short_horizon_steps, long_horizon_steps, reaction_time_s, emergency_decel, "
                     "safe_margin_m, guard_zone_m, alpha_at_risk_edge, tca_horizon_s, "
                     "alpha_min_tca, static_stop_margin_m, braking_check)"}},

        // --- Wrong types.
        BadSpecCase{"TextForNumber", kHead + "dt: fast\n",
                    {"field 'dt' (line 3): expected a number, got 'fast'"}},
        BadSpecCase{"TextForNumberInGroup",
                    kHead + "obstacles:\n  - model: linear\n    radius_m: big\n",
                    {"field 'obstacles[0].radius_m' (line 5): expected a number, got 'big'"}},
        BadSpecCase{"ListForNumber", kHead + "robot:\n  v_max: [1, 2]\n",
                    {"field 'robot.v_max' (line 4): expected a number, got [1, 2]"}},
        BadSpecCase{"NonFiniteNumber", kHead + "goal_tolerance_m: .nan\n",
                    {"field 'goal_tolerance_m' (line 3): expected a finite number, got '.nan'"}},
        BadSpecCase{"InfiniteNumber", kHead + "robot:\n  a_max: .inf\n",
                    {"field 'robot.a_max' (line 4): expected a finite number, got '.inf'"}},
        BadSpecCase{"FractionForInteger", kHead + "max_steps: 1.5\n",
                    {"field 'max_steps' (line 3): expected an integer, got '1.5'"}},
        BadSpecCase{"NegativeSeed", "name: t\nmap: {generator: {kind: random, seed: -1}}\n",
                    {"field 'map.generator.seed' (line 2): expected an unsigned 64-bit integer, "
                     "got '-1'"}},
        BadSpecCase{"ListForText", "name: [a, b]\n" + kHead.substr(kHead.find('\n') + 1),
                    {"field 'name' (line 1): expected text, got [a, b]"}},
        BadSpecCase{"MapWhereObstacleListExpected",
                    kHead + "obstacles:\n  model: linear\n",
                    {"field 'obstacles' (line 4): expected a list of obstacle groups, got "
                     "{model: linear}"}},
        BadSpecCase{"ScalarWhereGroupExpected", kHead + "obstacles: [5]\n",
                    {"field 'obstacles[0]' (line 3): expected a map describing a group, got "
                     "'5'"}},
        BadSpecCase{"ScalarWhereSectionExpected", kHead + "robot: fast\n",
                    {"field 'robot' (line 3): expected a map of keys, got 'fast'"}},
        BadSpecCase{"ListWhereGeneratorExpected", "name: t\nmap:\n  generator: [random]\n",
                    {"field 'map.generator' (line 3): expected a map of keys, got [random]"}},
        BadSpecCase{"MapWhereWaypointListExpected",
                    kHead + "obstacles:\n  - model: waypoints\n"
                            "    waypoints: {from: [0, 0], to: [1, 1]}\n",
                    {"field 'obstacles[0].waypoints' (line 5): expected a list of points [[x, y], "
                     "...], got {from: [0, 0], to: [1, 1]}"}},
        BadSpecCase{"PointWithOneNumber",
                    kHead + "start_goal:\n  mode: fixed\n  start: [1, 1]\n  goal: [5]\n",
                    {"field 'start_goal.goal' (line 6): expected [x, y], got [5]"}},
        BadSpecCase{"StartWithFourNumbers",
                    kHead + "start_goal:\n  mode: fixed\n  start: [1, 1, 0, 0]\n  goal: [5, 5]\n",
                    {"field 'start_goal.start' (line 5): expected [x, y]", "got [1, 1, 0, 0]"}},
        BadSpecCase{"PointWithText",
                    kHead + "start_goal:\n  mode: fixed\n  start: [1, 1]\n  goal: [5, north]\n",
                    {"field 'start_goal.goal[1]' (line 6): expected a number, got 'north'"}},
        BadSpecCase{"WaypointWithThreeNumbers",
                    kHead + "obstacles:\n  - model: waypoints\n"
                            "    waypoints: [[0, 0], [1, 1, 1]]\n",
                    {"field 'obstacles[0].waypoints[1]' (line 5): expected [x, y], got "
                     "[1, 1, 1]"}},
        BadSpecCase{"RegionWithThreeNumbers",
                    kHead + "obstacles:\n  - model: linear\n    spawn:\n"
                            "      region: [0, 0, 1]\n",
                    {"field 'obstacles[0].spawn.region' (line 6): expected [x_min, y_min, x_max, "
                     "y_max], got [0, 0, 1]"}},
        BadSpecCase{"RegionXInverted",
                    kHead + "obstacles:\n  - model: linear\n    spawn:\n"
                            "      region: [5, 0, 1, 5]\n",
                    {"field 'obstacles[0].spawn.region' (line 6): x_max < x_min or y_max < "
                     "y_min in [5, 0, 1, 5]"}},
        BadSpecCase{"RegionYInverted",
                    kHead + "obstacles:\n  - model: random_walk\n    spawn:\n"
                            "      region: [0, 5, 5, 1]\n",
                    {"field 'obstacles[0].spawn.region' (line 6): x_max < x_min or y_max < "
                     "y_min in [0, 5, 5, 1]"}},
        BadSpecCase{"SpeedRangeOfThree",
                    kHead + "obstacles:\n  - model: linear\n    speed_mps: [0.1, 0.2, 0.3]\n",
                    {"field 'obstacles[0].speed_mps' (line 5): expected a number or a range "
                     "[lo, hi], got [0.1, 0.2, 0.3]"}},
        BadSpecCase{"UnknownMapUnknownChoice",
                    "name: t\nmap:\n  unknown: maybe\n  generator: {kind: random}\n",
                    {"field 'map.unknown' (line 3): expected one of occupied, free, got "
                     "'maybe'"}},
        BadSpecCase{"UnknownGeneratorKind", "name: t\nmap: {generator: {kind: cave}}\n",
                    {"field 'map.generator.kind' (line 2): expected one of random, rooms, maze, "
                     "corridors, barn, got 'cave'"}},
        BadSpecCase{"UnknownStartGoalMode", kHead + "start_goal:\n  mode: random\n",
                    {"field 'start_goal.mode' (line 4): expected one of sampled, fixed, got "
                     "'random'"}},
        BadSpecCase{"UnknownHeading",
                    kHead + "obstacles:\n  - model: linear\n    heading: sideways\n",
                    {"field 'obstacles[0].heading' (line 5): expected one of uniform, crossing, "
                     "got 'sideways'"}},
        BadSpecCase{"UnknownReaction",
                    kHead + "obstacles:\n  - model: random_walk\n    reaction: dodge\n",
                    {"field 'obstacles[0].reaction' (line 5): expected one of none, reflect, "
                     "yield, got 'dodge'"}},
        BadSpecCase{"UnknownSdmMode", kHead + "planner:\n  sdm:\n    mode: greedy\n",
                    {"field 'planner.sdm.mode' (line 5): expected one of accumulated, priority, "
                     "got 'greedy'"}},

        // --- Out-of-range values: the field, the value and the allowed range.
        // yaml-cpp would keep the first of two equal keys silently.
        BadSpecCase{"DuplicateTopLevelKey", kHead + "dt: 0.1\ndt: 0\n",
                    {"line 4: key 'dt' appears twice at the top level"}},
        BadSpecCase{"DuplicateKeyInGroup",
                    kHead + "obstacles:\n  - model: linear\n    count: 2\n    count: 3\n",
                    {"line 6: key 'count' appears twice in 'obstacles[0]'"}},
        BadSpecCase{"PlanTimeBelowMinimum", kHead + "planner:\n  max_time_s: 0\n",
                    {"field 'planner.max_time_s' (line 4): '0' is outside the allowed range"}},
        BadSpecCase{"DtZero", kHead + "dt: 0\n",
                    {"field 'dt' (line 3): '0' is outside the allowed range [0.0001, 10]"}},
        BadSpecCase{"MaxStepsZero", kHead + "max_steps: 0\n",
                    {"field 'max_steps' (line 3): '0' is outside the allowed range [1, 1e+06]"}},
        // A check across two keys of ofnav-mpc's block, at load time rather than at the first
        // episode.
        // Found by the training_config fuzzer: a base the file system cannot resolve was a
        // std::filesystem::filesystem_error, not a FormatError naming the field.
        BadSpecCase{"BaseNameTooLongForTheFileSystem",
                    "base: " + std::string(5000, 'x') + "\n",
                    {"field 'base' (line 1): cannot resolve '", "': File name too long"}},
        BadSpecCase{"OfnavMpcHoldLongerThanItsHorizon",
                    kHead + "controller:\n  ofnav-mpc:\n    hold_s: 5\n",
                    {"evasion.hold_s = 5.000000 is longer than horizon_s = 4.000000"}},
        BadSpecCase{"RobotVMaxNegative", kHead + "robot:\n  v_max: -1\n",
                    {"field 'robot.v_max' (line 4): '-1' is outside the allowed range [0.001, "
                     "100]"}},
        BadSpecCase{"RobotVMinPositive", kHead + "robot:\n  v_min: 0.2\n",
                    {"field 'robot.v_min' (line 4): '0.2' is outside the allowed range [-100, "
                     "0]"}},
        BadSpecCase{"RobotReversesFasterThanItDrives", kHead + "robot:\n  v_min: -2\n",
                    {"robot.v_min", "-2"}},
        BadSpecCase{"RobotRadiusZero", kHead + "robot:\n  radius_m: 0\n",
                    {"field 'robot.radius_m' (line 4): '0' is outside the allowed range [0.001, "
                     "100]"}},
        BadSpecCase{"ObstacleRadiusZero",
                    kHead + "obstacles:\n  - model: linear\n    radius_m: 0\n",
                    {"field 'obstacles[0].radius_m' (line 5): '0' is outside the allowed range "
                     "[0.01, 10]"}},
        BadSpecCase{"LinearCountZero", kHead + "obstacles:\n  - model: linear\n    count: 0\n",
                    {"field 'obstacles[0].count' (line 5): '0' is outside the allowed range [1, "
                     "10000]"}},
        BadSpecCase{"RecordedCountNegative",
                    kHead + "obstacles:\n  - model: recorded\n    count: -1\n"
                            "    recorded: {file: t.txt}\n",
                    {"field 'obstacles[0].count' (line 5): '-1' is outside the allowed range "
                     "[0, 10000]"}},
        BadSpecCase{"SpeedRangeLoAboveHi",
                    kHead + "obstacles:\n  - model: linear\n  - model: random_walk\n"
                            "    speed_mps: [0.5, 0.2]\n",
                    {"field 'obstacles[1].speed_mps' (line 6): range [0.5, 0.2] has lo > hi"}},
        BadSpecCase{"SpeedTooFast",
                    kHead + "obstacles:\n  - model: linear\n  - model: linear\n"
                            "    speed_mps: 25\n",
                    {"field 'obstacles[1].speed_mps' (line 6): '25' is outside the allowed "
                     "range [0, 20]"}},
        BadSpecCase{"SpeedRangeNegativeLo",
                    kHead + "obstacles:\n  - model: linear\n    speed_mps: [-0.1, 0.2]\n",
                    {"field 'obstacles[0].speed_mps' (line 5): [-0.1, 0.2] is outside the "
                     "allowed range [0, 20]"}},
        BadSpecCase{"WaypointSpeedZero",
                    kHead + "obstacles:\n  - model: waypoints\n    speed_mps: 0\n"
                            "    waypoints: [[0, 0], [1, 1]]\n",
                    {"field 'obstacles[0].speed_mps' (line 5): '0' is outside the allowed range "
                     "[0.001, 20]"}},
        BadSpecCase{"DensityTooHigh", "name: t\nmap: {generator: {kind: random, density: 0.95}}\n",
                    {"field 'map.generator.density' (line 2): '0.95' is outside the allowed "
                     "range [0, 0.9]"}},
        BadSpecCase{"BorderWallsTwo", "name: t\nmap: {generator: {kind: maze, border_walls: 2}}\n",
                    {"field 'map.generator.border_walls' (line 2): '2' is outside the allowed "
                     "range [0, 1]"}},
        BadSpecCase{"GeneratorWidthBelowResolution",
                    "name: t\nmap: {generator: {kind: random, width_m: 0.5, resolution: 1}}\n",
                    {"field 'map.generator' (line 2)",
                     "width_m = 0.5 is outside the allowed range [1, 100000]"}},
        BadSpecCase{"ConnectivitySix", kHead + "planner:\n  connectivity: 6\n",
                    {"field 'planner.connectivity' (line 4): expected one of 4, 8, got '6'"}},
        BadSpecCase{"ConnectivityTen", kHead + "planner:\n  connectivity: 10\n",
                    {"field 'planner.connectivity' (line 4): expected one of 4, 8, got '10'"}},
        BadSpecCase{"CrossingSpreadTooWide",
                    kHead + "obstacles:\n  - model: linear\n    crossing_spread_deg: 200\n",
                    {"field 'obstacles[0].crossing_spread_deg' (line 5): '200' is outside the "
                     "allowed range [0, 180]"}},
        BadSpecCase{"RecordedRotationTooLarge",
                    kHead + "obstacles:\n  - model: recorded\n    recorded:\n"
                            "      file: t.txt\n      rotation_deg: 400\n",
                    {"field 'obstacles[0].recorded.rotation_deg' (line 7): '400' is outside the "
                     "allowed range [-360, 360]"}},
        BadSpecCase{"RecordedStartTimeLoAboveHi",
                    kHead + "obstacles:\n  - model: recorded\n    recorded:\n"
                            "      file: t.txt\n      start_time_s: [3, 1]\n",
                    {"field 'obstacles[0].recorded.start_time_s' (line 7): range [3, 1] has lo "
                     "> hi"}},
        BadSpecCase{"MaxAttemptsZero", kHead + "start_goal:\n  max_attempts: 0\n",
                    {"field 'start_goal.max_attempts' (line 4): '0' is outside the allowed "
                     "range [1, 1e+08]"}},
        BadSpecCase{"UnknownRecoveryKey", kHead + "recovery:\n  patience_s: 2\n",
                    {"line 4: unknown key 'patience_s' in 'recovery' (known: enabled, "
                     "blocked_after_s, stopped_speed_mps, standing_speed_mps, near_m, "
                     "mark_margin_m, max_replans)"}},
        BadSpecCase{"RecoveryEnabledNotOnOff", kHead + "recovery:\n  enabled: maybe\n",
                    {"field 'recovery.enabled' (line 4): expected one of on, off, got 'maybe'"}},
        BadSpecCase{"RecoveryNegativeMargin",
                    kHead + "recovery:\n  enabled: on\n  mark_margin_m: -0.1\n",
                    {"recovery.mark_margin_m", "-0.1"}},
        BadSpecCase{"RecoveryWithoutEnabled", kHead + "recovery:\n  near_m: 2\n",
                    {"field 'recovery' (line 4): missing 'enabled: on' or 'enabled: off'"}},
        BadSpecCase{"RecoveryStandingSpeedZero",
                    kHead + "recovery:\n  enabled: on\n  standing_speed_mps: 0\n",
                    {"recovery.standing_speed_mps", "'0'"}},
        BadSpecCase{"RecoveryStoppedSpeedAtVmax",
                    kHead + "recovery:\n  enabled: on\n  stopped_speed_mps: 1\n",
                    {"recovery.stopped_speed_mps", "must be below the robot's v_max 1"}},
        BadSpecCase{"PerceptionNegative", kHead + "perception:\n  position_std_m: -0.1\n",
                    {"field 'perception.position_std_m' (line 4): '-0.1' is outside the allowed "
                     "range [0, 100]"}},
        BadSpecCase{"RandomWalkReversionZero",
                    kHead + "obstacles:\n  - model: random_walk\n    random_walk:\n"
                            "      turn_reversion: 0\n",
                    {"field 'obstacles[0].random_walk.turn_reversion' (line 6): '0' is outside "
                     "the allowed range [0.001, 100]"}},
        // The loader checks RandomWalkParams::validate's ranges itself, so the message names
        // the key as written and its line.
        BadSpecCase{"RandomWalkTurnRateAboveModelLimit",
                    kHead + "obstacles:\n  - model: random_walk\n    random_walk:\n"
                            "      turn_rate_std: 50\n",
                    {"field 'obstacles[0].random_walk.turn_rate_std' (line 6): '50' is outside "
                     "the allowed range [0, 10]"}},
        // Random walks keep RandomWalkParams' speed limit of 10 m/s (the other models 20 m/s).
        BadSpecCase{"RandomWalkSpeedAboveModelLimit",
                    kHead + "obstacles:\n  - model: random_walk\n    speed_mps: 15\n",
                    {"field 'obstacles[0].speed_mps' (line 5): '15' is outside the allowed "
                     "range [0, 10]"}},
        BadSpecCase{"OfmpcSafeMarginNegative",
                    kHead + "controller:\n  ofmpc:\n    safe_margin_m: -1\n",
                    {"field 'controller.ofmpc.safe_margin_m' (line 5): '-1' is outside the "
                     "allowed range [0, 10]"}},
        BadSpecCase{"OfmpcLongHorizonBelowShort",
                    kHead + "controller:\n  ofmpc:\n    short_horizon_steps: 5\n"
                            "    long_horizon_steps: 3\n",
                    {"field 'controller.ofmpc' (line 5)",
                     "ofmpc.long_horizon_steps = 3 is outside the allowed range [5, 1000]"}},
        BadSpecCase{"OfmpcHorizonNotInteger",
                    kHead + "controller:\n  ofmpc:\n    short_horizon_steps: 2.5\n",
                    {"field 'controller.ofmpc.short_horizon_steps' (line 5): expected an "
                     "integer, got '2.5'"}},
        // Inside the loader's [1, 100] but outside SdmOptions::validate's [1, 10]: only
        // ScenarioSpec::validate catches it (no line, and the path lacks "planner.").
        BadSpecCase{"SdmHeuristicWeightAboveValidateLimit",
                    kHead + "planner:\n  sdm:\n    heuristic_weight: 50\n",
                    {"field 'planner.sdm.heuristic_weight' (line 5): '50' is outside the allowed "
                     "range [1, 10]"}},

        // --- Structure.
        BadSpecCase{"MapWithFileAndGenerator",
                    "name: t\nmap:\n  file: m.yaml\n  generator: {kind: random}\n",
                    {"field 'map' (line 3): give exactly one of 'file' and 'generator'"}},
        BadSpecCase{"MapWithNeitherFileNorGenerator", "name: t\nmap:\n  unknown: free\n",
                    {"field 'map' (line 3): give exactly one of 'file' and 'generator'"}},
        BadSpecCase{"MapEmpty", "name: t\nmap: {}\n",
                    {"field 'map' (line 2): give exactly one of 'file' and 'generator'"}},
        BadSpecCase{"MissingMap", "name: t\ndt: 0.05\n",
                    {"field 'map'", "missing: give map.file or map.generator"}},
        BadSpecCase{"MapFileEmptyName", "name: t\nmap: {file: ''}\n",
                    {"field 'map.file' (line 2): expected a file name, got ''"}},
        BadSpecCase{"MissingModel", kHead + "obstacles:\n  - name: a\n    count: 2\n",
                    {"field 'obstacles[0].model' (line 4): missing"}},
        BadSpecCase{"UnknownModel", kHead + "obstacles:\n  - model: teleport\n",
                    {"field 'obstacles[0].model' (line 4): expected one of linear, random_walk, "
                     "waypoints, recorded, got 'teleport'"}},
        BadSpecCase{"FixedWithoutStart", kHead + "start_goal:\n  mode: fixed\n  goal: [5, 5]\n",
                    {"field 'start_goal.start' (line 4): missing: a required key"}},
        BadSpecCase{"FixedWithoutGoal", kHead + "start_goal:\n  mode: fixed\n  start: [1, 1]\n",
                    {"field 'start_goal.goal' (line 4): missing: a required key"}},
        BadSpecCase{"SampledOnlyKeyInFixedMode",
                    kHead + "start_goal:\n  mode: fixed\n  start: [1, 1]\n  goal: [5, 5]\n"
                            "  min_distance_m: 3\n",
                    {"field 'start_goal.min_distance_m' (line 7): only applies to mode: "
                     "sampled"}},
        BadSpecCase{"MaxAttemptsInFixedMode",
                    kHead + "start_goal:\n  mode: fixed\n  max_attempts: 10\n  start: [1, 1]\n"
                            "  goal: [5, 5]\n",
                    {"field 'start_goal.max_attempts' (line 5): only applies to mode: "
                     "sampled"}},
        BadSpecCase{"StartInSampledMode", kHead + "start_goal:\n  start: [1, 1]\n",
                    {"field 'start_goal.start' (line 4): only applies to mode: fixed"}},
        BadSpecCase{"GoalInSampledMode",
                    kHead + "start_goal:\n  mode: sampled\n  goal: [1, 1]\n",
                    {"field 'start_goal.goal' (line 5): only applies to mode: fixed"}},
        BadSpecCase{"HeadingOnRandomWalk",
                    kHead + "obstacles:\n  - model: random_walk\n    heading: crossing\n",
                    {"field 'obstacles[0].heading' (line 5): only applies to model: linear "
                     "(this group is random_walk)"}},
        BadSpecCase{"ReactionOnWaypoints",
                    kHead + "obstacles:\n  - model: waypoints\n    reaction: reflect\n"
                            "    waypoints: [[0, 0], [1, 1]]\n",
                    {"field 'obstacles[0].reaction' (line 5): only applies to model: linear or "
                     "random_walk (this group is waypoints)"}},
        BadSpecCase{"ReactionOnRecorded",
                    kHead + "obstacles:\n  - model: recorded\n    reaction: none\n"
                            "    recorded: {file: peds.txt}\n",
                    {"field 'obstacles[0].reaction' (line 5): only applies to model: linear or "
                     "random_walk (this group is recorded)"}},
        BadSpecCase{"CrossingSpreadOnWaypoints",
                    kHead + "obstacles:\n  - model: waypoints\n    crossing_spread_deg: 10\n"
                            "    waypoints: [[0, 0], [1, 1]]\n",
                    {"field 'obstacles[0].crossing_spread_deg' (line 5): only applies to model: "
                     "linear (this group is waypoints)"}},
        BadSpecCase{"WaypointsOnLinear",
                    kHead + "obstacles:\n  - model: linear\n    waypoints: [[0, 0], [1, 1]]\n",
                    {"field 'obstacles[0].waypoints' (line 5): only applies to model: waypoints "
                     "(this group is linear)"}},
        BadSpecCase{"RandomWalkBlockOnLinear",
                    kHead + "obstacles:\n  - model: linear\n    random_walk: {speed_std: 0.1}\n",
                    {"field 'obstacles[0].random_walk' (line 5): only applies to model: "
                     "random_walk (this group is linear)"}},
        BadSpecCase{"RecordedBlockOnRandomWalk",
                    kHead + "obstacles:\n  - model: random_walk\n    recorded: {file: t.txt}\n",
                    {"field 'obstacles[0].recorded' (line 5): only applies to model: recorded "
                     "(this group is random_walk)"}},
        BadSpecCase{"SpeedOnRecorded",
                    kHead + "obstacles:\n  - model: recorded\n    speed_mps: 0.3\n"
                            "    recorded: {file: t.txt}\n",
                    {"field 'obstacles[0].speed_mps' (line 5): only applies to model: "
                     "linear, random_walk or waypoints (this group is recorded)"}},
        BadSpecCase{"SpawnOnRecorded",
                    kHead + "obstacles:\n  - model: recorded\n    recorded: {file: t.txt}\n"
                            "    spawn: {keep_out_m: 1}\n",
                    {"field 'obstacles[0].spawn' (line 6): only applies to model: linear, "
                     "random_walk or waypoints (this group is recorded)"}},
        BadSpecCase{"WaypointsWithOnePoint",
                    kHead + "obstacles:\n  - model: waypoints\n    waypoints: [[1, 1]]\n",
                    {"field 'obstacles[0]' (line 4): obstacles[group0].waypoints: a route needs "
                     "at least 2 points, got 1"}},
        BadSpecCase{"RecordedWithoutRecordedBlock", kHead + "obstacles:\n  - model: recorded\n",
                    {"field 'obstacles[0].recorded' (line 4): missing: a required key"}},
        BadSpecCase{"RecordedFileEmptyName",
                    kHead + "obstacles:\n  - model: recorded\n    recorded: {file: ''}\n",
                    {"field 'obstacles[0].recorded.file' (line 5): expected a file name, got "
                     "''"}},
        BadSpecCase{"RecordedFileAList",
                    kHead + "obstacles:\n  - model: recorded\n    recorded: {file: [a.txt]}\n",
                    {"field 'obstacles[0].recorded.file' (line 5): expected a file name, got "
                     "[a.txt]"}},

        // --- The document itself.
        BadSpecCase{"InvalidYamlIndentation", "name: t\ndt: 0.05\n  nested: 1\n",
                    {"line 3: invalid YAML: illegal map value"}},
        BadSpecCase{"InvalidYamlUnclosedFlow", "name: t\nobstacles: [1, 2\ndt: 1\n",
                    {"line 3: invalid YAML: end of sequence flow not found"}},
        BadSpecCase{"EmptyFile", "", {"expected a map of scenario keys, got nothing (null)"}},
        BadSpecCase{"CommentsOnly", "# nothing here\n",
                    {"expected a map of scenario keys, got nothing (null)"}},
        BadSpecCase{"ScalarDocument", "just text\n",
                    {"expected a map of scenario keys, got 'just text'"}},
        BadSpecCase{"ListDocument", "- name: t\n",
                    {"expected a map of scenario keys, got [{name: t}]"}}),
    [](const auto& info) { return std::string(info.param.name); });
// clang-format on

// --- Errors that need files on disk, or that the table above cannot express ----------------

TEST(ScenarioLoaderErrors, ScenarioFileDoesNotExist) {
  TempDir dir;
  const fs::path file = dir / "none.yaml";
  const std::string expected = file.string() + ": cannot open scenario: file does not exist";
  EXPECT_EQ(formatErrorOf([&] { parseScenarioSpec(file); }), expected);
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }), expected);
}

TEST(ScenarioLoaderErrors, ScenarioPathIsADirectory) {
  TempDir dir;
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(dir.path()); }),
              AllOf(HasSubstr(dir.path().string()), HasSubstr("is a directory")));
}

TEST(ScenarioLoaderErrors, MapFileDoesNotExist) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", "map: {file: maps/none.yaml}\n");
  // The spec alone does not read the map ...
  EXPECT_EQ(parseScenarioSpec(file).map.file, (dir.path() / "maps/none.yaml").string());
  // ... loading does, and the error names the scenario, the field and the map file.
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": field 'map.file': " + (dir.path() / "maps/none.yaml").string() +
                ": cannot open: file does not exist");
}

TEST(ScenarioLoaderErrors, RecordedFileDoesNotExist) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead +
                                                      "obstacles:\n"
                                                      "  - model: recorded\n"
                                                      "    recorded: {file: data/none.txt}\n");
  EXPECT_NO_THROW(parseScenarioSpec(file));
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": field 'obstacles[0].recorded.file': " +
                (dir.path() / "data/none.txt").string() + ": cannot open: file does not exist");
}

TEST(ScenarioLoaderErrors, MalformedRecordedFileNamesItsFileAndLine) {
  TempDir dir;
  const fs::path tracks = writeFile(dir / "tracks.txt", "0 1 1.0 1.0\n10 1 abc 1.0\n");
  const fs::path file =
      writeFile(dir / "s.yaml",
                kHead + "obstacles:\n  - model: recorded\n    recorded: {file: tracks.txt}\n");
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": field 'obstacles[0].recorded.file': " + tracks.string() +
                ": line 2: field 'x': expected a finite number, got 'abc'");
}

TEST(ScenarioLoaderErrors, RecordedFileWithWrongFieldCount) {
  TempDir dir;
  const fs::path tracks = writeFile(dir / "tracks.txt", "0 1 1.0 1.0\n\n10 1 2.0\n");
  const fs::path file =
      writeFile(dir / "s.yaml",
                kHead + "obstacles:\n  - model: recorded\n    recorded: {file: tracks.txt}\n");
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": field 'obstacles[0].recorded.file': " + tracks.string() +
                ": line 3: expected 4 fields (frame_id track_id x y), got 3");
}

TEST(ScenarioLoaderErrors, EmptyRecordedFile) {
  TempDir dir;
  const fs::path tracks = writeFile(dir / "tracks.txt", "\n\n");
  const fs::path file =
      writeFile(dir / "s.yaml",
                kHead + "obstacles:\n  - model: recorded\n    recorded: {file: tracks.txt}\n");
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": field 'obstacles[0].recorded.file': " + tracks.string() +
                ": no trajectory rows");
}

// Checks that need the map: a fixed start or goal off the map or in a wall, and a waypoint route
// off the map, are errors in the file, not a planning failure in every run.
TEST(ScenarioLoaderErrors, FixedEndsMustBeOnTheMapAndClearOfObstacles) {
  TempDir dir;
  const auto load = [&](const std::string& start_goal) {
    return formatErrorOf([&] {
      loadScenario(writeFile(dir / "s.yaml", kHead + "start_goal:\n  mode: fixed\n" + start_goal));
    });
  };
  const std::string file = (dir / "s.yaml").string();
  // kHead's map is 10 x 10 m with the map's edge as a wall.
  EXPECT_EQ(load("  start: [1, 1]\n  goal: [50, 5]\n"),
            file + ": start_goal.goal: (50, 5) is outside the map");
  EXPECT_EQ(load("  start: [0.05, 0.05]\n  goal: [5, 5]\n"),
            file +
                ": start_goal.start: (0.05, 0.05) is within the robot radius (0.12 m) of an "
                "obstacle");
}

TEST(ScenarioLoaderErrors, WaypointRoutesMustMoveAndStayOnTheMap) {
  TempDir dir;
  const auto load = [&](const std::string& route) {
    return formatErrorOf([&] {
      loadScenario(writeFile(dir / "s.yaml", kHead +
                                                 "obstacles:\n  - model: waypoints\n"
                                                 "    speed_mps: [0.3, 0.3]\n    waypoints: " +
                                                 route + "\n"));
    });
  };
  const std::string file = (dir / "s.yaml").string();
  EXPECT_THAT(load("[[2, 2], [2, 2]]"),
              HasSubstr(file + ": field 'obstacles[0]' (line 4): obstacles[group0].waypoints: "
                               "every point is the same"));
  EXPECT_THAT(load("[[2, 2], [1e308, 2]]"),
              HasSubstr(file + ": field 'obstacles[0].waypoints[1]' (line 6): a coordinate of "
                               "[1e308, 2] is outside [-1e+09, 1e+09]"));
  EXPECT_EQ(load("[[2, 2], [300, 2]]"),
            file + ": obstacles[0].waypoints[1]: (300, 2) is outside the map");
}

// `model: waypoints` with no `waypoints` key at all is a FormatError at the group's line.
TEST(ScenarioLoaderErrors, WaypointsModelWithoutWaypointsIsAFormatError) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead + "obstacles:\n  - model: waypoints\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(file); }),
              AllOf(StartsWith(file.string() + ": "),
                    HasSubstr("field 'obstacles[0].waypoints' (line 4): missing: a required key")));
}

// A `recorded` block without `file` must name the missing field.
TEST(ScenarioLoaderErrors, RecordedBlockWithoutFileIsAFormatError) {
  TempDir dir;
  const fs::path file = writeFile(
      dir / "s.yaml", kHead + "obstacles:\n  - model: recorded\n    recorded: {max_gap_s: 2}\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(file); }),
              AllOf(StartsWith(file.string() + ": "),
                    HasSubstr("field 'obstacles[0].recorded.file' (line 5): missing: a file "
                              "name is required")));
  // The same with an empty `recorded:` block.
  const fs::path empty =
      writeFile(dir / "e.yaml", kHead + "obstacles:\n  - model: recorded\n    recorded:\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(empty); }),
              AllOf(StartsWith(empty.string() + ": "), HasSubstr("obstacles[0].recorded.file"),
                    HasSubstr("missing: a file name is required")));
}

// --- Shipped scenarios -------------------------------------------------------------------------

TEST(ScenarioLoaderShipped, EveryShippedScenarioLoadsAndInstantiates) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(OFNAV_SOURCE_DIR) / "scenarios")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 4u) << "expected s1, s2, s3 and static_cluttered at least";
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    std::optional<Scenario> scenario;
    ASSERT_NO_THROW(scenario.emplace(loadScenario(f)));
    EXPECT_EQ(scenario->spec().name, f.stem().string());
    int expected_obstacles = 0;
    for (const auto& g : scenario->spec().obstacles) expected_obstacles += g.count;
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const InstanceResult r = scenario->instantiate(seed);
      EXPECT_TRUE(r.ok()) << "seed " << seed << ": " << toString(r.status) << " " << r.detail;
      EXPECT_EQ(r.instance.run_seed, seed);
      EXPECT_EQ(static_cast<int>(r.instance.obstacles.size()), expected_obstacles);
    }
  }
}

TEST(ScenarioLoaderShipped, TheLargeSiteScenariosLoadAndInstantiateAtTheirSizes) {
  // (file, cells): 1300 x 1300 at 0.03 m and 2000 x 2000 at 0.05 m.
  const std::pair<const char*, std::size_t> large[] = {
      {"site_warehouse.yaml", 1300u * 1300u},
      {"rooms_100m.yaml", 2000u * 2000u},
      {"rooms_100m_landmarks.yaml", 2000u * 2000u}};
  for (const auto& [file, cells] : large) {
    SCOPED_TRACE(file);
    const Scenario scenario = loadScenario(fs::path(OFNAV_SOURCE_DIR) / "scenarios/large" / file);
    EXPECT_EQ(scenario.map().grid().cellCount(), cells);
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const InstanceResult r = scenario.instantiate(seed);
      ASSERT_TRUE(r.ok()) << "seed " << seed << ": " << r.detail;
      EXPECT_EQ(r.instance.obstacles.size(), 6u);
      const Vec2 start(r.instance.config.start.x, r.instance.config.start.y);
      EXPECT_GE((r.instance.config.goal - start).norm(),
                scenario.spec().start_goal.sampling.min_distance_m);
    }
  }
  // The landmarks variant is rooms_100m with only planner.sdm.landmarks set.
  const Scenario alt =
      loadScenario(fs::path(OFNAV_SOURCE_DIR) / "scenarios/large/rooms_100m_landmarks.yaml");
  EXPECT_EQ(alt.spec().planner.sdm.landmarks, 8);
  EXPECT_EQ(loadScenario(fs::path(OFNAV_SOURCE_DIR) / "scenarios/large/rooms_100m.yaml")
                .spec()
                .planner.sdm.landmarks,
            0);
}

TEST(ScenarioLoaderShipped, TheBarnSetIsFiftyWorldsAtTwoRadii) {
  // scripts/make-barn-set.sh: world_00..49 at the paper's 0.12 m robot, r025/ the same worlds
  // at 0.25 m; the BARN task: start (2.25, 1) facing +y, goal 10 m ahead, 1 m success radius,
  // 100 s, no moving obstacles.
  const fs::path dir = fs::path(OFNAV_SOURCE_DIR) / "scenarios" / "barn";
  for (int k = 0; k < 50; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "world_%02d.yaml", k);
    SCOPED_TRACE(name);
    const Scenario a = loadScenario(dir / name);
    const Scenario b = loadScenario(dir / "r025" / name);
    EXPECT_DOUBLE_EQ(a.spec().robot_radius_m, 0.12);
    EXPECT_DOUBLE_EQ(b.spec().robot_radius_m, 0.25);
    EXPECT_DOUBLE_EQ(a.spec().goal_tolerance_m, 1.0);
    EXPECT_EQ(a.spec().max_steps, 2000);
    EXPECT_TRUE(a.spec().obstacles.empty());
    const InstanceResult r = a.instantiate(1);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_DOUBLE_EQ(r.instance.config.start.x, 2.25);
    EXPECT_DOUBLE_EQ(r.instance.config.start.y, 1.0);
    EXPECT_NEAR(r.instance.config.start.yaw, M_PI / 2, 1e-12);
    EXPECT_DOUBLE_EQ(r.instance.config.goal.y(), 11.0);
    EXPECT_TRUE(b.instantiate(1).ok());
  }
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.path().extension() == ".yaml";
  EXPECT_EQ(files, 50u);
}

TEST(ScenarioLoaderShipped, TheRecoveryVariantsDifferFromTheYieldScenariosOnlyInTheRecovery) {
  // scenarios/sN_yield_recovery.yaml: `base: sN_yield.yaml` (comments, name and description
  // aside) and `recovery: enabled: on`, nothing else.
  const fs::path dir = fs::path(OFNAV_SOURCE_DIR) / "scenarios";
  const auto body = [](const fs::path& f) {
    std::ifstream in(f);
    std::string line, out;
    while (std::getline(in, line)) {
      if (line.rfind("#", 0) == 0 || line.rfind("name:", 0) == 0 ||
          line.rfind("description:", 0) == 0) {
        continue;
      }
      out += line + "\n";
    }
    return out;
  };
  for (const char* n : {"s1", "s2", "s3"}) {
    SCOPED_TRACE(n);
    const std::string base = std::string(n) + "_yield";
    const std::string plain = body(dir / (base + ".yaml"));
    const std::string variant = body(dir / (base + "_recovery.yaml"));
    // The variant is its base and the switch, written as an override (`base:`).
    EXPECT_EQ(variant, "base: " + base + ".yaml\nrecovery:\n  enabled: on\n");
    EXPECT_THAT(plain, HasSubstr("base: " + std::string(n) +
                                 ".yaml\nobstacles[0]:\n"
                                 "  reaction: yield\n"));
    const ScenarioSpec a = parseScenarioSpec(dir / (base + ".yaml"));
    const ScenarioSpec b = parseScenarioSpec(dir / (base + "_recovery.yaml"));
    EXPECT_FALSE(a.recovery.enabled);
    EXPECT_TRUE(b.recovery.enabled);
  }
}

// --- base: overrides ------------------------------------------------------------------------

TEST(ScenarioLoaderBase, AFileBuildsOnItsBaseAndGivesOnlyWhatDiffers) {
  TempDir dir;
  fs::create_directories(dir / "shared");
  writeFile(dir / "shared" / "base.yaml",
            "name: base\n"
            "map: {generator: {kind: random, width_m: 10, height_m: 8, seed: 4}}\n"
            "robot: {radius_m: 0.2, v_max: 0.8}\n"
            "obstacles:\n"
            "  - {name: a, model: linear, count: 2}\n"
            "  - {name: b, model: random_walk, count: 1}\n");
  const fs::path file = writeFile(dir / "variant.yaml",
                                  "base: shared/base.yaml\n"
                                  "name: variant\n"
                                  "robot: {v_max: 0.5}\n"
                                  "obstacles[1]:\n"
                                  "  reaction: yield\n"
                                  "  count: 3\n");
  const ScenarioSpec s = parseScenarioSpec(file);
  EXPECT_EQ(s.name, "variant");
  EXPECT_DOUBLE_EQ(s.robot_radius_m, 0.2);  // the base's, merged key by key
  EXPECT_DOUBLE_EQ(s.limits.v_max, 0.5);    // the variant's
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].count, 2);
  EXPECT_EQ(s.obstacles[0].reaction, ObstacleReaction::None);
  EXPECT_EQ(s.obstacles[1].name, "b");
  EXPECT_EQ(s.obstacles[1].count, 3);
  EXPECT_EQ(s.obstacles[1].reaction, ObstacleReaction::Yield);
  ASSERT_TRUE(s.map.generator.has_value());
  EXPECT_EQ(s.map.generator->seed, 4u);
}

TEST(ScenarioLoaderBase, PathsResolveAndErrorsPointToTheFileThatWroteTheKey) {
  TempDir dir;
  fs::create_directories(dir / "a");
  // A map file named by the base resolves against the base's folder, not the variant's.
  writeFile(dir / "a" / "base.yaml", "name: b\nmap: {file: grid.yaml}\nrobot: {v_max: 0.8}\n");
  const fs::path file = writeFile(dir / "v.yaml", "base: a/base.yaml\nname: v\n");
  EXPECT_EQ(fs::path(parseScenarioSpec(file).map.file), dir / "a" / "grid.yaml");
  // A bad value in the base names the base and its line; one in the variant names the variant.
  writeFile(dir / "a" / "bad.yaml", "name: b\nmap: {file: grid.yaml}\nrobot: {v_max: -1}\n");
  const fs::path v1 = writeFile(dir / "v1.yaml", "base: a/bad.yaml\nname: v1\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(v1); }),
              HasSubstr((dir / "a" / "bad.yaml").string() + ": field 'robot.v_max' (line 3)"));
  const fs::path v2 = writeFile(dir / "v2.yaml", "base: a/base.yaml\nname: v2\nrobot: {v_mx: 1}\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(v2); }),
              HasSubstr(v2.string() + ": line 3: unknown key 'v_mx' in 'robot'"));
}

TEST(ScenarioLoaderBase, RefusesLoopsMissingElementsAndDuplicateKeys) {
  TempDir dir;
  const fs::path a = writeFile(dir / "a.yaml", "base: b.yaml\nname: a\n");
  writeFile(dir / "b.yaml", "base: a.yaml\nname: b\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(a); }),
              HasSubstr("field 'base' (line 1): 'a.yaml' is this file's own base"));
  writeFile(dir / "base.yaml",
            "name: base\nmap: {generator: {kind: random}}\n"
            "obstacles:\n  - {model: linear, count: 1}\n");
  const fs::path past =
      writeFile(dir / "past.yaml", "base: base.yaml\nobstacles[1]:\n  reaction: yield\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(past); }),
              HasSubstr("line 2: 'obstacles[1]': the base's 'obstacles' has no element 1"));
  const fs::path none = writeFile(dir / "none.yaml", "base: base.yaml\nwalls[0]: 1\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(none); }),
              HasSubstr("'walls[0]': the base has no sequence 'walls'"));
  const fs::path twice = writeFile(dir / "twice.yaml", "base: base.yaml\nname: x\nname: y\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(twice); }),
              HasSubstr("line 3: key 'name' appears twice at the top level"));
  const fs::path missing = writeFile(dir / "missing.yaml", "base: nowhere.yaml\n");
  EXPECT_THAT(formatErrorOf([&] { parseScenarioSpec(missing); }), HasSubstr("nowhere.yaml"));
}

// --- Every key lands in the spec ---------------------------------------------------------------

TEST(ScenarioLoaderSpec, FullScenarioRoundTripsEveryKey) {
  TempDir dir;
  const fs::path file = writeFile(dir / "full.yaml",
                                  "name: full\n"
                                  "description: Every key of the format.\n"
                                  "map:\n"
                                  "  unknown: free\n"
                                  "  generator:\n"
                                  "    kind: rooms\n"
                                  "    width_m: 12\n"
                                  "    height_m: 8\n"
                                  "    resolution: 0.1\n"
                                  "    seed: 18446744073709551615\n"
                                  "    border_walls: 0\n"
                                  "    density: 0.3\n"
                                  "    obstacle_min_m: 0.5\n"
                                  "    obstacle_max_m: 1.5\n"
                                  "    room_min_m: 2.5\n"
                                  "    door_width_m: 0.8\n"
                                  "    corridor_width_m: 1.4\n"
                                  "    wall_thickness_m: 0.3\n"
                                  "    block_m: 2.5\n"
                                  "dt: 0.1\n"
                                  "max_steps: 500\n"
                                  "goal_tolerance_m: 0.3\n"
                                  "robot:\n"
                                  "  radius_m: 0.2\n"
                                  "  v_max: 0.8\n"
                                  "  omega_max: 0.5\n"
                                  "  a_max: 2.0\n"
                                  "  alpha_max: 3.0\n"
                                  "start_goal:\n"
                                  "  mode: fixed\n"
                                  "  start: [1.0, 2.0, 90]\n"
                                  "  goal: [9.0, 6.0]\n"
                                  "obstacles:\n"
                                  "  - name: crossers\n"
                                  "    model: linear\n"
                                  "    count: 3\n"
                                  "    speed_mps: [0.1, 0.4]\n"
                                  "    radius_m: 0.3\n"
                                  "    spawn:\n"
                                  "      region: [1, 1.5, 9, 7]\n"
                                  "      near_route_m: 2.5\n"
                                  "      keep_out_m: 1.0\n"
                                  "      separation_m: 0.2\n"
                                  "    heading: crossing\n"
                                  "    crossing_spread_deg: 45\n"
                                  "    reaction: yield\n"
                                  "  - name: walkers\n"
                                  "    model: random_walk\n"
                                  "    count: 2\n"
                                  "    speed_mps: 0.3\n"
                                  "    reaction: reflect\n"
                                  "    random_walk:\n"
                                  "      turn_rate_std: 0.7\n"
                                  "      turn_reversion: 2.0\n"
                                  "      speed_std: 0.05\n"
                                  "      speed_reversion: 0.25\n"
                                  "  - name: patrol\n"
                                  "    model: waypoints\n"
                                  "    speed_mps: [0.2, 0.6]\n"
                                  "    waypoints: [[1, 1], [9, 1], [9, 7.5]]\n"
                                  "  - name: crowd\n"
                                  "    model: recorded\n"
                                  "    count: 1\n"
                                  "    radius_m: 0.2\n"
                                  "    recorded:\n"
                                  "      file: tracks/crowd.txt\n"
                                  "      seconds_per_frame_id: 0.5\n"
                                  "      offset: [2.0, 3.0]\n"
                                  "      rotation_deg: -90\n"
                                  "      scale: 2\n"
                                  "      start_time_s: [0.5, 1.5]\n"
                                  "      max_gap_s: 2.0\n"
                                  "perception:\n"
                                  "  position_std_m: 0.05\n"
                                  "  velocity_std_mps: 0.1\n"
                                  "planner:\n"
                                  "  connectivity: 4\n"
                                  "  dense_spacing_m: 0.2\n"
                                  "  max_time_s: 5\n"
                                  "  max_expansions: 1000000\n"
                                  "  sdm:\n"
                                  "    safety_distance_m: 0.6\n"
                                  "    weight: 2.5\n"
                                  "    mode: priority\n"
                                  "    heuristic_weight: 2.0\n"
                                  "  key_turning_nodes:\n"
                                  "    margin_m: 0.1\n"
                                  "    sample_step_m: 0.05\n"
                                  "  rrt_star:\n"
                                  "    range_m: 2.5\n"
                                  "    goal_bias: 0.1\n"
                                  "    rewire_factor: 1.5\n"
                                  "    iterations: 800\n"
                                  "    max_time_s: 0.5\n"
                                  "    simplify: false\n"
                                  "controller:\n"
                                  "  ofmpc:\n"
                                  "    lookahead_m: 0.8\n"
                                  "    turn_in_place_rad: 0.9\n"
                                  "    heading_gain: 2.0\n"
                                  "    goal_decel: 0.7\n"
                                  "    goal_tolerance_m: 0.25\n"
                                  "    short_horizon_steps: 2\n"
                                  "    long_horizon_steps: 12\n"
                                  "    reaction_time_s: 0.3\n"
                                  "    emergency_decel: 1.5\n"
                                  "    safe_margin_m: 0.25\n"
                                  "    guard_zone_m: 0.6\n"
                                  "    alpha_at_risk_edge: 0.4\n"
                                  "    tca_horizon_s: 2.5\n"
                                  "    alpha_min_tca: 0.2\n"
                                  "    static_stop_margin_m: 0.05\n"
                                  "    braking_check: off\n"
                                  "recovery:\n"
                                  "  enabled: on\n"
                                  "  blocked_after_s: 3.5\n"
                                  "  stopped_speed_mps: 0.02\n"
                                  "  standing_speed_mps: 0.1\n"
                                  "  near_m: 2.0\n"
                                  "  mark_margin_m: 0.3\n"
                                  "  max_replans: 7\n");
  const ScenarioSpec s = parseScenarioSpec(file);

  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.description, "Every key of the format.");

  EXPECT_TRUE(s.map.file.empty());
  EXPECT_EQ(s.map.unknown, UnknownCells::Free);
  ASSERT_TRUE(s.map.generator.has_value());
  const MapGeneratorOptions& m = *s.map.generator;
  EXPECT_EQ(m.kind, MapKind::Rooms);
  EXPECT_EQ(m.width_m, 12.0);
  EXPECT_EQ(m.height_m, 8.0);
  EXPECT_EQ(m.resolution, 0.1);
  EXPECT_EQ(m.seed, 18446744073709551615ULL);  // the full unsigned 64-bit range
  EXPECT_FALSE(m.border_walls);
  EXPECT_EQ(m.density, 0.3);
  EXPECT_EQ(m.obstacle_min_m, 0.5);
  EXPECT_EQ(m.obstacle_max_m, 1.5);
  EXPECT_EQ(m.room_min_m, 2.5);
  EXPECT_EQ(m.door_width_m, 0.8);
  EXPECT_EQ(m.corridor_width_m, 1.4);
  EXPECT_EQ(m.wall_thickness_m, 0.3);
  EXPECT_EQ(m.block_m, 2.5);

  EXPECT_EQ(s.dt, 0.1);
  EXPECT_EQ(s.max_steps, 500);
  EXPECT_EQ(s.goal_tolerance_m, 0.3);
  EXPECT_EQ(s.robot_radius_m, 0.2);
  EXPECT_EQ(s.limits.v_max, 0.8);
  EXPECT_EQ(s.limits.omega_max, 0.5);
  EXPECT_EQ(s.limits.a_max, 2.0);
  EXPECT_EQ(s.limits.alpha_max, 3.0);

  EXPECT_EQ(s.start_goal.mode, StartGoalMode::Fixed);
  EXPECT_EQ(s.start_goal.start.x, 1.0);
  EXPECT_EQ(s.start_goal.start.y, 2.0);
  // yaw_deg 90 -> pi / 2 = 1.5707963267948966 rad.
  EXPECT_DOUBLE_EQ(s.start_goal.start.yaw, 1.5707963267948966);
  EXPECT_EQ(s.start_goal.goal, Vec2(9.0, 6.0));

  ASSERT_EQ(s.obstacles.size(), 4u);
  const ObstacleGroupSpec& lin = s.obstacles[0];
  EXPECT_EQ(lin.name, "crossers");
  EXPECT_EQ(lin.model, MotionModel::Linear);
  EXPECT_EQ(lin.count, 3);
  EXPECT_EQ(lin.speed_min_mps, 0.1);
  EXPECT_EQ(lin.speed_max_mps, 0.4);
  EXPECT_EQ(lin.radius_m, 0.3);
  EXPECT_EQ(lin.spawn.region.min, Vec2(1.0, 1.5));
  EXPECT_EQ(lin.spawn.region.max, Vec2(9.0, 7.0));
  EXPECT_EQ(lin.spawn.near_route_m, 2.5);
  EXPECT_EQ(lin.spawn.keep_out_m, 1.0);
  EXPECT_EQ(lin.spawn.separation_m, 0.2);
  EXPECT_EQ(lin.heading, HeadingMode::Crossing);
  // 45 deg -> pi / 4 = 0.7853981633974483 rad.
  EXPECT_DOUBLE_EQ(lin.crossing_spread_rad, 0.7853981633974483);
  EXPECT_EQ(lin.reaction, ObstacleReaction::Yield);

  const ObstacleGroupSpec& rw = s.obstacles[1];
  EXPECT_EQ(rw.name, "walkers");
  EXPECT_EQ(rw.model, MotionModel::RandomWalk);
  EXPECT_EQ(rw.count, 2);
  // A scalar speed is the range [0.3, 0.3].
  EXPECT_EQ(rw.speed_min_mps, 0.3);
  EXPECT_EQ(rw.speed_max_mps, 0.3);
  EXPECT_EQ(rw.radius_m, 0.25);  // default
  EXPECT_EQ(rw.random_walk.turn_rate_std, 0.7);
  EXPECT_EQ(rw.reaction, ObstacleReaction::Reflect);
  EXPECT_EQ(rw.random_walk.turn_reversion, 2.0);
  EXPECT_EQ(rw.random_walk.speed_std, 0.05);
  EXPECT_EQ(rw.random_walk.speed_reversion, 0.25);

  const ObstacleGroupSpec& wp = s.obstacles[2];
  EXPECT_EQ(wp.name, "patrol");
  EXPECT_EQ(wp.model, MotionModel::Waypoints);
  EXPECT_EQ(wp.count, 1);  // default for the moving models
  EXPECT_EQ(wp.speed_min_mps, 0.2);
  EXPECT_EQ(wp.speed_max_mps, 0.6);
  ASSERT_EQ(wp.waypoints.size(), 3u);
  EXPECT_EQ(wp.waypoints[0], Vec2(1.0, 1.0));
  EXPECT_EQ(wp.waypoints[1], Vec2(9.0, 1.0));
  EXPECT_EQ(wp.waypoints[2], Vec2(9.0, 7.5));

  const ObstacleGroupSpec& rec = s.obstacles[3];
  EXPECT_EQ(rec.name, "crowd");
  EXPECT_EQ(rec.model, MotionModel::Recorded);
  EXPECT_EQ(rec.count, 1);
  EXPECT_EQ(rec.radius_m, 0.2);
  // Relative to the scenario's folder (resolved, not read: parseScenarioSpec reads no file).
  EXPECT_EQ(rec.recorded.file, (dir.path() / "tracks/crowd.txt").string());
  EXPECT_EQ(rec.recorded.seconds_per_frame_id, 0.5);
  EXPECT_EQ(rec.recorded.transform.offset, Vec2(2.0, 3.0));
  // rotation_deg -90 -> -pi / 2 = -1.5707963267948966 rad.
  EXPECT_DOUBLE_EQ(rec.recorded.transform.rotation, -1.5707963267948966);
  EXPECT_EQ(rec.recorded.transform.scale, 2.0);
  EXPECT_EQ(rec.recorded.start_time_min_s, 0.5);
  EXPECT_EQ(rec.recorded.start_time_max_s, 1.5);
  EXPECT_EQ(rec.recorded.max_gap_s, 2.0);

  EXPECT_EQ(s.perception.position_std_m, 0.05);
  EXPECT_EQ(s.perception.velocity_std_mps, 0.1);

  EXPECT_EQ(s.planner.connectivity, Connectivity::Four);
  EXPECT_EQ(s.planner.dense_spacing_m, 0.2);
  EXPECT_EQ(s.plan_limits.max_time_s, 5.0);
  EXPECT_EQ(s.plan_limits.max_expansions, 1000000u);
  EXPECT_EQ(s.planner.sdm.safety_distance_m, 0.6);
  EXPECT_EQ(s.planner.sdm.weight, 2.5);
  EXPECT_EQ(s.planner.sdm.mode, SdmMode::Priority);
  EXPECT_EQ(s.planner.sdm.heuristic_weight, 2.0);
  EXPECT_EQ(s.planner.key_turning_nodes.margin_m, 0.1);
  EXPECT_EQ(s.planner.key_turning_nodes.sample_step_m, 0.05);
  EXPECT_EQ(s.planner.rrt_star.range_m, 2.5);
  EXPECT_EQ(s.planner.rrt_star.goal_bias, 0.1);
  EXPECT_EQ(s.planner.rrt_star.rewire_factor, 1.5);
  EXPECT_EQ(s.planner.rrt_star.iterations, 800u);
  EXPECT_EQ(s.planner.rrt_star.max_time_s, 0.5);
  EXPECT_FALSE(s.planner.rrt_star.simplify);

  const OfmpcParams& c = s.controller.ofmpc;
  EXPECT_EQ(c.lookahead_m, 0.8);
  EXPECT_EQ(c.turn_in_place_rad, 0.9);
  EXPECT_EQ(c.heading_gain, 2.0);
  EXPECT_EQ(c.goal_decel, 0.7);
  EXPECT_EQ(c.goal_tolerance_m, 0.25);
  EXPECT_EQ(c.short_horizon_steps, 2);
  EXPECT_EQ(c.long_horizon_steps, 12);
  EXPECT_EQ(c.reaction_time_s, 0.3);
  EXPECT_EQ(c.emergency_decel, 1.5);
  EXPECT_EQ(c.safe_margin_m, 0.25);
  EXPECT_EQ(c.guard_zone_m, 0.6);
  EXPECT_EQ(c.alpha_at_risk_edge, 0.4);
  EXPECT_EQ(c.tca_horizon_s, 2.5);
  EXPECT_EQ(c.alpha_min_tca, 0.2);
  EXPECT_EQ(c.static_stop_margin_m, 0.05);
  EXPECT_FALSE(c.braking_check);                        // default on
  const ofnav::RecoveryOptions& recovery = s.recovery;  // every value differs from its default
  EXPECT_TRUE(recovery.enabled);
  EXPECT_EQ(recovery.blocked_after_s, 3.5);
  EXPECT_EQ(recovery.stopped_speed_mps, 0.02);
  EXPECT_EQ(recovery.standing_speed_mps, 0.1);
  EXPECT_EQ(recovery.near_m, 2.0);
  EXPECT_EQ(recovery.mark_margin_m, 0.3);
  EXPECT_EQ(recovery.max_replans, 7);
}

TEST(ScenarioLoaderSpec, StartWithoutYawFacesTheGoal) {
  TempDir dir;
  // start (1, 1), goal (4, 5): direction (3, 4), yaw = atan2(4, 3) = 0.9272952180016122 rad.
  const fs::path a = writeFile(dir / "a.yaml", kHead +
                                                   "start_goal:\n"
                                                   "  mode: fixed\n"
                                                   "  start: [1, 1]\n"
                                                   "  goal: [4, 5]\n");
  const ScenarioSpec sa = parseScenarioSpec(a);
  EXPECT_EQ(sa.start_goal.start.x, 1.0);
  EXPECT_EQ(sa.start_goal.start.y, 1.0);
  EXPECT_DOUBLE_EQ(sa.start_goal.start.yaw, 0.9272952180016122);
  EXPECT_EQ(sa.start_goal.goal, Vec2(4.0, 5.0));

  // start (2, 2), goal (0, 4): direction (-2, 2), yaw = 3 pi / 4 = 2.356194490192345 rad.
  const fs::path b = writeFile(dir / "b.yaml", kHead +
                                                   "start_goal:\n"
                                                   "  mode: fixed\n"
                                                   "  goal: [0, 4]\n"
                                                   "  start: [2, 2]\n");
  EXPECT_DOUBLE_EQ(parseScenarioSpec(b).start_goal.start.yaw, 2.356194490192345);

  // An explicit yaw_deg wins: -45 deg = -pi / 4 = -0.7853981633974483 rad.
  const fs::path c = writeFile(dir / "c.yaml", kHead +
                                                   "start_goal:\n"
                                                   "  mode: fixed\n"
                                                   "  start: [2, 2, -45]\n"
                                                   "  goal: [0, 4]\n");
  EXPECT_DOUBLE_EQ(parseScenarioSpec(c).start_goal.start.yaw, -0.7853981633974483);
}

TEST(ScenarioLoaderSpec, SampledStartGoalOptions) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead +
                                                      "start_goal:\n"
                                                      "  mode: sampled\n"
                                                      "  min_clearance_m: 0.7\n"
                                                      "  min_distance_m: 4.5\n"
                                                      "  max_attempts: 250\n");
  const ScenarioSpec s = parseScenarioSpec(file);
  EXPECT_EQ(s.start_goal.mode, StartGoalMode::Sampled);
  EXPECT_EQ(s.start_goal.sampling.min_clearance_m, 0.7);
  EXPECT_EQ(s.start_goal.sampling.min_distance_m, 4.5);
  EXPECT_EQ(s.start_goal.sampling.max_attempts, 250);
}

TEST(ScenarioLoaderSpec, AbsentKeysKeepTheDefaults) {
  TempDir dir;
  const fs::path file = writeFile(dir / "minimal.yaml",
                                  "map: {generator: {kind: random, width_m: 10, height_m: 10}}\n"
                                  "obstacles:\n"
                                  "  - model: linear\n"
                                  "  - model: recorded\n"
                                  "    recorded: {file: t.txt}\n");
  const ScenarioSpec s = parseScenarioSpec(file);
  const ScenarioSpec d;          // the struct defaults
  EXPECT_EQ(s.name, "minimal");  // the file's stem
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.map.unknown, UnknownCells::Occupied);
  ASSERT_TRUE(s.map.generator.has_value());
  EXPECT_EQ(s.map.generator->seed, MapGeneratorOptions{}.seed);
  EXPECT_EQ(s.map.generator->density, MapGeneratorOptions{}.density);
  EXPECT_TRUE(s.map.generator->border_walls);
  EXPECT_EQ(s.dt, d.dt);
  EXPECT_EQ(s.max_steps, d.max_steps);
  EXPECT_EQ(s.goal_tolerance_m, d.goal_tolerance_m);
  EXPECT_EQ(s.robot_radius_m, d.robot_radius_m);
  EXPECT_EQ(s.limits.v_max, d.limits.v_max);
  EXPECT_EQ(s.start_goal.mode, StartGoalMode::Sampled);
  EXPECT_EQ(s.start_goal.sampling.min_distance_m, d.start_goal.sampling.min_distance_m);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "group0");
  EXPECT_EQ(s.obstacles[0].count, 1);
  EXPECT_EQ(s.obstacles[0].speed_min_mps, 0.2);
  EXPECT_EQ(s.obstacles[0].speed_max_mps, 0.5);
  EXPECT_EQ(s.obstacles[0].heading, HeadingMode::Uniform);
  EXPECT_NEAR(s.obstacles[0].crossing_spread_rad, 0.5236, 1e-12);  // 30 deg
  EXPECT_EQ(s.obstacles[0].reaction, ObstacleReaction::None);      // the paper's, literally
  EXPECT_EQ(s.obstacles[1].name, "group1");
  EXPECT_EQ(s.obstacles[1].count, 0);  // recorded: every track
  EXPECT_EQ(s.obstacles[1].recorded.seconds_per_frame_id, 0.4);
  EXPECT_EQ(s.obstacles[1].recorded.transform.rotation, 0.0);
  EXPECT_EQ(s.obstacles[1].recorded.transform.scale, 1.0);
  EXPECT_EQ(s.planner.connectivity, Connectivity::Eight);
  EXPECT_EQ(s.plan_limits.max_expansions, d.plan_limits.max_expansions);
  EXPECT_EQ(s.controller.ofmpc.safe_margin_m, d.controller.ofmpc.safe_margin_m);
}

TEST(ScenarioLoaderSpec, EmptySectionsKeepTheDefaults) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead +
                                                      "robot:\n"
                                                      "start_goal:\n"
                                                      "obstacles:\n"
                                                      "perception:\n"
                                                      "planner:\n"
                                                      "controller:\n"
                                                      "  ofmpc:\n");
  const ScenarioSpec s = parseScenarioSpec(file);
  const ScenarioSpec d;
  EXPECT_EQ(s.robot_radius_m, d.robot_radius_m);
  EXPECT_EQ(s.start_goal.mode, StartGoalMode::Sampled);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.perception.position_std_m, 0.0);
  EXPECT_EQ(s.planner.dense_spacing_m, d.planner.dense_spacing_m);
  EXPECT_EQ(s.controller.ofmpc.lookahead_m, d.controller.ofmpc.lookahead_m);
}

// --- Files relative to the scenario ------------------------------------------------------------

TEST(ScenarioLoaderFiles, RelativeMapAndRecordedFilesResolveAgainstTheScenarioFolder) {
  TempDir dir;
  fs::create_directories(dir / "scenarios");
  fs::create_directories(dir / "maps");
  fs::create_directories(dir / "scenarios/data");
  // A 6 x 5 Moving AI map (1 m cells), all free.
  writeFile(dir / "maps/open.map",
            "type octile\nheight 5\nwidth 6\nmap\n......\n......\n......\n......\n......\n");
  writeFile(dir / "scenarios/data/tracks.txt", kTwoTracks);
  const fs::path file = writeFile(dir / "scenarios/s.yaml",
                                  "map:\n"
                                  "  file: ../maps/open.map\n"
                                  "start_goal: {mode: fixed, start: [0.5, 0.5], goal: [5.5, 4.5]}\n"
                                  "obstacles:\n"
                                  "  - model: recorded\n"
                                  "    recorded: {file: data/tracks.txt}\n");
  // The test's working folder is not the scenario's, so only a correct resolution finds them.
  ASSERT_NE(fs::current_path(), dir / "scenarios");
  const ScenarioSpec spec = parseScenarioSpec(file);
  EXPECT_EQ(spec.map.file, (dir / "scenarios" / "../maps/open.map").string());
  EXPECT_EQ(spec.obstacles[0].recorded.file, (dir / "scenarios" / "data/tracks.txt").string());

  const Scenario scenario = loadScenario(file);
  EXPECT_EQ(scenario.map().grid().width(), 6);
  EXPECT_EQ(scenario.map().grid().height(), 5);
  EXPECT_EQ(scenario.recordedTracks(0).size(), 2u);
}

TEST(ScenarioLoaderFiles, AbsoluteFileNamesAreKept) {
  TempDir dir;
  const fs::path map =
      writeFile(dir / "open.map", "type octile\nheight 2\nwidth 3\nmap\n...\n...\n");
  const fs::path tracks = writeFile(dir / "tracks.txt", kTwoTracks);
  fs::create_directories(dir / "elsewhere");
  const fs::path file = writeFile(dir / "elsewhere/s.yaml", "map: {file: '" + map.string() +
                                                                "'}\n"
                                                                "obstacles:\n"
                                                                "  - model: recorded\n"
                                                                "    recorded: {file: '" +
                                                                tracks.string() + "'}\n");
  const ScenarioSpec spec = parseScenarioSpec(file);
  EXPECT_EQ(spec.map.file, map.string());
  EXPECT_EQ(spec.obstacles[0].recorded.file, tracks.string());
  EXPECT_NO_THROW(loadScenario(file));
}

// --- Recorded groups ---------------------------------------------------------------------------

std::string recordedScenario(const std::string& extra_group_keys,
                             const std::string& extra_recorded_keys = "") {
  return kHead +
         "start_goal:\n"
         "  mode: fixed\n"
         "  start: [5, 5]\n"
         "  goal: [5, 8]\n"
         "obstacles:\n"
         "  - name: people\n"
         "    model: recorded\n"
         "    radius_m: 0.2\n" +
         extra_group_keys +
         "    recorded:\n"
         "      file: people.txt\n"
         "      seconds_per_frame_id: 0.1\n" +
         extra_recorded_keys;
}

TEST(ScenarioLoaderRecorded, TwoTrackFileGivesTwoObstacles) {
  TempDir dir;
  writeFile(dir / "people.txt", kTwoTracks);
  const Scenario scenario = loadScenario(writeFile(dir / "s.yaml", recordedScenario("")));
  EXPECT_EQ(scenario.spec().obstacles[0].count, 0);
  const auto& tracks = scenario.recordedTracks(0);
  ASSERT_EQ(tracks.size(), 2u);
  EXPECT_EQ(tracks[0].id, 1);
  EXPECT_EQ(tracks[1].id, 2);
  // Frames 0, 10, 20 at 0.1 s per frame id: t = 0, 1, 2 s.
  ASSERT_EQ(tracks[0].samples.size(), 3u);
  EXPECT_DOUBLE_EQ(tracks[0].samples[1].t, 1.0);
  EXPECT_DOUBLE_EQ(tracks[0].samples[2].t, 2.0);
  EXPECT_EQ(tracks[0].samples[2].position, Vec2(3.0, 1.0));
  ASSERT_EQ(tracks[1].samples.size(), 2u);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const InstanceResult r = scenario.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    ASSERT_EQ(r.instance.obstacles.size(), 2u);
    // Both tracks start at recording time 0: their first samples.
    EXPECT_EQ(r.instance.obstacles[0]->state().position, Vec2(1.0, 1.0));
    EXPECT_EQ(r.instance.obstacles[1]->state().position, Vec2(8.0, 2.0));
    EXPECT_EQ(r.instance.obstacles[0]->state().radius, 0.2);
  }
}

TEST(ScenarioLoaderRecorded, CountOneReplaysOneTrack) {
  TempDir dir;
  writeFile(dir / "people.txt", kTwoTracks);
  const Scenario scenario =
      loadScenario(writeFile(dir / "s.yaml", recordedScenario("    count: 1\n")));
  EXPECT_EQ(scenario.spec().obstacles[0].count, 1);
  EXPECT_EQ(scenario.recordedTracks(0).size(), 2u);  // all tracks are loaded ...
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const InstanceResult r = scenario.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_EQ(r.instance.obstacles.size(), 1u);  // ... one is replayed
  }
}

TEST(ScenarioLoaderRecorded, CountBeyondTheFilesTracksIsAnError) {
  TempDir dir;
  writeFile(dir / "people.txt", kTwoTracks);
  const fs::path file = writeFile(dir / "s.yaml", recordedScenario("    count: 5\n"));
  EXPECT_EQ(formatErrorOf([&] { loadScenario(file); }),
            file.string() + ": obstacles[0].count: 5 tracks asked for, but the recorded file " +
                (dir.path() / "people.txt").string() + " has 2 (count 0 takes every track)");
}

TEST(ScenarioLoaderRecorded, TransformIsAppliedToTheTracks) {
  TempDir dir;
  writeFile(dir / "people.txt", kTwoTracks);
  const Scenario scenario =
      loadScenario(writeFile(dir / "s.yaml", recordedScenario("",
                                                              "      offset: [10, 0]\n"
                                                              "      rotation_deg: 90\n"
                                                              "      scale: 2\n")));
  // p' = offset + scale * R(90 deg) * p: (1, 1) -> R: (-1, 1) -> x2: (-2, 2) -> +(10, 0): (8, 2).
  const Vec2 p = scenario.recordedTracks(0)[0].samples[0].position;
  EXPECT_NEAR(p.x(), 8.0, 1e-12);
  EXPECT_NEAR(p.y(), 2.0, 1e-12);
  // (8, 3) -> R: (-3, 8) -> x2: (-6, 16) -> +(10, 0): (4, 16).
  const Vec2 q = scenario.recordedTracks(0)[1].samples[1].position;
  EXPECT_NEAR(q.x(), 4.0, 1e-12);
  EXPECT_NEAR(q.y(), 16.0, 1e-12);
}

// --- A generated-map scenario end to end -------------------------------------------------------

TEST(ScenarioLoaderLoad, FixedStartGoalInstantiatesAsWritten) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead +
                                                      "dt: 0.1\n"
                                                      "max_steps: 300\n"
                                                      "start_goal:\n"
                                                      "  mode: fixed\n"
                                                      "  start: [1.5, 1.5, 180]\n"
                                                      "  goal: [8.5, 8.5]\n"
                                                      "obstacles:\n"
                                                      "  - model: linear\n"
                                                      "    count: 2\n"
                                                      "    spawn: {keep_out_m: 0.5}\n"
                                                      "  - model: random_walk\n"
                                                      "    count: 1\n"
                                                      "    spawn: {keep_out_m: 0.5}\n");
  const Scenario scenario = loadScenario(file);
  EXPECT_EQ(scenario.map().grid().width(), 50);  // 10 m at the default 0.2 m/cell
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const InstanceResult r = scenario.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_EQ(r.instance.config.dt, 0.1);
    EXPECT_EQ(r.instance.config.max_steps, 300);
    EXPECT_EQ(r.instance.config.start.x, 1.5);
    EXPECT_EQ(r.instance.config.start.y, 1.5);
    // 180 deg -> pi = 3.141592653589793 rad.
    EXPECT_DOUBLE_EQ(r.instance.config.start.yaw, 3.141592653589793);
    EXPECT_EQ(r.instance.config.goal, Vec2(8.5, 8.5));
    EXPECT_EQ(r.instance.obstacles.size(), 3u);
  }
}

TEST(ScenarioLoaderLoad, SampledStartGoalOnASmallGeneratedMap) {
  TempDir dir;
  const fs::path file = writeFile(dir / "s.yaml", kHead +
                                                      "start_goal: {min_distance_m: 4}\n"
                                                      "obstacles:\n"
                                                      "  - model: waypoints\n"
                                                      "    count: 2\n"
                                                      "    waypoints: [[1, 1], [9, 1], [9, 9]]\n");
  const Scenario scenario = loadScenario(file);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const InstanceResult r = scenario.instantiate(seed);
    ASSERT_TRUE(r.ok()) << r.detail;
    const Vec2 start(r.instance.config.start.x, r.instance.config.start.y);
    EXPECT_GE((r.instance.config.goal - start).norm(), 4.0);
    EXPECT_EQ(r.instance.obstacles.size(), 2u);
  }
}

}  // namespace
}  // namespace ofnav::io

namespace ofnav::io {
namespace {

// `.inf` is how a scenario says "no planning time limit" (PlanLimits documents +inf as none).
TEST(ScenarioLoaderSpec, PlanTimeMayBeInfinite) {
  const fs::path dir = fs::temp_directory_path() / ("ofnav_io_inf_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "s.yaml";
  std::ofstream(file) << "name: t\n"
                         "map: {generator: {kind: random, width_m: 10, height_m: 10, seed: 1}}\n"
                         "planner: {max_time_s: .inf}\n";
  EXPECT_TRUE(std::isinf(parseScenarioSpec(file).plan_limits.max_time_s));
  fs::remove_all(dir);
}

// A broken file that a scenario refers to is named, and so are the scenario and the field.
TEST(ScenarioLoaderErrors, AMissingMapFileNamesTheScenarioTheFieldAndTheMap) {
  const fs::path dir = fs::temp_directory_path() / ("ofnav_io_ref_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "s.yaml";
  std::ofstream(file) << "name: t\nmap: {file: nowhere.yaml}\n";
  try {
    loadScenario(file);
    ADD_FAILURE() << "expected FormatError";
  } catch (const FormatError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file.string() + ": field 'map.file': ", 0), 0u) << m;
    EXPECT_NE(m.find((dir / "nowhere.yaml").string()), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ofnav::io

namespace ofnav::io {
namespace {

TEST(ScenarioLoaderSpec, NeuralOfmpcOverridesAreRead) {
  test::TempDir dir;
  const auto file =
      test::writeFile(dir / "s.yaml",
                      "name: t\n"
                      "map: {generator: {kind: random, width_m: 10, height_m: 10, seed: 1}}\n"
                      "controller:\n"
                      "  neural-ofmpc: {shield_enabled: off,\n"
                      "                 shield: {horizon_steps: 5, static_margin_m: 0.05}}\n");
  const ScenarioSpec s = parseScenarioSpec(file);
  EXPECT_FALSE(s.controller.neural.shield_enabled);
  EXPECT_EQ(s.controller.neural.shield.horizon_steps, 5);
  EXPECT_DOUBLE_EQ(s.controller.neural.shield.static_margin_m, 0.05);
}

TEST(ScenarioLoaderSpec, EveryControllerIsConfiguredUnderItsFactoryName) {
  // DWA, RPP and MPPI (a critic's group included) are read from their tables like OFMPC;
  // keys left out keep the struct's defaults.
  test::TempDir dir;
  const auto file = test::writeFile(
      dir / "s.yaml",
      "name: t\n"
      "map: {generator: {kind: random, width_m: 10, height_m: 10, seed: 1}}\n"
      "controller:\n"
      "  ofmpc: {safe_margin_m: 0.3, braking_check: off}\n"
      "  dwa: {v_samples: 11, w_path: 0.25}\n"
      "  rpp: {desired_linear_vel: 0.5, use_rotate_to_heading: off}\n"
      "  mppi: {batch_size: 500, obstacles: {repulsion_weight: 2.5}, goal: {enabled: off}}\n");
  const ControllerSettings& c = parseScenarioSpec(file).controller;
  EXPECT_DOUBLE_EQ(c.ofmpc.safe_margin_m, 0.3);
  EXPECT_FALSE(c.ofmpc.braking_check);
  EXPECT_EQ(c.dwa.v_samples, 11);
  EXPECT_DOUBLE_EQ(c.dwa.w_path, 0.25);
  EXPECT_EQ(c.dwa.omega_samples, DwaParams{}.omega_samples);
  EXPECT_DOUBLE_EQ(c.rpp.desired_linear_vel, 0.5);
  EXPECT_FALSE(c.rpp.use_rotate_to_heading);
  EXPECT_EQ(c.mppi.batch_size, 500);
  EXPECT_DOUBLE_EQ(c.mppi.obstacles.repulsion_weight, 2.5);
  EXPECT_DOUBLE_EQ(c.mppi.obstacles.critical_weight, MppiParams{}.obstacles.critical_weight);
  EXPECT_FALSE(c.mppi.goal.enabled);
  EXPECT_TRUE(c.mppi.path_follow.enabled);
}

}  // namespace
}  // namespace ofnav::io
