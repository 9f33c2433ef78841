find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only Boost Graph Library, for the A* comparison
file(GLOB OFNAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The large-map benchmarks read the bundled office map (ofnav::io, with the apps).
if(NOT TARGET ofnav_io)
  list(REMOVE_ITEM OFNAV_BENCH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bench_large_maps.cpp)
endif()
add_executable(ofnav_bench ${OFNAV_BENCH_SOURCES})
target_link_libraries(ofnav_bench PRIVATE ofnav::core benchmark::benchmark benchmark::benchmark_main Boost::headers)
if(TARGET ofnav_io)
  target_link_libraries(ofnav_bench PRIVATE ofnav::io)
endif()
if(TARGET ofnav_ompl)  # rrt-star beside the grid planners
  target_link_libraries(ofnav_bench PRIVATE ofnav::ompl)
  target_compile_definitions(ofnav_bench PRIVATE OFNAV_BENCH_HAS_OMPL=1)
endif()
target_compile_definitions(ofnav_bench PRIVATE OFNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ofnav_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
