# The Python package `mdnpg` (pybind11): <build>/python/mdnpg/ holds the package files of
# verify/python/mdnpg/ and the extension _mdnpg, so `PYTHONPATH=build/python python3 -c "import mdnpg"`
# works after `cmake --build --preset release`. Optional: without pybind11 (or the Python
# headers) the module is skipped with a message, never an error; .ci/setup.sh --tests installs
# pybind11-dev, python3-dev, python3-numpy and python3-pytest, so CI always builds it.
#
# The interpreter: Debian's /usr/bin/python3, the one its python3-numpy and python3-pytest serve,
# not whatever python3 comes first on PATH (a pyenv shim on the development machine). We set
# Python3_EXECUTABLE to /usr/bin/python3 as the default when it exists (a cache entry, so
# -DPython3_EXECUTABLE=... chooses another); FindPython then takes exactly that interpreter and
# its headers. (The other tests' find_package(Python3) reuses the cached choice: one interpreter
# for the whole build.)
if(NOT MDNPG_BUILD_PYTHON)
  message(STATUS "MDNPG_BUILD_PYTHON is OFF: the Python module mdnpg is not built")
  return()
endif()
if(MDNPG_SANITIZE)
  # An instrumented extension loads only into a python3 with the sanitizer runtime preloaded.
  message(STATUS "MDNPG_SANITIZE: the Python module mdnpg is not built in a sanitizer build")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "Python interpreter the mdnpg module is built for (default: Debian's, where python3-numpy lives)")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_Development.Module_FOUND)
  message(STATUS "Python headers not found: the Python module mdnpg is not built (apt-get install python3-dev)")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module mdnpg is not built (apt-get install pybind11-dev)")
  return()
endif()
message(STATUS "Python module mdnpg: pybind11 ${pybind11_VERSION}, ${Python3_EXECUTABLE} (${Python3_VERSION})")

set(MDNPG_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)

file(GLOB MDNPG_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation and no stripping (a debuggable module, a shorter build);
# the module's own symbols are hidden (pybind11 sets -fvisibility=hidden).
pybind11_add_module(mdnpg_python MODULE NO_EXTRAS ${MDNPG_PYTHON_SOURCES})
set_target_properties(mdnpg_python PROPERTIES OUTPUT_NAME _mdnpg LIBRARY_OUTPUT_DIRECTORY ${MDNPG_PYTHON_DIR}/mdnpg)
target_compile_definitions(mdnpg_python PRIVATE MDNPG_VERSION="${PROJECT_VERSION}")
# The libraries are position-independent (CMAKE_POSITION_INDEPENDENT_CODE in the top-level
# CMakeLists.txt); --exclude-libs keeps their symbols out of the module's dynamic symbol table.
target_link_libraries(mdnpg_python PRIVATE mdnpg::core mdnpg::tabular mdnpg_warnings)
mdnpg_precompile(mdnpg_python DEPS mdnpg::core)
target_link_options(mdnpg_python PRIVATE -Wl,--exclude-libs,ALL)

# The pure-Python files of the package, copied into the build tree (re-copied when they change).
file(GLOB MDNPG_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mdnpg/*.py)
foreach(f ${MDNPG_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${MDNPG_PYTHON_DIR}/mdnpg/${name} COPYONLY)
endforeach()
