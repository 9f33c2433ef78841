# libFuzzer harnesses, one per input format (docs/robustness.md). Configured with OFNAV_FUZZ=ON
# and clang; scripts/fuzz.sh builds and runs them. Every library they link is built with
# -fsanitize=fuzzer-no-link,address,undefined (the top-level CMakeLists.txt), so the fuzzer sees
# the parsers' coverage and the sanitizers their mistakes.
set(OFNAV_FUZZ_TARGETS
  ros_map_yaml ros_map_pgm ros_map_png moving_ai_map moving_ai_scen scenario
  recorded_trajectories model_file training_config shard_records)
add_custom_target(fuzzers)
foreach(target IN LISTS OFNAV_FUZZ_TARGETS)
  if(target MATCHES "^ros_map_(pgm|png)$")
    # One harness for both image formats: the fuzzed bytes are map.pgm or map.png.
    add_executable(fuzz_${target} ros_map_image.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE OFNAV_FUZZ_IMAGE="${CMAKE_MATCH_1}")
  else()
    add_executable(fuzz_${target} ${target}.cpp)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE ofnav_io)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers fuzz_${target})
endforeach()
