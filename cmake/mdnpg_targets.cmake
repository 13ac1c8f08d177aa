# Warnings the fmt way: an INTERFACE target linked PRIVATE into our own targets only.
add_library(mdnpg_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string`
# at -O2 (GCC bug 105329, fixed in GCC 13); it is not about our code.
target_compile_options(mdnpg_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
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
