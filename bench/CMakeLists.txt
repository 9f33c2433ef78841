find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only Boost Graph Library, for the A* comparison
file(GLOB OFNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ofnav_bench ${OFNAV_BENCH_SOURCES})
target_link_libraries(ofnav_bench PRIVATE ofnav::core benchmark::benchmark benchmark::benchmark_main Boost::headers)
set_target_properties(ofnav_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
