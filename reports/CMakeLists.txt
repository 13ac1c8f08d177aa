# mdnpg::reports — reads results files only (issue 6): escaping, the gnuplot driver (plot.hpp)
# and the HTML/Markdown report (report.hpp). It does not link the algorithms.
file(GLOB REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
mdnpg_add_library(mdnpg_reports reports SOURCES ${REPORT_SOURCES} DEPS nlohmann_json::nlohmann_json)
