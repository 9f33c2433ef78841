find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests: link only ofnav::core (std + Eigen), so they also build under OFNAV_SANITIZE.
file(GLOB OFNAV_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp)
add_executable(ofnav_core_tests ${OFNAV_CORE_TEST_SOURCES})
target_link_libraries(ofnav_core_tests PRIVATE ofnav::core GTest::gtest GTest::gtest_main)
target_include_directories(ofnav_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # shared suites
gtest_discover_tests(ofnav_core_tests DISCOVERY_TIMEOUT 120)

# The OMPL adapter (rrt-star), with its instance of the planner conformance suite.
if(OFNAV_HAVE_OMPL)
  file(GLOB OFNAV_OMPL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ompl/*.cpp)
  add_executable(ofnav_ompl_tests ${OFNAV_OMPL_TEST_SOURCES})
  target_link_libraries(ofnav_ompl_tests PRIVATE ofnav::ompl ofnav::core GTest::gtest GTest::gtest_main)
  target_include_directories(ofnav_ompl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(ofnav_ompl_tests DISCOVERY_TIMEOUT 120)
endif()

if(OFNAV_BUILD_APPS)
  file(GLOB OFNAV_IO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
  add_executable(ofnav_io_tests ${OFNAV_IO_TEST_SOURCES})
  target_link_libraries(ofnav_io_tests PRIVATE ofnav::io ofnav::core yaml-cpp GTest::gmock GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofnav_io_tests PRIVATE
    OFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(ofnav_io_tests DISCOVERY_TIMEOUT 120)

  file(GLOB OFNAV_PLOT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot/*.cpp)
  add_executable(ofnav_plot_tests ${OFNAV_PLOT_TEST_SOURCES})
  target_link_libraries(ofnav_plot_tests PRIVATE ofnav::plot ofnav::core PkgConfig::CAIRO GTest::gtest GTest::gtest_main)
  gtest_discover_tests(ofnav_plot_tests DISCOVERY_TIMEOUT 120)

  file(GLOB OFNAV_REPLAY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/replay/*.cpp)
  add_executable(ofnav_replay_tests ${OFNAV_REPLAY_TEST_SOURCES})
  target_link_libraries(ofnav_replay_tests PRIVATE ofnav::replay ofnav::core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  gtest_discover_tests(ofnav_replay_tests DISCOVERY_TIMEOUT 120)

  file(GLOB OFNAV_EVAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp)
  add_executable(ofnav_eval_tests ${OFNAV_EVAL_TEST_SOURCES})
  target_link_libraries(ofnav_eval_tests PRIVATE ofnav::eval ofnav::io ofnav::core nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofnav_eval_tests PRIVATE OFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(ofnav_eval_tests DISCOVERY_TIMEOUT 120)

  if(OFNAV_HAVE_TORCH)
    file(GLOB OFNAV_TRAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/train/*.cpp)
    add_executable(ofnav_train_tests ${OFNAV_TRAIN_TEST_SOURCES})
    target_link_libraries(ofnav_train_tests PRIVATE ofnav::train ofnav::io ofnav::core GTest::gtest GTest::gtest_main)
    target_compile_definitions(ofnav_train_tests PRIVATE OFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(ofnav_train_tests DISCOVERY_TIMEOUT 120)
  endif()

  file(GLOB OFNAV_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
  add_executable(ofnav_cli_tests ${OFNAV_CLI_TEST_SOURCES})
  target_link_libraries(ofnav_cli_tests PRIVATE ofnav::core ofnav::io nlohmann_json::nlohmann_json GTest::gmock GTest::gtest GTest::gtest_main)
  target_compile_definitions(ofnav_cli_tests PRIVATE
    OFNAV_CLI="$<TARGET_FILE:ofnav>"
    OFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(ofnav_cli_tests ofnav)
  if(OFNAV_HAVE_TORCH)
    target_compile_definitions(ofnav_cli_tests PRIVATE OFNAV_HAVE_TORCH=1)
  endif()
  if(OFNAV_HAVE_OMPL)
    target_compile_definitions(ofnav_cli_tests PRIVATE OFNAV_HAVE_OMPL=1)
    target_compile_definitions(ofnav_eval_tests PRIVATE OFNAV_HAVE_OMPL=1)
    target_link_libraries(ofnav_eval_tests PRIVATE ofnav::ompl)
  endif()
  gtest_discover_tests(ofnav_cli_tests DISCOVERY_TIMEOUT 120)

  # The replay page in a real browser: Debian's chromium, headless, through chromium-driver and
  # python3-selenium (web/tests; scripts/install-deps.sh installs them). Not in the sanitizer
  # builds: the page is the same, and the browser would only run twice.
  find_program(OFNAV_SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(OFNAV_SYSTEM_PYTHON3 AND NOT OFNAV_SANITIZE)
    add_test(NAME web.replay
      COMMAND ${OFNAV_SYSTEM_PYTHON3} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/web/tests)
    set_tests_properties(web.replay PROPERTIES
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;OFNAV_CLI=$<TARGET_FILE:ofnav>;OFNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      TIMEOUT 600)
  endif()

  # A real Slurm job array (tests/slurm): the local single-node cluster of
  # scripts/slurm/local-cluster.sh (root, slurm-wlm and munge from scripts/install-deps.sh), a
  # 4-task sharded `ofnav compare` and its merge against the unsharded command. Alone: it
  # starts daemons on fixed ports and uses every core. Not in the sanitizer builds: Slurm only
  # runs the same binary there.
  if(NOT OFNAV_SANITIZE)
    add_test(NAME slurm.array
      COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/test_slurm_array.sh $<TARGET_FILE:ofnav>
              ${PROJECT_SOURCE_DIR})
    set_tests_properties(slurm.array PROPERTIES RUN_SERIAL TRUE TIMEOUT 1200 LABELS slurm)
  endif()
endif()

# Packaging: install into a scratch prefix, then configure and build a consumer that does
# find_package(ofnav) and links ofnav::core.
if(OFNAV_INSTALL)
  add_test(NAME package.find_package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DOFNAV_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
      -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
      "-DPYTHON_EXECUTABLE=$<$<BOOL:${OFNAV_HAVE_PYTHON}>:${Python_EXECUTABLE}>"
      -DPYTHON_INSTALL_DIR=${OFNAV_PYTHON_INSTALL_DIR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
endif()

# The module layering (cmake/check_layers.cmake): no include points upward, so no module cycle.
# The two fixtures prove the check refuses an upward include and a module with no layer.
add_test(NAME layers.no_upward_includes
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layers.refuses_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/upward
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.refuses_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "map \\(layer 1\\) may not include control \\(layer 4\\)")
add_test(NAME layers.refuses_a_module_without_a_layer
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/unplaced
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.refuses_a_module_without_a_layer PROPERTIES
  PASS_REGULAR_EXPRESSION "module 'gadgets' has no layer")
