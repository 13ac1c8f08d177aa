option(MDNPG_PCH "Precompile the third-party headers (faster cold builds)" ON)  # mdnpg_precompile below
# Warnings the fmt way: an INTERFACE target linked PRIVATE into our own targets only.
add_library(mdnpg_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string`
# at -O2 (GCC bug 105329, fixed in GCC 13); it is not about our code. With the precompiled headers
# (MDNPG_PCH) GCC 12 reports the same false positive for the same `"literal" + std::string&&` inside
# char_traits.h as -Warray-bounds and -Wstringop-overflow (GCC bug 105651): both are off for GCC
# with PCH only. Real out-of-bounds accesses are the sanitizer build's job (clang keeps its
# -Warray-bounds; ASan checks every access the test suite makes).
target_compile_options(mdnpg_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       "$<$<AND:$<CXX_COMPILER_ID:GNU>,$<BOOL:${MDNPG_PCH}>>:-Wno-stringop-overflow;-Wno-array-bounds>"
                       $<$<BOOL:${MDNPG_WERROR}>:-Werror>)

# Sanitizers: one INTERFACE target, linked PUBLIC so that every binary links the runtimes.
add_library(mdnpg_sanitize INTERFACE)
if(MDNPG_SANITIZE)
  # -Wno-maybe-uninitialized: GCC documents that the sanitizers' instrumentation makes this
  # flow-sensitive warning report false positives (seen in libstdc++'s std::regex and
  # std::function at RelWithDebInfo); the release build (-O3, -Werror) keeps the warning.
  target_compile_options(mdnpg_sanitize INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(mdnpg_sanitize INTERFACE -fsanitize=address,undefined)
endif()
# Fuzzing (tests/fuzz): every object carries libFuzzer's coverage instrumentation; the harnesses
# link the fuzzer's main. Clang only, with the sanitizers.
if(MDNPG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT MDNPG_SANITIZE)
    message(FATAL_ERROR "MDNPG_FUZZ needs clang (CXX=clang++-14) and MDNPG_SANITIZE=ON (cmake --preset fuzz)")
  endif()
  target_compile_options(mdnpg_sanitize INTERFACE -fsanitize=fuzzer-no-link)
endif()

# Both are exported with the libraries (a static library's private link dependencies are part of
# its export): an installed sanitized build still links the sanitizer runtimes into consumers,
# and the warnings target carries no usage requirements outside this build.
set_target_properties(mdnpg_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(mdnpg_sanitize PROPERTIES EXPORT_NAME sanitize)
install(TARGETS mdnpg_warnings mdnpg_sanitize EXPORT mdnpgTargets)

# Precompiled headers (MDNPG_PCH, on by default): the third-party headers every source includes
# (Eigen, nlohmann/json, Boost.Multiprecision through tabular/scalar.hpp, the standard library) take
# about 9 of the 15 s a typical source needs at -O3; each target parses them once. One list for the
# whole project, so that a source never sees a different set than its neighbour. TESTS adds
# GoogleTest and RapidCheck. The headers are forced in front of every source (-include), so a
# source that forgets one of them still compiles here: configure with -DMDNPG_PCH=OFF to check that
# every source includes what it uses.
set(MDNPG_PCH_HEADERS <algorithm> <cmath> <cstdint> <functional> <map> <memory> <optional> <sstream> <string>
    <vector> <nlohmann/json.hpp> <boost/multiprecision/cpp_bin_float.hpp>)
# mdnpg_precompile(<target> [TESTS] DEPS ...): Eigen joins the list only for a target that links it
# (directly or through mdnpg::core and the libraries above it): tabular/ and reports/ do not use Eigen.
function(mdnpg_precompile target)
  cmake_parse_arguments(ARG "TESTS" "" "DEPS" ${ARGN})
  if(NOT MDNPG_PCH)
    return()
  endif()
  set(headers ${MDNPG_PCH_HEADERS})
  foreach(dep Eigen3::Eigen mdnpg::core mdnpg::proofs_checks mdnpg::verify mdnpg::testing)
    if(dep IN_LIST ARG_DEPS)
      list(APPEND headers <Eigen/Dense> <Eigen/Sparse>)
      break()
    endif()
  endforeach()
  if(ARG_TESTS)
    list(APPEND headers <gtest/gtest.h> <rapidcheck.h>)
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
endfunction()

include(GNUInstallDirs)

# mdnpg_add_library(<folder-name> <alias> SOURCES ... DEPS ...)
# One library per top-level folder, public headers in <folder>/include/mdnpg/<component>/,
# installed as mdnpg::<alias> (libmdnpg_<alias>.a, headers under include/mdnpg/<component>/).
function(mdnpg_add_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(includes $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(NOT ARG_SOURCES)  # a component with headers only
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${includes})
    target_compile_features(${name} INTERFACE cxx_std_20)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS} mdnpg_sanitize)
  else()
    add_library(${name} STATIC ${ARG_SOURCES})
    target_include_directories(${name} PUBLIC ${includes})
    target_compile_features(${name} PUBLIC cxx_std_20)
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} mdnpg_sanitize PRIVATE mdnpg_warnings)
    mdnpg_precompile(${name} DEPS ${ARG_DEPS})
  endif()
  add_library(mdnpg::${alias} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias})
  install(TARGETS ${name} EXPORT mdnpgTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# The package: mdnpgTargets.cmake (mdnpg::tabular, mdnpg::core, mdnpg::proofs_checks,
# mdnpg::reports, mdnpg::verify), mdnpgConfig.cmake finding the dependencies, and the version
# file. Called once at the end of the top-level CMakeLists.txt.
function(mdnpg_install_package)
  include(CMakePackageConfigHelpers)
  set(dir ${CMAKE_INSTALL_LIBDIR}/cmake/mdnpg)
  install(EXPORT mdnpgTargets NAMESPACE mdnpg:: DESTINATION ${dir})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mdnpgConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/mdnpgConfig.cmake INSTALL_DESTINATION ${dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/mdnpgConfigVersion.cmake
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/mdnpgConfig.cmake ${PROJECT_BINARY_DIR}/mdnpgConfigVersion.cmake
          DESTINATION ${dir})
endfunction()
