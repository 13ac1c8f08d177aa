# An outside project using the installed package: find_package(mdnpg CONFIG REQUIRED) and
# mdnpg::core (which brings mdnpg::tabular). MDNPG_WANT_VERSION asks for a version (the test's
# negative control asks for one the package does not provide).
cmake_minimum_required(VERSION 3.25)
project(mdnpg_consumer LANGUAGES CXX)
set(MDNPG_WANT_VERSION "" CACHE STRING "version to ask find_package for")
find_package(mdnpg ${MDNPG_WANT_VERSION} CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mdnpg::core)
# The property-test generators, when the package found rapidcheck.
if(TARGET mdnpg::testing)
  add_executable(consumer_property property.cpp)
  target_link_libraries(consumer_property PRIVATE mdnpg::testing)
endif()
