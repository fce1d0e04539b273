# GoogleTest: the build host's libgtest-dev natively. Cross builds build it for the target from
# the sources of Debian's googletest package (/usr/src/googletest), unless the sysroot has one.
if(CMAKE_CROSSCOMPILING)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    set(XFEAT_GTEST_SOURCE_DIR "/usr/src/googletest/googletest" CACHE PATH
        "GoogleTest sources for cross builds (Debian package googletest)")
    if(NOT EXISTS "${XFEAT_GTEST_SOURCE_DIR}/CMakeLists.txt")
      message(FATAL_ERROR "Cross build: no GoogleTest for the target and no sources at ${XFEAT_GTEST_SOURCE_DIR} "
                          "(apt install googletest, or scripts/install-deps.sh --cross-aarch64)")
    endif()
    set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
    set(gtest_force_shared_crt OFF CACHE BOOL "" FORCE)
    add_subdirectory("${XFEAT_GTEST_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/googletest" EXCLUDE_FROM_ALL)
    foreach(_t gtest gtest_main)
      target_compile_options(${_t} PRIVATE -w)  # third-party code, not under our -Werror
      if(NOT TARGET GTest::${_t})  # GoogleTest 1.11+ defines these aliases itself
        add_library(GTest::${_t} ALIAS ${_t})
      endif()
    endforeach()
  endif()
else()
  find_package(GTest REQUIRED)
endif()

# Cross builds run every test under CMAKE_CROSSCOMPILING_EMULATOR (toolchains/aarch64-linux-gnu.cmake),
# and so must tests that start a program of the build: XFEAT_TEST_EMULATOR, as one command line.
set(_xfeat_test_emulator "")
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " _xfeat_test_emulator)
endif()

# xfeat_add_test(NAME SOURCES ... LIBS ...): one GoogleTest binary, one ctest entry. ctest passes
# XFEAT_SHARED so tests find ../shared; CI=true turns a missing shared file into a failure.
function(xfeat_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name})
  if(_xfeat_test_emulator)  # tests/support/run_command.h runs target programs through it
    target_compile_definitions(${name} PRIVATE "XFEAT_TEST_EMULATOR=\"${_xfeat_test_emulator}\"")
  endif()
  # A limit that only catches hangs: under the emulator a frame takes seconds, and on CI's two
  # loaded cores the longest suite (test_track_cli) has needed up to 450-550 s.
  if(NOT T_TIMEOUT AND _xfeat_test_emulator)
    set(T_TIMEOUT 1500)
  elseif(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "XFEAT_SHARED=${XFEAT_SHARED}")
endfunction()

# codegen, planner and the fuzzers test the host generator, which cross builds do not build.
# python: the module is a host build's (python/CMakeLists.txt). public_headers: the installed API.
set(_host_only codegen planner fuzz python)
foreach(area codegen planner kernels postprocess image runtime match star track pipeline stream capture platform view golden cli fuzz
    python public_headers)
  if(CMAKE_CROSSCOMPILING AND area IN_LIST _host_only)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
