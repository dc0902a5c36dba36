# Components: optional libraries on top of the core (droidlet::droidlet), each owning the heavy
# dependencies it uses, so a program that needs only the core never links OpenCV, Assimp, FCL or
# Boost. A component is a target droidlet_<name> (droidlet::<name>), its own export set and its
# own pkg-config file; find_package(droidlet COMPONENTS <name>) finds its dependencies and loads
# it. Adding one is one call (docs/architecture.md, "Adding a component"):
#
#   droidlet_add_component(transport
#     SOURCES src/transport/*.cpp               # files or globs, relative to the source dir
#     COMPONENTS sim                            # components it builds on (the core is implied)
#     PACKAGES "CycloneDDS CONFIG"              # find_package() arguments, one string each
#     LIBS CycloneDDS::ddsc                     # what it links PRIVATE (targets of PACKAGES)
#     PKGCONFIG CycloneDDS                      # pkg-config modules of PACKAGES (Requires.private)
#     OPTIONAL)                                 # skipped with a message when a package is missing
#
# DEFAULT_OFF makes DROIDLET_WITH_<NAME> default to OFF (a component that needs something the user
# runs, like nlu/llm's server).
# Other keywords: PKGCONFIG_LIBS (Libs.private flags for packages without a usable .pc file),
# BUILD_PACKAGES (header-only packages needed to compile it, never by its users),
# EXTRA_SOURCES (generated files), EXCLUDE (regexes on the matched paths), SUMMARY (one line for `droidlet --version`-like listings).
# Without OPTIONAL every package is REQUIRED. DROIDLET_WITH_<NAME>=OFF leaves a component out.
# After the calls, DROIDLET_COMPONENTS lists the components built and DROIDLET_PRIVATE_LIBS
# every private link item (what tests that include private headers link).

set_property(GLOBAL PROPERTY DROIDLET_COMPONENTS "")
set_property(GLOBAL PROPERTY DROIDLET_PRIVATE_LIBS "")

# The sources of one component or of the core: globs expanded (re-globbed when files are added).
function(_droidlet_expand_sources out)
  set(files "")
  foreach(pattern ${ARGN})
    if(pattern MATCHES "[*?]")
      file(GLOB_RECURSE matched CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${pattern})
      list(APPEND files ${matched})
    elseif(IS_ABSOLUTE ${pattern})
      list(APPEND files ${pattern})
    else()
      list(APPEND files ${PROJECT_SOURCE_DIR}/${pattern})
    endif()
  endforeach()
  set(${out} ${files} PARENT_SCOPE)
endfunction()

# Settings every library of the project shares (core and components).
function(droidlet_library_defaults target)
  target_include_directories(${target}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  # Installed libraries find their sibling components next to themselves.
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  # A library that uses a symbol of a library it does not link (the core calling a component)
  # fails here, at its own link, not in a consumer's.
  get_target_property(type ${target} TYPE)
  # Not under sanitizers: clang links their runtime into executables only, so an instrumented
  # library leaves those symbols for the program to provide.
  if(type STREQUAL "SHARED_LIBRARY" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  droidlet_set_warnings(${target})
  droidlet_precompile(${target})
endfunction()

function(droidlet_add_component name)
  cmake_parse_arguments(PARSE_ARGV 1 C "OPTIONAL;DEFAULT_OFF"
    "SUMMARY" "SOURCES;EXCLUDE;EXTRA_SOURCES;COMPONENTS;PACKAGES;BUILD_PACKAGES;LIBS;PKGCONFIG;PKGCONFIG_LIBS")
  string(TOUPPER ${name} upper)
  if(C_DEFAULT_OFF)
    option(DROIDLET_WITH_${upper} "Build the droidlet::${name} component" OFF)
  else()
    option(DROIDLET_WITH_${upper} "Build the droidlet::${name} component" ON)
  endif()
  if(NOT DROIDLET_WITH_${upper})
    message(STATUS "droidlet: component ${name} left out (DROIDLET_WITH_${upper}=OFF)")
    return()
  endif()
  foreach(dep ${C_COMPONENTS})
    if(NOT TARGET droidlet_${dep})
      if(C_OPTIONAL)
        message(STATUS "droidlet: component ${name} skipped: it needs component ${dep}, which is not built")
        return()
      endif()
      message(FATAL_ERROR "droidlet component ${name} needs component ${dep}, which is not built "
                          "(declare ${dep} first, or set DROIDLET_WITH_${upper}=OFF)")
    endif()
  endforeach()
  foreach(pkg ${C_PACKAGES} ${C_BUILD_PACKAGES})
    string(REPLACE " " ";" args "${pkg}")
    list(GET args 0 pkg_name)
    if(C_OPTIONAL)
      find_package(${args} QUIET)
      if(NOT ${pkg_name}_FOUND)
        message(STATUS "droidlet: component ${name} skipped: ${pkg_name} not found")
        return()
      endif()
    else()
      find_package(${args} REQUIRED)
    endif()
  endforeach()

  _droidlet_expand_sources(sources ${C_SOURCES})
  foreach(regex ${C_EXCLUDE})
    list(FILTER sources EXCLUDE REGEX "${regex}")
  endforeach()
  if(NOT sources)
    message(FATAL_ERROR "droidlet component ${name}: no sources match ${C_SOURCES}")
  endif()
  set(target droidlet_${name})
  add_library(${target} ${sources} ${C_EXTRA_SOURCES})
  add_library(droidlet::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  droidlet_library_defaults(${target})
  set(public_deps droidlet)
  foreach(dep ${C_COMPONENTS})
    list(APPEND public_deps droidlet_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${public_deps} PRIVATE ${C_LIBS} Threads::Threads)
  droidlet_source_dir_define(${sources})

  # What the install step needs to write the config package and the .pc file.
  set_property(GLOBAL APPEND PROPERTY DROIDLET_COMPONENTS ${name})
  set_property(GLOBAL APPEND PROPERTY DROIDLET_PRIVATE_LIBS ${C_LIBS})
  set_property(GLOBAL PROPERTY DROIDLET_COMPONENT_${name}_COMPONENTS "${C_COMPONENTS}")
  set(packages "")
  foreach(pkg ${C_PACKAGES})
    string(REPLACE " " "|" pkg "${pkg}")
    list(APPEND packages "${pkg}")
  endforeach()
  set_property(GLOBAL PROPERTY DROIDLET_COMPONENT_${name}_PACKAGES "${packages}")
  set_property(GLOBAL PROPERTY DROIDLET_COMPONENT_${name}_PKGCONFIG "${C_PKGCONFIG}")
  set_property(GLOBAL PROPERTY DROIDLET_COMPONENT_${name}_PKGCONFIG_LIBS "${C_PKGCONFIG_LIBS}")
  set_property(GLOBAL PROPERTY DROIDLET_COMPONENT_${name}_SUMMARY "${C_SUMMARY}")
endfunction()

# The lists the rest of the build reads (tests link every component and every private library).
macro(droidlet_components_done)
  get_property(DROIDLET_COMPONENTS GLOBAL PROPERTY DROIDLET_COMPONENTS)
  get_property(DROIDLET_PRIVATE_LIBS GLOBAL PROPERTY DROIDLET_PRIVATE_LIBS)
  list(REMOVE_DUPLICATES DROIDLET_PRIVATE_LIBS)
  set(DROIDLET_COMPONENT_TARGETS "")
  foreach(c ${DROIDLET_COMPONENTS})
    list(APPEND DROIDLET_COMPONENT_TARGETS droidlet_${c})
  endforeach()
endmacro()
