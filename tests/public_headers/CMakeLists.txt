# The installed API (include/xfeat/*.h) stands on its own:
#  - test_public_headers_alone: one translation unit per header, including only that header
#    (twice: include guards), compiled with nothing but include/ on the include path, so a header
#    that needs another one first or reaches into runtime/, platform/ or Eigen breaks the build;
#  - test_public_headers_private_includes: fails if a public header names a private header
#    (anything but "xfeat/...") or Eigen, even where the build would find it.
file(GLOB _public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/xfeat/*.h)
set(_units)
foreach(_h IN LISTS _public_headers)
  string(MAKE_C_IDENTIFIER ${_h} _id)
  set(_unit ${CMAKE_CURRENT_BINARY_DIR}/alone/${_id}.cc)
  file(CONFIGURE OUTPUT ${_unit} CONTENT "#include \"${_h}\"\n#include \"${_h}\"\nint ${_id}_compiles = 1;\n")
  list(APPEND _units ${_unit})
endforeach()
add_executable(test_public_headers_alone ${_units} public_headers_main.cc)
# Only the public include directory: no source tree, no generated model, no Eigen.
set_property(TARGET test_public_headers_alone PROPERTY INCLUDE_DIRECTORIES ${PROJECT_SOURCE_DIR}/include)
target_compile_options(test_public_headers_alone PRIVATE -Wall -Wextra)
add_test(NAME test_public_headers_alone COMMAND test_public_headers_alone)

add_test(NAME test_public_headers_private_includes
  COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
