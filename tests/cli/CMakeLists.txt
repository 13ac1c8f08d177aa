# Command-line tests: each tests/cli/test_*.py (Python standard library only) runs the built
# program as `python3 test_X.py <path to mdnpg> <reference data dir>` and exits non-zero on
# failure, printing "N passed, M failed".
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# Debian's interpreter when it is there: the outside implementation of test_audit_cli.py needs
# python3-numpy, which belongs to /usr/bin/python3 (another python3 first on PATH may lack it).
find_program(MDNPG_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(MDNPG_CLI_PYTHON ${Python3_EXECUTABLE})
if(MDNPG_SYSTEM_PYTHON)
  set(MDNPG_CLI_PYTHON ${MDNPG_SYSTEM_PYTHON})
endif()
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${CLI_TESTS})
  get_filename_component(name ${t} NAME_WE)
  # The browser test checks the HTML, not memory safety: the release build runs it once. The
  # golden digests pin the release toolchain's bytes (g++ -O3): the sanitizer build (clang -O1)
  # computes a few values differently in the last bits (e.g. a libm call g++ folds at compile time
  # with MPFR), and a sampled run amplifies that (lemma6a's worst witness moves from 21.150 to
  # 21.386), so its outputs are reproducible run to run but not the release build's bytes.
  if(MDNPG_SANITIZE AND (name STREQUAL "test_report_browser" OR name STREQUAL "test_golden_outputs"))
    continue()
  endif()
  add_test(NAME cli.${name}
           COMMAND ${MDNPG_CLI_PYTHON} ${t} $<TARGET_FILE:mdnpg> ${PROJECT_SOURCE_DIR}/tests/data/reference)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 600)
endforeach()
