# mdnpg::verify — experiment runners (later issues), and the `mdnpg` executable (verify/cli).
file(GLOB VERIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
mdnpg_add_library(mdnpg_verify verify
  SOURCES ${VERIFY_SOURCES}
  DEPS mdnpg::proofs_checks mdnpg::reports mdnpg::core mdnpg::tabular nlohmann_json::nlohmann_json)

file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mdnpg ${CLI_SOURCES})
target_link_libraries(mdnpg PRIVATE mdnpg::verify mdnpg::reports CLI11::CLI11 mdnpg_warnings)
