cmake_minimum_required(VERSION 3.25)
project(ofnav VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Safe, fast navigation among moving obstacles: Improved A* + (Neural-)OFMPC")

# Like fmt: tests, tools and install rules default on only when ofnav is the top-level project.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" OFNAV_IS_TOP_LEVEL)
option(OFNAV_BUILD_TESTS "Build the GoogleTest suite" ${OFNAV_IS_TOP_LEVEL})
option(OFNAV_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${OFNAV_IS_TOP_LEVEL})
option(OFNAV_BUILD_APPS "Build the adapters (io, plot) and the ofnav CLI" ON)
option(OFNAV_INSTALL "Generate install rules" ${OFNAV_IS_TOP_LEVEL})
option(OFNAV_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(OFNAV_WITH_TORCH "Build Neural-OFMPC training (ofnav train) when libtorch is found" ON)
option(OFNAV_WITH_OMPL "Build the rrt-star planner (ofnav::ompl: OMPL's RRT*) if OMPL is found" ON)
option(OFNAV_FUZZ "Build the libFuzzer harnesses under fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(OFNAV_WITH_PYTHON "Build the Python module ofnav._core (python/) when pybind11 is found" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(OFNAV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OFNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OFNAV_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  if(NOT OFNAV_BUILD_APPS)
    message(FATAL_ERROR "OFNAV_FUZZ needs OFNAV_BUILD_APPS: the harnesses fuzz ofnav::io")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The Python module (python/) links the static libraries into a shared object, so they are
# compiled as position-independent code when it is built. -fno-semantic-interposition keeps
# GCC's inlining what it is without -fPIC (the libraries are never interposed), so the CLI's
# results do not depend on whether the module is built.
set(OFNAV_HAVE_PYTHON OFF)
if(OFNAV_WITH_PYTHON AND OFNAV_BUILD_APPS AND NOT OFNAV_SANITIZE AND NOT OFNAV_FUZZ)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    # Debian's interpreter, the one python3-numpy and python3-pytest are installed for.
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(pybind11_FOUND)
    set(OFNAV_HAVE_PYTHON ON)
    set(OFNAV_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
        "Where `cmake --install` puts the ofnav Python package (relative to the prefix)")
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)
    message(STATUS "ofnav: pybind11 ${pybind11_VERSION} and Python ${Python_VERSION} found, "
                   "building the Python module")
  else()
    message(STATUS "ofnav: pybind11 or the Python headers not found, the Python module is "
                   "disabled (apt install pybind11-dev python3-dev python3-numpy)")
  endif()
endif()

# ---------------------------------------------------------------------------
# ofnav::core — framework-free: std + Eigen only.
# ---------------------------------------------------------------------------
add_library(ofnav_core
  src/common/validation.cpp
  src/random/rng.cpp
  src/map/occupancy_grid.cpp
  src/map/distance_field.cpp
  src/map/map_generators.cpp
  src/planning/planning_map.cpp
  src/planning/landmarks.cpp
  src/planning/safety_distance_matrix.cpp
  src/planning/grid_astar.cpp
  src/planning/key_turning_nodes.cpp
  src/planning/path_utils.cpp
  src/planning/path_metrics.cpp
  src/planning/planner_factory.cpp
  src/planning/theta_star.cpp
  src/planning/rrt_star_options.cpp
  src/world/unicycle.cpp
  src/world/dynamic_obstacles.cpp
  src/world/recorded_trajectories.cpp
  src/sim/episode.cpp
  src/sim/recovery.cpp
  src/world/sampling.cpp
  src/world/obstacle_future.cpp
  src/control/reference_path.cpp
  src/control/ofmpc.cpp
  src/control/controller.cpp
  src/control/controller_factory.cpp
  src/control/safety_shield.cpp
  src/control/neural_ofmpc.cpp
  src/control/dwa.cpp
  src/control/regulated_pure_pursuit.cpp
  src/control/mppi_critics.cpp
  src/control/mppi.cpp
  src/control/oracle.cpp
  src/control/evasion.cpp
  src/control/ofnav_mpc.cpp
  src/control/features.cpp
  src/control/residual_mlp.cpp
  src/learning/hybrid_expert.cpp
  src/learning/dataset.cpp
  src/learning/learning_config.cpp
  src/scenario/scenario.cpp
)
add_library(ofnav::core ALIAS ofnav_core)
set_target_properties(ofnav_core PROPERTIES EXPORT_NAME core OUTPUT_NAME ofnav_core)
target_include_directories(ofnav_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ofnav_core PUBLIC Eigen3::Eigen)
target_compile_features(ofnav_core PUBLIC cxx_std_20)
target_compile_options(ofnav_core PRIVATE -Wall -Wextra -Wpedantic)

# ofnav::ompl — the rrt-star planner on OMPL's RRT* (optional, like libtorch; core stays
# framework-free and learns of rrt-star only through ofnav::ompl::registerPlanners()). OMPL is
# used rather than a hand-written RRT* because it is the reference implementation (the one
# MoveIt plans with), tested by its authors, with its path simplifier. OMPL 1.5's CMake config
# sets variables (OMPL_INCLUDE_DIR, OMPL_LIBRARIES, which name Boost serialization/filesystem/
# system and ODE), not a target; its ompl.pc is not used because it forces -std=c++14. The public
# header hides every OMPL type, so OMPL is linked PRIVATE.
set(OFNAV_HAVE_OMPL OFF)
if(OFNAV_WITH_OMPL)
  find_package(ompl QUIET)
  if(ompl_FOUND OR OMPL_FOUND)
    set(OFNAV_HAVE_OMPL ON)
    add_library(ofnav_ompl src/ompl/rrt_star.cpp)
    add_library(ofnav::ompl ALIAS ofnav_ompl)
    set_target_properties(ofnav_ompl PROPERTIES EXPORT_NAME ompl OUTPUT_NAME ofnav_ompl)
    target_include_directories(ofnav_ompl SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
    target_link_libraries(ofnav_ompl PUBLIC ofnav_core PRIVATE ${OMPL_LIBRARIES})
    target_compile_options(ofnav_ompl PRIVATE -Wall -Wextra)
    message(STATUS "ofnav: OMPL ${OMPL_VERSION} found, building the rrt-star planner (ofnav::ompl)")
  else()
    message(STATUS "ofnav: OMPL not found, the rrt-star planner is disabled "
                   "(apt install libompl-dev)")
  endif()
endif()

if(OFNAV_BUILD_APPS)
  find_package(PkgConfig REQUIRED)
  find_package(yaml-cpp REQUIRED)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(CLI11 REQUIRED)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

  # ofnav::io — file formats (ROS map_server YAML + PGM/PNG, Moving AI .map/.scen).
  add_library(ofnav_io
    src/io/format_error.cpp
    src/io/file_text.cpp
    src/io/yaml_util.cpp
    src/io/yaml_layers.cpp
    src/io/scenario_loader.cpp
    src/io/model_file.cpp
    src/io/training_config.cpp
    src/io/pgm.cpp
    src/io/ros_map.cpp
    src/io/moving_ai.cpp
    src/io/atomic_file.cpp
    src/io/output_folder.cpp
    src/io/map_loader.cpp
    src/io/recorded_trajectories.cpp
    src/io/evaluation_shard.cpp
  )
  add_library(ofnav::io ALIAS ofnav_io)
  # ofnav_eval: the shard files of a partial evaluation (io/evaluation_shard.hpp).
  target_link_libraries(ofnav_io PUBLIC ofnav_core ofnav_eval
                        PRIVATE yaml-cpp fmt::fmt PkgConfig::STB nlohmann_json::nlohmann_json)
  target_compile_options(ofnav_io PRIVATE -Wall -Wextra)

  # ofnav::eval — the evaluation harness (parallel seeded runs on TBB, Table I reports).
  find_package(TBB REQUIRED)
  add_library(ofnav_eval
    src/eval/statistics.cpp
    src/eval/evaluation.cpp
    src/eval/report.cpp
    src/eval/barn_score.cpp
  )
  add_library(ofnav::eval ALIAS ofnav_eval)
  target_link_libraries(ofnav_eval PUBLIC ofnav_core PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
  target_compile_options(ofnav_eval PRIVATE -Wall -Wextra)

  # ofnav::train — Neural-OFMPC training on libtorch (optional: only `ofnav train` needs it;
  # inference is in ofnav::core). Only src/train/torch_trainer.cpp includes torch.
  set(OFNAV_HAVE_TORCH OFF)
  if(OFNAV_WITH_TORCH)
    find_package(Torch QUIET)
    if(Torch_FOUND)
      set(OFNAV_HAVE_TORCH ON)
      add_library(ofnav_train
        src/train/torch_trainer.cpp
        src/train/learning_loop.cpp
        src/train/kernels.cpp
      )
      add_library(ofnav::train ALIAS ofnav_train)
      target_link_libraries(ofnav_train PUBLIC ofnav_core PRIVATE ${TORCH_LIBRARIES})
      target_compile_options(ofnav_train PRIVATE -Wall -Wextra)
      message(STATUS "ofnav: libtorch found, building ofnav train")
    else()
      message(STATUS "ofnav: libtorch not found, ofnav train is disabled (apt install libtorch-dev)")
    endif()
  endif()

  # ofnav::plot — cairo figures.
  add_library(ofnav_plot
    src/plot/figure_common.cpp
    src/plot/line_chart.cpp
    src/plot/path_figure.cpp
    src/plot/episode_figure.cpp
    src/plot/comparison_figure.cpp
  )
  add_library(ofnav::plot ALIAS ofnav_plot)
  target_link_libraries(ofnav_plot PUBLIC ofnav_core PRIVATE ofnav_io PkgConfig::CAIRO fmt::fmt)
  target_compile_options(ofnav_plot PRIVATE -Wall -Wextra)

  # ofnav::replay — the episode replay page: web/replay.html compiled in as a string (re-run
  # when the page changes), with the episode's data inlined by replayHtml().
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/replay.html)
  file(READ ${PROJECT_SOURCE_DIR}/web/replay.html OFNAV_REPLAY_TEMPLATE)
  configure_file(src/replay/page_template.cpp.in
                 ${PROJECT_BINARY_DIR}/generated/replay/page_template.cpp @ONLY)
  add_library(ofnav_replay src/replay/replay.cpp
              ${PROJECT_BINARY_DIR}/generated/replay/page_template.cpp)
  add_library(ofnav::replay ALIAS ofnav_replay)
  target_include_directories(ofnav_replay PRIVATE ${PROJECT_SOURCE_DIR}/src/replay)
  target_link_libraries(ofnav_replay PUBLIC ofnav_core PRIVATE nlohmann_json::nlohmann_json)
  target_compile_options(ofnav_replay PRIVATE -Wall -Wextra)

  # The CLI.
  add_executable(ofnav
    apps/ofnav/main.cpp
    apps/ofnav/cli_common.cpp
    apps/ofnav/command_map.cpp
    apps/ofnav/command_plan.cpp
    apps/ofnav/command_run.cpp
    apps/ofnav/command_train.cpp
    apps/ofnav/command_reproduce.cpp
    apps/ofnav/command_compare.cpp
    apps/ofnav/command_params.cpp
    apps/ofnav/command_merge.cpp
    apps/ofnav/shard_study.cpp
  )
  target_link_libraries(ofnav PRIVATE ofnav_core ofnav_io ofnav_eval ofnav_plot ofnav_replay CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
  # The commit the reports name (configure time; "unknown" outside a git checkout).
  execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE OFNAV_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _git_result)
  if(NOT _git_result EQUAL 0 OR OFNAV_GIT_COMMIT STREQUAL "")
    set(OFNAV_GIT_COMMIT unknown)
  endif()
  set_source_files_properties(apps/ofnav/cli_common.cpp
    PROPERTIES COMPILE_DEFINITIONS OFNAV_GIT_COMMIT="${OFNAV_GIT_COMMIT}")
  if(OFNAV_HAVE_TORCH)
    target_link_libraries(ofnav PRIVATE ofnav_train)
    target_compile_definitions(ofnav PRIVATE OFNAV_HAVE_TORCH=1)
  endif()
  if(OFNAV_HAVE_OMPL)
    target_link_libraries(ofnav PRIVATE ofnav_ompl)
    target_compile_definitions(ofnav PRIVATE OFNAV_HAVE_OMPL=1)
  endif()
  target_compile_options(ofnav PRIVATE -Wall -Wextra)
  set_target_properties(ofnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

  # Studies behind the documented parameter choices (docs/experiments/).
  add_executable(ofnav_sdm_study apps/studies/sdm_mode_study.cpp)
  target_link_libraries(ofnav_sdm_study PRIVATE ofnav_core ofnav_io fmt::fmt)
  set_target_properties(ofnav_sdm_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_executable(ofnav_mppi_study apps/studies/mppi_study.cpp)
  target_link_libraries(ofnav_mppi_study PRIVATE ofnav_core)
  set_target_properties(ofnav_mppi_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  add_executable(ofnav_expert_study apps/studies/expert_study.cpp)
  target_link_libraries(ofnav_expert_study PRIVATE ofnav_core ofnav_io TBB::tbb CLI11::CLI11)
  target_compile_options(ofnav_expert_study PRIVATE -Wall -Wextra)
  set_target_properties(ofnav_expert_study PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

if(OFNAV_FUZZ)
  add_subdirectory(fuzz)
endif()

if(OFNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OFNAV_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# After enable_testing(): python/ adds the pytest suite to CTest.
if(OFNAV_HAVE_PYTHON)
  add_subdirectory(python)
endif()

if(OFNAV_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS ofnav_core EXPORT ofnavTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ofnav DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp"
          # Only ofnav::core is installed, so only its headers: the adapters' (and training's)
          # libraries are not (tests/package checks that every installed header's includes are
          # installed too).
          PATTERN "io" EXCLUDE PATTERN "plot" EXCLUDE PATTERN "eval" EXCLUDE
          PATTERN "ompl" EXCLUDE PATTERN "train" EXCLUDE PATTERN "replay" EXCLUDE)
  install(EXPORT ofnavTargets NAMESPACE ofnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ofnav)
  configure_package_config_file(cmake/ofnavConfig.cmake.in
    ${PROJECT_BINARY_DIR}/ofnavConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ofnav)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/ofnavConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/ofnavConfig.cmake ${PROJECT_BINARY_DIR}/ofnavConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ofnav)
  if(OFNAV_BUILD_APPS)
    install(TARGETS ofnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
