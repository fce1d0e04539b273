# systemd units (firmware_examples/*/*.service, their ExecStart pointed at the installed xfeat)
# and CPack: one .deb per build, amd64 from a native build, arm64 from the aarch64 cross build.
#
#   (cd build && cpack -B packages)           # packages/xfeat-edge_0.1.0_amd64.deb
#   (cd build-aarch64 && cpack -B packages)   # packages/xfeat-edge_0.1.0_arm64.deb
file(GLOB _xfeat_units ${PROJECT_SOURCE_DIR}/firmware_examples/*/*.service)
foreach(_unit IN LISTS _xfeat_units)
  get_filename_component(_name ${_unit} NAME)
  # At install time, so a package (CPACK_PACKAGING_INSTALL_PREFIX) gets its own prefix.
  install(CODE "
    file(READ \"${_unit}\" _text)
    string(REPLACE \"/usr/local/bin/xfeat\" \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/xfeat\" _text \"\${_text}\")
    file(WRITE \"${PROJECT_BINARY_DIR}/systemd/${_name}\" \"\${_text}\")
    file(INSTALL \"${PROJECT_BINARY_DIR}/systemd/${_name}\" DESTINATION \"\${CMAKE_INSTALL_PREFIX}/lib/systemd/system\")")
endforeach()

if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_deb_arch arm64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_deb_arch amd64)
else()
  set(_deb_arch ${CMAKE_SYSTEM_PROCESSOR})
endif()

if(NOT PROJECT_IS_TOP_LEVEL)  # a parent project packages itself
  return()
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME xfeat-edge)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "xfeat-edge maintainers <xfeat-edge@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "XFeat feature tracking for embedded boards: library, xfeat program, systemd units")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_deb_arch})  # explicit: dpkg --print-architecture is the host's
set(CPACK_DEBIAN_PACKAGE_SECTION science)
if(CMAKE_CROSSCOMPILING)
  # dpkg-shlibdeps cannot read the target's libraries: what the cross-built programs link.
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
      "libc6 (>= 2.34), libstdc++6 (>= 12), libgcc-s1 (>= 3.0), libpng16-16 (>= 1.6), libjpeg62-turbo (>= 2.1)")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # from the ELF files: libc, libstdc++, libpng, libjpeg, libcamera, ...
endif()
# Building programs against the package (find_package, pkg-config) needs the link-time files.
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libpng-dev, libjpeg62-turbo-dev, pkg-config")
include(CPack)
