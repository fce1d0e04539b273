find_package(GTest REQUIRED)

# xfeat_add_test(NAME SOURCES ... LIBS ...): one GoogleTest binary, one ctest entry. ctest passes
# XFEAT_SHARED so tests find ../shared; CI=true turns a missing shared file into a failure.
function(xfeat_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "XFEAT_SHARED=${XFEAT_SHARED}")
endfunction()

# codegen, planner and the fuzzers test the host generator, which cross builds do not build.
set(_host_only codegen planner fuzz)
foreach(area codegen planner kernels postprocess image runtime match track stream capture platform golden cli fuzz)
  if(CMAKE_CROSSCOMPILING AND area IN_LIST _host_only)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
