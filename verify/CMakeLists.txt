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
