# The tubempc Python module (`import tubempc`): pybind11 bindings over the C++ library, built into
# build/<preset>/python/tubempc/ (PYTHONPATH=build/release/python) and installed by
# `cmake --install` into <prefix>/${TUBEMPC_PYTHON_INSTALL_DIR}. Skipped, with a message, when the
# Python headers or pybind11 are missing (Debian: python3-dev, pybind11-dev; .ci/setup installs them).
#
# The interpreter: Debian's /usr/bin/python3 unless Python3_EXECUTABLE is given, because numpy,
# pytest and matplotlib come from Debian packages and a pyenv shim earlier on PATH lacks them.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
if(NOT Python3_Development.Module_FOUND)
  message(STATUS "Python headers not found (Debian: python3-dev): the tubempc Python module and its tests are skipped")
  return()
endif()
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found (Debian: pybind11-dev): the tubempc Python module and its tests are skipped")
  return()
endif()

# NO_EXTRAS: no link-time optimisation (the library it links is not LTO-compiled; LTO only lengthened the link).
pybind11_add_module(tubempc_python MODULE NO_EXTRAS
  module.cpp
  conversions.cpp
  errors.cpp
  scenarios.cpp
  runs.cpp
  sets.cpp
  qp.cpp
  studies.cpp
  fit.cpp)
set_target_properties(tubempc_python PROPERTIES OUTPUT_NAME _tubempc
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/tubempc)
target_compile_definitions(tubempc_python PRIVATE TUBEMPC_VERSION="${PROJECT_VERSION}")
target_link_libraries(tubempc_python PRIVATE tubempc_robot_studies tubempc_report tubempc_fit tubempc_experiment
                      tubempc_io tubempc_exact tubempc_warnings)
if(TARGET tubempc_robot)
  target_compile_definitions(tubempc_python PRIVATE TUBEMPC_HAVE_ROBOT=1)
endif()
add_dependencies(tubempc_python include_direction)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/__init__.py ${PROJECT_BINARY_DIR}/python/tubempc/__init__.py COPYONLY)

set(TUBEMPC_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the tubempc Python package, relative to the prefix")
install(TARGETS tubempc_python LIBRARY DESTINATION ${TUBEMPC_PYTHON_INSTALL_DIR}/tubempc)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/__init__.py DESTINATION ${TUBEMPC_PYTHON_INSTALL_DIR}/tubempc)
# For the tests (verification/CMakeLists.txt).
set(TUBEMPC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "the build tree's Python package folder")
set(TUBEMPC_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the interpreter the module is built for")
