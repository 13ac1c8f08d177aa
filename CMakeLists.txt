cmake_minimum_required(VERSION 3.25)
project(mdnpg VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Exact-model verification of decentralized natural policy gradient (MDNPG)")

option(MDNPG_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(MDNPG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MDNPG_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(MDNPG_BUILD_BENCHMARKS "Build the benchmarks (needs libbenchmark-dev)" ${PROJECT_IS_TOP_LEVEL})
option(MDNPG_FUZZ "Build the fuzz harnesses of tests/fuzz as libFuzzer binaries (clang, with MDNPG_SANITIZE)" OFF)
option(MDNPG_BUILD_PYTHON "Build the Python module mdnpg into build/python (needs pybind11-dev; skipped without)" ${PROJECT_IS_TOP_LEVEL})

# ccache, when installed, makes rebuilds (and builds of other checkouts of the same sources) cheap.
# MDNPG_CCACHE=OFF or an explicit CMAKE_CXX_COMPILER_LAUNCHER turns it off or replaces it.
option(MDNPG_CCACHE "Use ccache as the compiler launcher when it is installed" ON)
if(MDNPG_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(MDNPG_CCACHE_PROGRAM ccache)
  if(MDNPG_CCACHE_PROGRAM)
    # The sloppiness ccache's manual asks for with precompiled headers (MDNPG_PCH, cmake/mdnpg_targets.cmake);
    # without it every source using the PCH bypasses the cache.
    set(CMAKE_CXX_COMPILER_LAUNCHER
        env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${MDNPG_CCACHE_PROGRAM})
  endif()
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Dependencies: Debian packages only, found through their config files; nothing is downloaded.
# A missing one stops here with CMake's "could not find ..." naming the package; .ci/setup.sh
# installs all of them.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(spectra 1.0 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Optional: MPI (Debian's libopenmpi-dev) for `mpirun -n K mdnpg run|rate|experiments`
# (verify/cli/mpi_backend.cpp, lib/MPI.md); without it the program runs in one process.
find_package(MPI COMPONENTS CXX QUIET)

include(cmake/mdnpg_targets.cmake)

# `cmake --build build --target format` applies .clang-format to every C++ source (not a build
# dependency; the lint.clang_format test checks that the tree is formatted).
find_program(MDNPG_CLANG_FORMAT NAMES clang-format clang-format-14)
if(MDNPG_CLANG_FORMAT)
  file(GLOB_RECURSE MDNPG_FORMAT_SOURCES CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/tabular/*.[ch]pp ${PROJECT_SOURCE_DIR}/lib/*.[ch]pp ${PROJECT_SOURCE_DIR}/proofs_checks/*.[ch]pp
       ${PROJECT_SOURCE_DIR}/verify/*.[ch]pp ${PROJECT_SOURCE_DIR}/reports/*.[ch]pp ${PROJECT_SOURCE_DIR}/tests/*.[ch]pp
       ${PROJECT_SOURCE_DIR}/bench/*.[ch]pp)
  add_custom_target(format COMMAND ${MDNPG_CLANG_FORMAT} -i ${MDNPG_FORMAT_SOURCES}
                    COMMENT "clang-format -i on every C++ source" VERBATIM)
endif()

# Position-independent libraries: the Python module (a shared object) links the very objects the
# program links, so there is one compilation of each source.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_subdirectory(tabular)
add_subdirectory(lib)
add_subdirectory(proofs_checks)
add_subdirectory(verify)
add_subdirectory(verify/python)  # the Python module, when MDNPG_BUILD_PYTHON (verify/python/CMakeLists.txt)
add_subdirectory(reports)
install(TARGETS mdnpg RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
mdnpg_install_package()

# The test suite needs GoogleTest and RapidCheck (bash .ci/setup.sh --tests). Without them the
# program and the libraries still configure and build (the Quick start's first command installs
# only what the main job needs); ctest then finds no test and fails, saying so.
if(MDNPG_BUILD_TESTS)
  find_package(GTest 1.12)
  find_package(rapidcheck CONFIG QUIET)
  if(GTest_FOUND AND rapidcheck_FOUND)
    enable_testing()
    add_subdirectory(tests)
  else()
    message(WARNING "GoogleTest or RapidCheck not found: the test suite is not configured "
                    "(bash .ci/setup.sh --tests installs libgtest-dev, libgmock-dev, librapidcheck-dev)")
  endif()
endif()

if(MDNPG_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: benchmarks are not built (apt-get install libbenchmark-dev)")
  endif()
endif()
