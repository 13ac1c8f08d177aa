# mdnpg::reports — reads results files only (issue 6); for now the escaping every report needs.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
mdnpg_add_library(mdnpg_reports reports SOURCES ${REPORT_SOURCES})
