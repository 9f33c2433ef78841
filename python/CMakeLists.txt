# The Python module: ofnav._core (pybind11) inside the pure-Python package python/ofnav/.
# The package is assembled in ${PROJECT_BINARY_DIR}/python/ofnav, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import ofnav"
# works from the build tree, and is installed by `cmake --install` into
# <prefix>/lib/python3/dist-packages/ofnav (OFNAV_PYTHON_INSTALL_DIR).
pybind11_add_module(ofnav_python MODULE NO_EXTRAS
  src/module.cpp
  src/errors.cpp
  src/arrays.cpp
  src/maps.cpp
  src/planning.cpp
  src/control.cpp
  src/scenarios.cpp
  src/session.cpp
)
set(OFNAV_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/ofnav)
set_target_properties(ofnav_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${OFNAV_PYTHON_PACKAGE_DIR})
target_link_libraries(ofnav_python PRIVATE ofnav_core ofnav_io ofnav_eval)
target_compile_options(ofnav_python PRIVATE -Wall -Wextra)
if(OFNAV_HAVE_OMPL)
  target_link_libraries(ofnav_python PRIVATE ofnav_ompl)
  target_compile_definitions(ofnav_python PRIVATE OFNAV_HAVE_OMPL=1)
endif()

# The pure-Python files, the type stubs of _core (_core.pyi, from mypy's stubgen: regenerate with
# `PYTHONPATH=build/python stubgen -m ofnav._core -o python`; a test checks it is current) and
# the shipped model, copied next to the module at build time.
file(GLOB OFNAV_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ofnav/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/ofnav/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/ofnav/py.typed)
set(OFNAV_PYTHON_COPIES "")
foreach(src IN LISTS OFNAV_PYTHON_SOURCES)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${OFNAV_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${OFNAV_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${src} VERBATIM)
  list(APPEND OFNAV_PYTHON_COPIES ${OFNAV_PYTHON_PACKAGE_DIR}/${name})
endforeach()
set(OFNAV_PYTHON_MODEL ${PROJECT_SOURCE_DIR}/models/neural_ofmpc.ofnn)
add_custom_command(OUTPUT ${OFNAV_PYTHON_PACKAGE_DIR}/models/neural_ofmpc.ofnn
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OFNAV_PYTHON_MODEL}
          ${OFNAV_PYTHON_PACKAGE_DIR}/models/neural_ofmpc.ofnn
  DEPENDS ${OFNAV_PYTHON_MODEL} VERBATIM)
add_custom_target(ofnav_python_package ALL
  DEPENDS ${OFNAV_PYTHON_COPIES} ${OFNAV_PYTHON_PACKAGE_DIR}/models/neural_ofmpc.ofnn)
add_dependencies(ofnav_python ofnav_python_package)

if(OFNAV_INSTALL)
  install(TARGETS ofnav_python LIBRARY DESTINATION ${OFNAV_PYTHON_INSTALL_DIR}/ofnav)
  install(FILES ${OFNAV_PYTHON_SOURCES} DESTINATION ${OFNAV_PYTHON_INSTALL_DIR}/ofnav)
  install(FILES ${OFNAV_PYTHON_MODEL} DESTINATION ${OFNAV_PYTHON_INSTALL_DIR}/ofnav/models)
endif()

if(OFNAV_BUILD_TESTS)
  # pytest over python/tests (the examples included), against this build's module and CLI. The
  # tests marked `serial` measure that two threads run faster than one: they run alone.
  set(OFNAV_PYTEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;OFNAV_CLI=$<TARGET_FILE:ofnav>;OFNAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -m "not serial"
            ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  add_test(NAME python.pytest_serial
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -m serial
            ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest python.pytest_serial PROPERTIES
    ENVIRONMENT "${OFNAV_PYTEST_ENV}" TIMEOUT 900)
  set_tests_properties(python.pytest_serial PROPERTIES RUN_SERIAL TRUE)
endif()
