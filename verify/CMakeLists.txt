# mdnpg::verify — the rate study, the experiments, the teaching demos and the results files; and the
# `mdnpg` executable (verify/cli: option parsing and dispatch).
# src/*.cpp and the teaching demos of src/demos/ (mdnpg demo, verify/demos.hpp).
file(GLOB VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/demos/*.cpp)
mdnpg_add_library(mdnpg_verify verify
  SOURCES ${VERIFY_SOURCES}
  DEPS mdnpg::proofs_checks mdnpg::reports mdnpg::core mdnpg::tabular nlohmann_json::nlohmann_json)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mdnpg ${CLI_SOURCES})
target_link_libraries(mdnpg PRIVATE mdnpg::verify mdnpg::reports CLI11::CLI11 mdnpg_warnings)
mdnpg_precompile(mdnpg DEPS mdnpg::verify)
# The MPI backend (cli/mpi_backend.cpp, lib/MPI.md): the one source that includes <mpi.h>, built
# with MPI when Debian's libopenmpi-dev is installed (bash .ci/setup.sh --tests), without it
# otherwise (the program then refuses mpirun -n K > 1). Outside the unity batches and the
# precompiled header, so that MPI's include paths and definition reach it alone.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_backend.cpp PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON)
if(MPI_CXX_FOUND)
  target_link_libraries(mdnpg PRIVATE MPI::MPI_CXX)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_backend.cpp PROPERTIES
                              COMPILE_DEFINITIONS MDNPG_HAVE_MPI)
  message(STATUS "mdnpg: MPI ${MPI_CXX_VERSION} found: mpirun -n K mdnpg run/rate/experiments")
else()
  message(STATUS "mdnpg: MPI not found: the program runs in one process (apt-get install libopenmpi-dev)")
endif()
