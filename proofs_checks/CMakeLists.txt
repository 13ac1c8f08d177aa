# mdnpg::proofs_checks — one check per statement of the paper (issue 5); for now the shared
# CheckResult and comparison helpers.
file(GLOB CHECK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
mdnpg_add_library(mdnpg_proofs_checks proofs_checks
  SOURCES ${CHECK_SOURCES}
  DEPS mdnpg::core mdnpg::tabular)
