# Tracking: frame-to-frame (or to a reference frame) matches into persistent tracks, with RANSAC
# geometric verification (homography, fundamental matrix) in fixed-size Eigen.
# Eigen is header-only and architecture-independent: a cross build may take the build host's copy
# (the aarch64 toolchain otherwise searches packages only under its sysroot).
find_package(Eigen3 REQUIRED NO_MODULE CMAKE_FIND_ROOT_PATH_BOTH)
add_library(xfeat_track STATIC
  homography_dlt.cc
  fundamental_solvers.cc
  geometric_verifier.cc
  image_pyramid.cc
  lk_tracker.cc
  tracker.cc)
target_include_directories(xfeat_track PRIVATE ${PROJECT_SOURCE_DIR})
# Eigen stays inside the build: no installed header uses it (tests of the verifier do).
target_link_libraries(xfeat_track PUBLIC xfeat_match xfeat_kernels xfeat_image $<BUILD_INTERFACE:Eigen3::Eigen>)
