# SPDX-License-Identifier: Apache-2.0
# The fbsched Python package (docs/python.md): fbsched/__init__.py around the
# pybind11 module fbsched._fbsched, for Debian's python3 (with numpy). In the
# build tree it is <build>/python/fbsched (PYTHONPATH=<build>/python); installed
# into <prefix>/${FBSCHED_PYTHON_INSTALL_DIR}.
# Debian's interpreter, not a pyenv one first on PATH: the module is built for
# the Python whose numpy it uses. Override with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "fbsched: pybind11 not found (Debian: pybind11-dev); no Python module")
  return()
endif()

set(FBSCHED_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where the fbsched Python package is installed, relative to the prefix (Debian's python3 \
looks in /usr/lib/python3/dist-packages)")

# A shared module links the static libraries, so they are position-independent
# (this also lets a plug-in link them). The linker names any that is missing.
foreach(t fbsched_core fbsched_kernel fbsched_sched fbsched_plugin fbsched_yaml fbsched_config
          fbsched_fuzzy fbsched_sim fbsched_report fbsched_policies)
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

set(_pkg ${PROJECT_BINARY_DIR}/python/fbsched)
pybind11_add_module(fbsched_python NO_EXTRAS module.cpp)
target_link_libraries(fbsched_python PRIVATE fbsched::sim fbsched::policies fbsched::plugin
  fbsched::config fbsched::version fbsched::warnings)
set_target_properties(fbsched_python PROPERTIES OUTPUT_NAME _fbsched
  LIBRARY_OUTPUT_DIRECTORY ${_pkg})
configure_file(fbsched/__init__.py ${_pkg}/__init__.py COPYONLY)
set(FBSCHED_PYTHON_PATH ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
set(FBSCHED_PYTHON_EXECUTABLE ${Python_EXECUTABLE} PARENT_SCOPE)

install(TARGETS fbsched_python LIBRARY DESTINATION ${FBSCHED_PYTHON_INSTALL_DIR}/fbsched
  COMPONENT runtime)
install(FILES fbsched/__init__.py DESTINATION ${FBSCHED_PYTHON_INSTALL_DIR}/fbsched
  COMPONENT runtime)
