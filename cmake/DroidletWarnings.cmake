# Warnings are applied PRIVATE to our own targets only, never propagated to users.
function(droidlet_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(DEFINED ENV{CI} AND DROIDLET_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The heavy headers every translation unit uses are precompiled once per target; this halves a
# clean build on two cores.
function(droidlet_precompile target)
  target_precompile_headers(${target} PRIVATE
    <string> <vector> <memory> <functional> <map> <unordered_map> <optional> <variant>
    <nlohmann/json.hpp> <fmt/format.h> <Eigen/Core> <Eigen/Geometry>)
endfunction()

# The checkout's path reaches only the sources that name DROIDLET_SOURCE_DIR (data files of
# tests and benches), so every other object is the same in any checkout and ccache shares it.
function(droidlet_source_dir_define)
  foreach(src ${ARGN})
    file(STRINGS ${src} uses REGEX "DROIDLET_SOURCE_DIR" LIMIT_COUNT 1)
    if(uses)
      set_property(SOURCE ${src} APPEND PROPERTY COMPILE_DEFINITIONS DROIDLET_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
endfunction()
