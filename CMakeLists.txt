cmake_minimum_required(VERSION 3.21)
project(droidlet VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "C++20 SDK for modular, heterogeneous, multi-modal agents")

# Options default to "on" only when droidlet is the top-level project, so a parent project
# that add_subdirectory()s it does not build our tests.
option(DROIDLET_BUILD_TESTS "Build droidlet's tests" ${PROJECT_IS_TOP_LEVEL})
option(DROIDLET_BUILD_EXAMPLES "Build the example agents and tutorials" ${PROJECT_IS_TOP_LEVEL})
option(DROIDLET_BUILD_CLI "Build the droidlet command-line program" ${PROJECT_IS_TOP_LEVEL})
option(DROIDLET_INSTALL "Generate install rules" ON)

# Python bindings: on by default when Python 3 development files and pybind11 are found. Prefer
# the system interpreter (Debian's, which has python3-pytest and numpy) over a PATH one.
set(Python3_FIND_UNVERSIONED_NAMES FIRST)
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the bindings are built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(DROIDLET_PYTHON_DEFAULT ON)
else()
  set(DROIDLET_PYTHON_DEFAULT OFF)
endif()
option(DROIDLET_BUILD_PYTHON "Build the droidlet Python module (pybind11)" ${DROIDLET_PYTHON_DEFAULT})
option(BUILD_SHARED_LIBS "Build droidlet as a shared library" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(DroidletDependencies)
include(DroidletWarnings)

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/droidlet/core/version.hpp @ONLY)

# ---------------------------------------------------------------------------------------------
# The library: every module's sources under src/<module>/ (src/cli is the command-line program,
# src/testing the installed test kit).
file(GLOB_RECURSE DROIDLET_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
list(FILTER DROIDLET_LIB_SOURCES EXCLUDE REGEX "/src/(cli|testing|transport)/")
# The dashboard's web page (src/dashboard/web/) is compiled into the library as one generated file.
file(GLOB_RECURSE DROIDLET_WEB_ASSETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dashboard/web/*)
set(DROIDLET_WEB_CPP ${PROJECT_BINARY_DIR}/generated/dashboard_web_assets.cpp)
add_custom_command(OUTPUT ${DROIDLET_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${PROJECT_SOURCE_DIR}/src/dashboard/web -DOUT=${DROIDLET_WEB_CPP}
          -P ${PROJECT_SOURCE_DIR}/src/dashboard/embed_web.cmake
  DEPENDS ${DROIDLET_WEB_ASSETS} ${PROJECT_SOURCE_DIR}/src/dashboard/embed_web.cmake
  COMMENT "Embedding the dashboard's web assets")
add_library(droidlet ${DROIDLET_LIB_SOURCES} ${DROIDLET_WEB_CPP})
add_library(droidlet::droidlet ALIAS droidlet)
target_include_directories(droidlet
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(droidlet PUBLIC cxx_std_20)
target_link_libraries(droidlet
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE SQLite::SQLite3 Threads::Threads ${DROIDLET_PRIVATE_LIBS} ${CMAKE_DL_LIBS})
droidlet_source_dir_define(${DROIDLET_LIB_SOURCES})
set_target_properties(droidlet PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
droidlet_set_warnings(droidlet)
droidlet_precompile(droidlet)

# The learned parser's committed model is embedded in the library (src/nlu/learned_model.cpp), so
# a fresh clone and an install tree need no file next to them; `droidlet nlu train` rewrites it.
set(DROIDLET_NLU_MODEL ${PROJECT_SOURCE_DIR}/src/nlu/models/learned_parser.bin)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/nlu/learned_model.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
if(EXISTS ${DROIDLET_NLU_MODEL})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DROIDLET_NLU_MODEL})
  file(SHA256 ${DROIDLET_NLU_MODEL} DROIDLET_NLU_MODEL_SHA256)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/src/nlu/learned_model.cpp PROPERTIES
    COMPILE_DEFINITIONS "DROIDLET_NLU_MODEL_FILE=\"${DROIDLET_NLU_MODEL}\";DROIDLET_NLU_MODEL_SHA256=\"${DROIDLET_NLU_MODEL_SHA256}\""
    OBJECT_DEPENDS ${DROIDLET_NLU_MODEL})
endif()

# ---------------------------------------------------------------------------------------------
# Transport (optional part): droidlet_transport, libdroidlet over Cyclone DDS speaking ROS 2
# topics (src/transport, include/droidlet/transport). The ROS 2 message types are IDL in the tree
# (src/transport/idl) compiled by Cyclone's idlc into C in the build dir; dds/dds.h stays inside
# src/transport. On by default when Cyclone DDS (Debian cyclonedds-dev + cyclonedds-tools) is found.
find_package(CycloneDDS QUIET)
include(CMakeDependentOption)
cmake_dependent_option(DROIDLET_WITH_TRANSPORT "Build droidlet_transport (Cyclone DDS, ROS 2 topics)" ON "CycloneDDS_FOUND" OFF)
if(DROIDLET_WITH_TRANSPORT)
  enable_language(C)
  find_program(DROIDLET_IDLC idlc REQUIRED)
  set(DROIDLET_TRANSPORT_GEN ${PROJECT_BINARY_DIR}/generated/transport)
  set(DROIDLET_TRANSPORT_IDL ${PROJECT_SOURCE_DIR}/src/transport/idl/ros2.idl)
  # -x final: XCDR1 as ROS 2 writes it; -t: no XTypes type information (ROS 2 sends none).
  add_custom_command(OUTPUT ${DROIDLET_TRANSPORT_GEN}/ros2.c ${DROIDLET_TRANSPORT_GEN}/ros2.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DROIDLET_TRANSPORT_GEN}
    COMMAND ${DROIDLET_IDLC} -x final -t -o ${DROIDLET_TRANSPORT_GEN} ${DROIDLET_TRANSPORT_IDL}
    DEPENDS ${DROIDLET_TRANSPORT_IDL}
    COMMENT "Compiling the ROS 2 message IDL with idlc")
  file(GLOB DROIDLET_TRANSPORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/transport/*.cpp)
  set_source_files_properties(${DROIDLET_TRANSPORT_GEN}/ros2.c PROPERTIES COMPILE_OPTIONS "-w")
  add_library(droidlet_transport ${DROIDLET_TRANSPORT_SOURCES} ${DROIDLET_TRANSPORT_GEN}/ros2.c)
  add_library(droidlet::transport ALIAS droidlet_transport)
  target_include_directories(droidlet_transport PRIVATE ${PROJECT_SOURCE_DIR}/src ${DROIDLET_TRANSPORT_GEN})
  target_link_libraries(droidlet_transport PUBLIC droidlet PRIVATE CycloneDDS::ddsc Threads::Threads ${DROIDLET_PRIVATE_LIBS})
  set_target_properties(droidlet_transport PROPERTIES VERSION ${PROJECT_VERSION})
  droidlet_source_dir_define(${DROIDLET_TRANSPORT_SOURCES})
  droidlet_set_warnings(droidlet_transport)
endif()

# The installed test kit: fakes and contract checks for users' own tests.
file(GLOB_RECURSE DROIDLET_TESTING_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/testing/*.cpp)
add_library(droidlet_testing ${DROIDLET_TESTING_SOURCES})
add_library(droidlet::testing ALIAS droidlet_testing)
set_target_properties(droidlet_testing PROPERTIES EXPORT_NAME testing VERSION ${PROJECT_VERSION})
target_link_libraries(droidlet_testing PUBLIC droidlet PRIVATE SQLite::SQLite3)
target_include_directories(droidlet_testing PRIVATE ${PROJECT_SOURCE_DIR}/src)
droidlet_set_warnings(droidlet_testing)
droidlet_precompile(droidlet_testing)

if(DROIDLET_BUILD_CLI)
  file(GLOB DROIDLET_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
  if(NOT DROIDLET_WITH_TRANSPORT)
    list(FILTER DROIDLET_CLI_SOURCES EXCLUDE REGEX "/src/cli/(cmd_robot_server|cmd_dds_keys|bench_transport)\\.cpp$")
  endif()
  add_executable(droidlet_cli ${DROIDLET_CLI_SOURCES})
  if(DROIDLET_WITH_TRANSPORT)
    target_link_libraries(droidlet_cli PRIVATE droidlet_transport)
    target_compile_definitions(droidlet_cli PRIVATE DROIDLET_WITH_TRANSPORT=1)
  endif()
  set_target_properties(droidlet_cli PROPERTIES OUTPUT_NAME droidlet)
  target_include_directories(droidlet_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(droidlet_cli PRIVATE droidlet droidlet_testing SQLite::SQLite3 Threads::Threads ${DROIDLET_PRIVATE_LIBS})
  droidlet_source_dir_define(${DROIDLET_CLI_SOURCES})
  droidlet_set_warnings(droidlet_cli)
  droidlet_precompile(droidlet_cli)
endif()

# Testing is enabled before the examples, whose tutorials register CTest cases too.
if(DROIDLET_BUILD_TESTS)
  enable_testing()
endif()

if(DROIDLET_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(DROIDLET_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(DROIDLET_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()

if(DROIDLET_INSTALL)
  include(DroidletInstall)
endif()
