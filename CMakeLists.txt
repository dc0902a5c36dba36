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
# The core library, droidlet::droidlet: every module whose code needs only Eigen, SQLite,
# nlohmann-json and fmt. Components (below) hold what needs a heavy library; docs/architecture.md
# ("Libraries and components") says which file goes where and why.
include(DroidletComponents)
file(GLOB_RECURSE DROIDLET_LIB_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
# src/cli is the command-line program; the rest are components.
list(FILTER DROIDLET_LIB_SOURCES EXCLUDE REGEX "/src/(cli|testing|sim|agents|scenario|dashboard|minetest|transport)/")
# nlu/llm (a parser asking a local LLM server) is the optional component droidlet::llm.
list(FILTER DROIDLET_LIB_SOURCES EXCLUDE REGEX "/src/nlu/llm[^/]*\\.cpp$")
# Perception's interface (PerceptionModule, the output types) is driven by the Agent, so it is in
# the core; the modules themselves (OpenCV) are droidlet::perception.
list(FILTER DROIDLET_LIB_SOURCES EXCLUDE REGEX "/src/perception/(.*/)?[^/]+\\.cpp$")
list(APPEND DROIDLET_LIB_SOURCES ${PROJECT_SOURCE_DIR}/src/perception/perception_module.cpp)
# Geometry's mesh loading (Assimp) and collision world (FCL) serve the simulated scenes: they are
# compiled into droidlet::sim (the folder and namespace stay geometry).
set(DROIDLET_GEOMETRY_HEAVY src/geometry/collision_world.cpp src/geometry/mesh.cpp)
list(FILTER DROIDLET_LIB_SOURCES EXCLUDE REGEX "/src/geometry/(collision_world|mesh)\\.cpp$")
add_library(droidlet ${DROIDLET_LIB_SOURCES})
add_library(droidlet::droidlet ALIAS droidlet)
droidlet_library_defaults(droidlet)
target_link_libraries(droidlet
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE SQLite::SQLite3 Threads::Threads ${CMAKE_DL_LIBS})
droidlet_source_dir_define(${DROIDLET_LIB_SOURCES})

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
# Components, in dependency order (cmake/DroidletComponents.cmake explains the keywords).
droidlet_add_component(testing
  SUMMARY "fakes and contract checks for users' tests"
  SOURCES src/testing/*.cpp
  LIBS SQLite::SQLite3)
droidlet_add_component(sim
  SUMMARY "headless worlds and their bodies; geometry's meshes and collision world"
  SOURCES src/sim/*.cpp ${DROIDLET_GEOMETRY_HEAVY}
  # FCL brings libccd itself (its target links ccd); droidlet calls no libccd function. fcl.pc
  # is not in Requires.private because its Cflags say -std=c++11, which would come after ours.
  # OpenCV's imgcodecs decodes the photos of billboards (src/sim/robot_world.cpp only).
  PACKAGES "fcl" "assimp" "OpenCV COMPONENTS core imgcodecs"
  LIBS fcl assimp::assimp opencv_core opencv_imgcodecs
  PKGCONFIG assimp opencv4
  PKGCONFIG_LIBS -lfcl -lccd)
droidlet_add_component(perception
  SUMMARY "perception modules: detectors, faces, pose, tracking, laser, grasp, voxel heuristics, model zoo"
  SOURCES src/perception/*.cpp
  EXCLUDE "/src/perception/perception_module\\.cpp$"  # the interface, in the core
  PACKAGES "OpenCV COMPONENTS core imgproc imgcodecs dnn video objdetect face"
  LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_dnn opencv_video opencv_objdetect opencv_face
  PKGCONFIG opencv4)
droidlet_add_component(minetest
  SUMMARY "the voxel body in a real Minetest game: the bridge mod's protocol, block table, server launcher"
  SOURCES src/minetest/*.cpp)
# Transport: Cyclone DDS speaking ROS 2 topics. The message types are IDL in the tree
# (src/transport/idl), compiled by Cyclone's idlc into C in the build dir; dds/dds.h stays inside
# src/transport. Optional: left out with a message when Cyclone DDS is not installed.
find_package(CycloneDDS QUIET)
find_program(DROIDLET_IDLC idlc)
if(CycloneDDS_FOUND AND DROIDLET_IDLC)
  enable_language(C)
  set(DROIDLET_TRANSPORT_GEN ${PROJECT_BINARY_DIR}/generated/transport)
  set(DROIDLET_TRANSPORT_IDL ${PROJECT_SOURCE_DIR}/src/transport/idl/ros2.idl)
  # -x final: XCDR1 as ROS 2 writes it; -t: no XTypes type information (ROS 2 sends none).
  add_custom_command(OUTPUT ${DROIDLET_TRANSPORT_GEN}/ros2.c ${DROIDLET_TRANSPORT_GEN}/ros2.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DROIDLET_TRANSPORT_GEN}
    COMMAND ${DROIDLET_IDLC} -x final -t -o ${DROIDLET_TRANSPORT_GEN} ${DROIDLET_TRANSPORT_IDL}
    DEPENDS ${DROIDLET_TRANSPORT_IDL}
    COMMENT "Compiling the ROS 2 message IDL with idlc")
  set_source_files_properties(${DROIDLET_TRANSPORT_GEN}/ros2.c PROPERTIES COMPILE_OPTIONS "-w")
  droidlet_add_component(transport
    SUMMARY "messages between processes and machines over Cyclone DDS, with ROS 2 topic names and types; the ros2 body"
    SOURCES src/transport/*.cpp
    EXTRA_SOURCES ${DROIDLET_TRANSPORT_GEN}/ros2.c
    PACKAGES "CycloneDDS"
    LIBS CycloneDDS::ddsc
    OPTIONAL)
  if(TARGET droidlet_transport)
    target_include_directories(droidlet_transport PRIVATE ${DROIDLET_TRANSPORT_GEN})
  endif()
else()
  message(STATUS "droidlet: component transport skipped: Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found")
endif()
# nlu/llm: a parser that asks a local OpenAI-compatible server (docs/nlu.md, "nlu/llm"); off by
# default because it needs a server the user runs; -DDROIDLET_WITH_LLM=ON builds it.
droidlet_add_component(llm
  SUMMARY "nlu/llm: a semantic parser asking a local OpenAI-compatible server, nlu/default as fallback"
  SOURCES src/nlu/llm*.cpp
  DEFAULT_OFF)
droidlet_add_component(agents
  SUMMARY "the voxel and robot example agents, scenario files and their runner"
  SOURCES src/agents/*.cpp src/scenario/*.cpp
  COMPONENTS sim perception minetest)
# The dashboard's web page (src/dashboard/web/) is compiled into the library as one generated file.
file(GLOB_RECURSE DROIDLET_WEB_ASSETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/dashboard/web/*)
set(DROIDLET_WEB_CPP ${PROJECT_BINARY_DIR}/generated/dashboard_web_assets.cpp)
add_custom_command(OUTPUT ${DROIDLET_WEB_CPP}
  COMMAND ${CMAKE_COMMAND} -DWEB_DIR=${PROJECT_SOURCE_DIR}/src/dashboard/web -DOUT=${DROIDLET_WEB_CPP}
          -P ${PROJECT_SOURCE_DIR}/src/dashboard/embed_web.cmake
  DEPENDS ${DROIDLET_WEB_ASSETS} ${PROJECT_SOURCE_DIR}/src/dashboard/embed_web.cmake
  COMMENT "Embedding the dashboard's web assets")
droidlet_add_component(dashboard
  SUMMARY "the web dashboard: HTTP + WebSocket server, panes, annotation tools"
  SOURCES src/dashboard/*.cpp
  EXTRA_SOURCES ${DROIDLET_WEB_CPP}
  COMPONENTS agents
  # Boost.Beast and Asio are header-only and stay in the .cpp files: users never need Boost.
  BUILD_PACKAGES "Boost 1.74"
  # The annotation tools keep their own SQLite database (found with the core's dependencies).
  PACKAGES "OpenCV COMPONENTS core imgproc imgcodecs" "SQLite3"
  LIBS opencv_core opencv_imgproc opencv_imgcodecs SQLite::SQLite3
  PKGCONFIG opencv4 sqlite3)
# The habitat agent's default apartment is installed in <datadir>/droidlet/scenes
# (cmake/DroidletInstall.cmake); the library finds it from where it (or the program) lies.
if(TARGET droidlet_dashboard)
  file(RELATIVE_PATH _scenes_from_lib /${CMAKE_INSTALL_LIBDIR} /${CMAKE_INSTALL_DATADIR}/droidlet/scenes)
  file(RELATIVE_PATH _scenes_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/droidlet/scenes)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/src/dashboard/dashboard_app.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               DROIDLET_SCENES_FROM_LIB="${_scenes_from_lib}" DROIDLET_SCENES_FROM_BIN="${_scenes_from_bin}")
endif()
droidlet_components_done()

if(DROIDLET_BUILD_CLI)
  file(GLOB DROIDLET_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/cli/*.cpp)
  if(NOT TARGET droidlet_transport)
    list(FILTER DROIDLET_CLI_SOURCES EXCLUDE REGEX "/src/cli/(cmd_robot_server|cmd_dds_keys|bench_transport|run_remote|cmd_perception_worker)\\.cpp$")
  endif()
  add_executable(droidlet_cli ${DROIDLET_CLI_SOURCES})
  if(TARGET droidlet_transport)
    target_compile_definitions(droidlet_cli PRIVATE DROIDLET_WITH_TRANSPORT=1)
  endif()
  if(TARGET droidlet_llm)
    target_compile_definitions(droidlet_cli PRIVATE DROIDLET_WITH_LLM=1)
  endif()
  set_target_properties(droidlet_cli PROPERTIES OUTPUT_NAME droidlet)
  target_include_directories(droidlet_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(droidlet_cli PRIVATE droidlet ${DROIDLET_COMPONENT_TARGETS} SQLite::SQLite3 Threads::Threads ${DROIDLET_PRIVATE_LIBS})
  # Installed, it finds the libraries in <prefix>/<libdir> wherever the prefix is.
  file(RELATIVE_PATH _lib_from_bin /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
  set_target_properties(droidlet_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${_lib_from_bin}")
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
