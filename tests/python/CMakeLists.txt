# The xfeat_edge Python module (python/) imported from the build tree by Debian's python3.
if(NOT TARGET xfeat_edge)
  return()
endif()
add_test(NAME test_python_bindings
  COMMAND ${XFEAT_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_xfeat_edge.py)
set_tests_properties(test_python_bindings PROPERTIES TIMEOUT 300 ENVIRONMENT
  "PYTHONPATH=$<TARGET_FILE_DIR:xfeat_edge>;XFEAT_CLI=$<TARGET_FILE:xfeat>;XFEAT_SHARED=${XFEAT_SHARED}")
