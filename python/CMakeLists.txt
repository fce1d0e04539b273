# The xfeat_edge Python module (pybind11, Debian python3-pybind11), for the build host's Python 3:
# built into <build>/python, installed into the system's site-packages layout. Cross builds
# leave it out (no target Python), and so does a build without pybind11.
option(XFEAT_PYTHON "Build the xfeat_edge Python module" ON)
if(NOT XFEAT_PYTHON OR CMAKE_CROSSCOMPILING)
  return()
endif()
# Debian's python3 by default: python3-pybind11 and python3-numpy are its packages (a python3 first
# on PATH, e.g. pyenv's, may have neither).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "xfeat_edge Python module not built: needs python3-dev and python3-pybind11")
  return()
endif()
# NO_EXTRAS: no LTO (its link notes) and no stripping; the module is small either way.
pybind11_add_module(xfeat_edge NO_EXTRAS xfeat_edge_module.cc)
target_include_directories(xfeat_edge PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_edge PRIVATE xfeat_runtime xfeat_model xfeat_capture xfeat_image)
set_target_properties(xfeat_edge PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set(XFEAT_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
  "Where cmake --install puts the xfeat_edge module (relative to the prefix)")
install(TARGETS xfeat_edge LIBRARY DESTINATION ${XFEAT_PYTHON_INSTALL_DIR})
set(XFEAT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)
