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

# The MPI backend (mpi_cli.py, lib/MPI.md): mpirun -n 2|3|4 against one process, when the build
# has MPI. Under the sanitizers, leak detection stays on with the suppressions of
# lsan_openmpi.supp: Open MPI keeps allocations of MPI_Init past MPI_Finalize, and a leak is
# suppressed only when an allocation frame lies in one of its libraries. Full unwinding
# (fast_unwind_on_malloc=0) because Open MPI is built without frame pointers: with the fast
# unwinder its stacks stop after one frame and no suppression can match.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  set(mpi_test_args $<TARGET_FILE:mdnpg> ${MPIEXEC_EXECUTABLE})
  if(MDNPG_SANITIZE)
    list(APPEND mpi_test_args --reduced)  # every run about ten times slower: fewer methods and cells
  endif()
  add_test(NAME cli.mpi_cli COMMAND ${MDNPG_CLI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_cli.py ${mpi_test_args})
  set_tests_properties(cli.mpi_cli PROPERTIES LABELS "cli;mpi" TIMEOUT 900)
  if(MDNPG_SANITIZE)
    set_tests_properties(cli.mpi_cli PROPERTIES ENVIRONMENT
                         "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_openmpi.supp:print_suppressions=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endif()
else()
  message(STATUS "MPI not found: the MPI test (tests/cli/mpi_cli.py) is not registered")
endif()
