# The `droidlet` Python module (pybind11). Built into ${PROJECT_BINARY_DIR}/python so that
# `PYTHONPATH=build/python python3 -c "import droidlet"` works from the build tree (the
# launcher's `./droidlet python` sets exactly that path).
file(GLOB DROIDLET_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(droidlet_python MODULE ${DROIDLET_PY_SOURCES})
set_target_properties(droidlet_python PROPERTIES
  OUTPUT_NAME droidlet
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python
  # Find libdroidlet next to the module in the build tree and under lib/ once installed.
  BUILD_RPATH "${PROJECT_BINARY_DIR}/lib"
  # Installed in <prefix>/lib/python3/dist-packages: libdroidlet is in <prefix>/<libdir>.
  INSTALL_RPATH "$ORIGIN/../../../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")
target_include_directories(droidlet_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The module offers every part of the library, so it links the core and every component.
target_link_libraries(droidlet_python PRIVATE droidlet ${DROIDLET_COMPONENT_TARGETS})
droidlet_set_warnings(droidlet_python)

if(DROIDLET_INSTALL)
  set(DROIDLET_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
      "Where `make install` puts the droidlet Python module (relative to the prefix)")
  install(TARGETS droidlet_python LIBRARY DESTINATION ${DROIDLET_PYTHON_INSTALL_DIR})
endif()

if(DROIDLET_BUILD_TESTS)
  add_test(NAME python_bindings
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_bindings PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endif()

if(DROIDLET_BUILD_TESTS AND DROIDLET_BUILD_EXAMPLES)
  add_test(NAME python_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/agent_with_python_parts.py)
  set_tests_properties(python_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
    PASS_REGULAR_EXPRESSION "red chairs in memory: [1-9]")
endif()

if(DROIDLET_BUILD_TESTS AND DROIDLET_BUILD_EXAMPLES)
  add_test(NAME python_body_example
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/python_body.py)
  set_tests_properties(python_body_example PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1"
    PASS_REGULAR_EXPRESSION "body commands:.*turn \\+90 degrees.*grasp at.*open the gripper"
    FAIL_REGULAR_EXPRESSION "errors:|Traceback")
endif()
