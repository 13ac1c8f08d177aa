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

# mdnpg_add_library(<folder-name> <alias> SOURCES ... DEPS ...)
# One library per top-level folder, public headers in <folder>/include/mdnpg/<component>/.
function(mdnpg_add_library name alias)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)  # a component with headers only (so far)
    add_library(${name} INTERFACE)
    add_library(mdnpg::${alias} ALIAS ${name})
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_compile_features(${name} INTERFACE cxx_std_20)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS} mdnpg_sanitize)
    return()
  endif()
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(mdnpg::${alias} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} mdnpg_sanitize PRIVATE mdnpg_warnings)
endfunction()
