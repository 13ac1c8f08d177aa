# One test executable per component (gtest_discover_tests), labelled for ctest selection:
# unit, property, cli.
include(GoogleTest)

# RapidCheck draws a fresh seed per process unless RC_PARAMS names one, so a suite run under ctest
# would test different instances every time, and a property with a rare counterexample fails one CI
# run in many (it did: `npg optimization` on a near-deterministic policy, found at seed
# 12829076017985064898). Under ctest the properties run at this pinned seed: every run tests the same
# instances, bit for bit. To explore new instances run the binary itself (it draws a fresh seed), e.g.
#   RC_PARAMS="max_success=1000" build/bin/property_tests
# or configure with -DMDNPG_RC_PARAMS="" (no pinning) or another "seed=<N> max_success=<M>".
set(MDNPG_RC_PARAMS "seed=20261222" CACHE STRING "RC_PARAMS of the property tests under ctest (empty: a fresh seed per run)")

# mdnpg_add_test(<name> SOURCES ... DEPS ... LABELS ... [GROUPED suite ...])
# Every test case is its own ctest test (gtest_discover_tests), except the cases of a GROUPED suite:
# they share an expensive fixture computed once per process (the Experiments suite computes every
# experiment once, in a function-local static), so one ctest test `<name>.<suite>` runs them in one
# process; as separate processes they recomputed it per case (under ASan, 7 x 60-170 s).
function(mdnpg_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;GROUPED" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} rapidcheck rapidcheck_gtest GTest::gtest GTest::gtest_main
                        mdnpg_warnings mdnpg_sanitize)
  mdnpg_precompile(${name} TESTS DEPS ${ARG_DEPS})
  # In the sanitizer build the test sources themselves compile at -O0 (the libraries they test
  # keep -O1): clang took half the time on a test source (19.8 s -> 10.3 s, baselines_test.cpp).
  target_compile_options(${name} PRIVATE $<$<BOOL:${MDNPG_SANITIZE}>:-O0>)
  target_compile_definitions(${name} PRIVATE
    MDNPG_REFERENCE_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/reference")
  set(env "")
  if(MDNPG_RC_PARAMS AND "property" IN_LIST ARG_LABELS)
    set(env ENVIRONMENT "RC_PARAMS=${MDNPG_RC_PARAMS}")
  endif()
  set(filter "")
  foreach(suite ${ARG_GROUPED})
    string(APPEND filter "${suite}.*:")
    add_test(NAME ${name}.${suite} COMMAND ${name} --gtest_filter=${suite}.*)
    set_tests_properties(${name}.${suite} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 1500 ${env})
  endforeach()
  if(filter)
    gtest_discover_tests(${name} TEST_FILTER "-${filter}" PROPERTIES LABELS "${ARG_LABELS}" ${env}
                         DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ${env} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

file(GLOB TABULAR_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tabular/*_test.cpp)
mdnpg_add_test(tabular_tests SOURCES ${TABULAR_TESTS} DEPS mdnpg::tabular LABELS unit)

file(GLOB LIB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*_test.cpp)
if(LIB_TESTS)
  mdnpg_add_test(lib_tests SOURCES ${LIB_TESTS} DEPS mdnpg::core LABELS unit)
endif()

# mdnpg::testing: the installed generators for property tests (lib/include/mdnpg/testing/), header
# only, with RapidCheck; the package config defines it for consumers that have rapidcheck.
add_library(mdnpg_testing INTERFACE)
target_link_libraries(mdnpg_testing INTERFACE mdnpg::core rapidcheck)
add_library(mdnpg::testing ALIAS mdnpg_testing)

file(GLOB PROPERTY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/properties/*_test.cpp)
if(PROPERTY_TESTS)
  mdnpg_add_test(property_tests SOURCES ${PROPERTY_TESTS} DEPS mdnpg::proofs_checks mdnpg::testing mdnpg::tabular
                 LABELS property)
endif()

file(GLOB CHECK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/proofs_checks/*_test.cpp)
if(CHECK_TESTS)
  mdnpg_add_test(check_tests SOURCES ${CHECK_TESTS} DEPS mdnpg::proofs_checks LABELS unit)
endif()

file(GLOB REPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reports/*_test.cpp)
if(REPORT_TESTS)
  mdnpg_add_test(report_tests SOURCES ${REPORT_TESTS} DEPS mdnpg::reports mdnpg::verify LABELS unit)
endif()

file(GLOB VERIFY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verify/*_test.cpp)
if(VERIFY_TESTS)
  mdnpg_add_test(verify_tests SOURCES ${VERIFY_TESTS} DEPS mdnpg::verify mdnpg::core mdnpg::tabular LABELS unit
                 GROUPED Experiments)
endif()

add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(python)

# Source-shape limits of the repository (no source file over 700 lines, no function over 120),
# with the script's own negative controls run first.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME lint.source_shape_self_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lint/source_shape.py --self-test)
add_test(NAME lint.source_shape COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lint/source_shape.py ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.source_shape_self_test lint.source_shape PROPERTIES LABELS lint)

# The installed package used by an outside project (tests/package/consumer).
add_test(NAME package.consumer
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.py ${PROJECT_BINARY_DIR}
                 ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER} ${CMAKE_BUILD_TYPE})
set_tests_properties(package.consumer PROPERTIES LABELS package TIMEOUT 900)
if(MDNPG_RC_PARAMS)  # the consumer's two rc::check properties, at the pinned seed too
  set_tests_properties(package.consumer PROPERTIES ENVIRONMENT "RC_PARAMS=${MDNPG_RC_PARAMS}")
endif()

# The tree is formatted with .clang-format (the `format` target applies it); the script's own
# negative control (a misformatted file must be flagged) runs first.
if(MDNPG_CLANG_FORMAT)
  add_test(NAME lint.clang_format_self_test
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lint/format_check.py ${MDNPG_CLANG_FORMAT} ${PROJECT_SOURCE_DIR} --self-test)
  add_test(NAME lint.clang_format
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lint/format_check.py ${MDNPG_CLANG_FORMAT} ${PROJECT_SOURCE_DIR})
  set_tests_properties(lint.clang_format_self_test lint.clang_format PROPERTIES LABELS lint)
endif()
