# The module layering, checked: `cmake -DROOT=<tree> -P cmake/check_layers.cmake`.
#
# Every folder under include/ofnav/ and src/ is a module with a layer below. A file may include
# `ofnav/<module>/...` only from its own module or from a module of a strictly lower layer, so
# modules of one layer never include each other and no include points upward: there can be no
# cycle. A folder with no layer is an error too, so a new module has to be placed. Exits with a
# message naming each offending file, line and include.
set(OFNAV_LAYERS
  "common=0" "geometry=0" "random=0"  # vocabulary: validation, Vec2/Pose2, the seeded RNG
  "map=1"                             # occupancy grids, distance fields, generators
  "planning=2"                        # global planners and their registry
  "world=3" "ompl=3"                  # robot and obstacle models; OMPL's planner adapter
  "control=4"                         # local controllers (Neural-OFMPC and its network too)
  "learning=5" "sim=5"                # the hybrid expert and samples; episodes and recovery
  "scenario=6"                        # seeded episodes from a scenario specification
  "eval=7" "train=7"                  # the evaluation harness; libtorch training
  "io=8"                              # file formats
  "plot=9" "replay=9"                 # figures (write files through io); the replay page
)

if(NOT DEFINED ROOT)
  message(FATAL_ERROR "check_layers: pass -DROOT=<source tree>")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)
foreach(entry IN LISTS OFNAV_LAYERS)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 rank)
  set(layer_${name} ${rank})
endforeach()

file(GLOB_RECURSE sources RELATIVE "${ROOT}"
     "${ROOT}/include/ofnav/*.hpp" "${ROOT}/src/*.hpp" "${ROOT}/src/*.cpp")
set(errors "")
set(checked 0)
foreach(rel IN LISTS sources)
  if(rel MATCHES "^(include/ofnav|src)/([^/]+)/")
    set(module "${CMAKE_MATCH_2}")
  else()
    string(APPEND errors "  ${rel}: not inside a module folder\n")
    continue()
  endif()
  if(NOT DEFINED layer_${module})
    string(APPEND errors "  ${rel}: module '${module}' has no layer in cmake/check_layers.cmake\n")
    continue()
  endif()
  file(STRINGS "${ROOT}/${rel}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]ofnav/")
  foreach(line IN LISTS lines)
    math(EXPR checked "${checked} + 1")
    string(REGEX MATCH "ofnav/([^/\">]+)/" _ "${line}")
    set(target "${CMAKE_MATCH_1}")
    if(target STREQUAL "" OR target STREQUAL module)
      continue()
    endif()
    if(NOT DEFINED layer_${target})
      string(APPEND errors "  ${rel}: '${line}' names module '${target}', which has no layer\n")
    elseif(NOT layer_${target} LESS layer_${module})
      string(APPEND errors "  ${rel}: '${line}': ${module} (layer ${layer_${module}}) may not "
                           "include ${target} (layer ${layer_${target}})\n")
    endif()
  endforeach()
endforeach()

list(LENGTH sources files)
if(NOT errors STREQUAL "")
  message(FATAL_ERROR "check_layers: includes that break the layering:\n${errors}")
endif()
message(STATUS "check_layers: ${files} files, ${checked} ofnav includes, none upward")
