# A user's project built against an installed droidlet (tests/cmake/consumer_test.cmake runs it).
# DROIDLET_COMPONENT picks what it asks for: "core" (find_package(droidlet), the core and the
# testing kit) or one component (find_package(droidlet COMPONENTS <name>)), built from
# <name>.cpp. DROIDLET_ABSENT lists components whose targets must NOT be defined: asking for one
# component loads only it and what it builds on.
cmake_minimum_required(VERSION 3.21)
project(droidlet_consumer LANGUAGES CXX)
set(DROIDLET_COMPONENT core CACHE STRING "the droidlet component this consumer asks for")
set(DROIDLET_ABSENT "" CACHE STRING "components whose targets must not be loaded")

if(DROIDLET_COMPONENT STREQUAL "core")
  find_package(droidlet 0.1 REQUIRED)
  add_executable(consumer main.cpp)
  target_link_libraries(consumer PRIVATE droidlet::droidlet droidlet::testing)
else()
  find_package(droidlet 0.1 REQUIRED COMPONENTS ${DROIDLET_COMPONENT})
  add_executable(consumer ${DROIDLET_COMPONENT}.cpp)
  target_link_libraries(consumer PRIVATE droidlet::${DROIDLET_COMPONENT})
endif()
foreach(c ${DROIDLET_ABSENT})
  if(TARGET droidlet::${c})
    message(FATAL_ERROR "asking for '${DROIDLET_COMPONENT}' loaded droidlet::${c} as well")
  endif()
endforeach()
