# The installed library: xfeat::* targets (also as aliases in this tree, for add_subdirectory
# users), cmake --install rules in GNUInstallDirs places, xfeat-edgeConfig.cmake with its version
# file and exported targets, the xfeat-edge.pc pkg-config file (CPack: cmake/Packaging.cmake).
#
#   cmake --install build --prefix /opt/xfeat      # then, in a board project:
#   find_package(xfeat-edge REQUIRED)               # CMAKE_PREFIX_PATH=/opt/xfeat
#   target_link_libraries(app PRIVATE xfeat::pipeline xfeat::model)
#   pkg-config --cflags --libs xfeat-edge           # PKG_CONFIG_PATH=/opt/xfeat/lib/.../pkgconfig

# The libraries (the generated model, xfeat::model, joins at the end of CMakeLists.txt).
set(_xfeat_libraries xfeat_pipeline xfeat_capture xfeat_stream xfeat_platform xfeat_star xfeat_runtime xfeat_track
  xfeat_match xfeat_postprocess xfeat_image xfeat_kernels xfeat_threads)
foreach(_t IN LISTS _xfeat_libraries)
  string(REGEX REPLACE "^xfeat_" "" _name ${_t})
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_name})
  target_link_libraries(${_t} PUBLIC xfeat_headers)
  add_library(xfeat::${_name} ALIAS ${_t})
endforeach()
foreach(_t xfeat_headers xfeat_model_support)
  string(REGEX REPLACE "^xfeat_" "" _name ${_t})
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_name})
  add_library(xfeat::${_name} ALIAS ${_t})
endforeach()

set(XFEAT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/xfeat-edge")
# The libcamera source (platform/capture) makes libcamera a dependency of the static capture library.
get_target_property(_capture_links xfeat_capture LINK_LIBRARIES)
set(XFEAT_WITH_LIBCAMERA OFF)
if("PkgConfig::LIBCAMERA" IN_LIST _capture_links)
  set(XFEAT_WITH_LIBCAMERA ON)
endif()

# xfeat_install_libraries(targets...): installs (and exports) more libraries of this tree.
function(xfeat_install_libraries)
  install(TARGETS ${ARGN} EXPORT xfeat-edgeTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()
xfeat_install_libraries(${_xfeat_libraries} xfeat_headers xfeat_model_support)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/xfeat DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The private headers generated model code includes (runtime/kernels, runtime/threads,
# runtime/dense_graph_desc.h), for xfeat_generate_model in board projects. Not an API.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/runtime DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/xfeat/internal
  FILES_MATCHING PATTERN "*.h")

include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/xfeat-edgeConfig.cmake.in
  ${PROJECT_BINARY_DIR}/xfeat-edgeConfig.cmake INSTALL_DESTINATION ${XFEAT_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/xfeat-edgeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/xfeat-edgeConfig.cmake ${PROJECT_BINARY_DIR}/xfeat-edgeConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/XfeatGenerateModel.cmake DESTINATION ${XFEAT_INSTALL_CMAKEDIR})
# The exported targets and xfeat-edge.pc, once every installed library exists (end of the
# top-level CMakeLists.txt): xfeat_install_package_files(libraries in link order...).
function(xfeat_install_package_files)
  install(EXPORT xfeat-edgeTargets NAMESPACE xfeat:: DESTINATION ${XFEAT_INSTALL_CMAKEDIR})
  set(XFEAT_PC_LIBS "")
  foreach(_t IN LISTS ARGN)
    string(APPEND XFEAT_PC_LIBS " -l${_t}")
  endforeach()
  string(APPEND XFEAT_PC_LIBS " -lpng16 -ljpeg")  # the image decoders (platform/CMakeLists.txt)
  set(XFEAT_PC_REQUIRES "")
  if(XFEAT_WITH_LIBCAMERA)
    set(XFEAT_PC_REQUIRES "libcamera")
  endif()
  file(RELATIVE_PATH XFEAT_PC_PREFIX_FROM_PCFILEDIR "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/xfeat-edge.pc.in ${PROJECT_BINARY_DIR}/xfeat-edge.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/xfeat-edge.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
