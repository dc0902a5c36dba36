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
