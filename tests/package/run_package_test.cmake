# Installs the already-built ofnav into a scratch prefix and builds + runs a find_package consumer.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${OFNAV_BINARY_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif()
# Install what is built, and only that: every ofnav header an installed header includes is
# installed too, and no header of a library that is not installed (io, plot, eval, ompl, train, replay).
file(GLOB_RECURSE installed RELATIVE ${WORK_DIR}/prefix/include ${WORK_DIR}/prefix/include/ofnav/*.hpp)
list(LENGTH installed count)
if(count EQUAL 0)
  message(FATAL_ERROR "no headers were installed")
endif()
foreach(h IN LISTS installed)
  if(h MATCHES "^ofnav/(io|plot|eval|ompl|train|replay)/")
    message(FATAL_ERROR "installed ${h}, but its library is not installed")
  endif()
  file(STRINGS ${WORK_DIR}/prefix/include/${h} lines REGEX "#include [\"<]ofnav/")
  foreach(line IN LISTS lines)
    string(REGEX MATCH "ofnav/[^\">]+" inc "${line}")
    if(NOT EXISTS ${WORK_DIR}/prefix/include/${inc})
      message(FATAL_ERROR "${h} includes ${inc}, which is not installed")
    endif()
  endforeach()
endforeach()
message(STATUS "installed ${count} headers, each with its includes")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build
                        -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/build RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed: ${rc}")
endif()
execute_process(COMMAND ${WORK_DIR}/build/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "consumer: ${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed: ${rc}")
endif()

# The Python package, when built: importable from the prefix alone (outside the source and build
# trees), with its shipped model.
if(PYTHON_EXECUTABLE)
  set(site ${WORK_DIR}/prefix/${PYTHON_INSTALL_DIR})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
                          ${PYTHON_EXECUTABLE} -c
                          "import ofnav; assert ofnav.__file__.startswith('${site}'), ofnav.__file__; print(ofnav.load_model(ofnav.default_model_path()), len(ofnav.planner_names()))"
                  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  message(STATUS "python: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "importing the installed Python package failed: ${err}")
  endif()
endif()
