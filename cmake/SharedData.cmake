# One setting locates the read-only shared material (weights, goldens, data): XFEAT_SHARED,
# from the CMake cache or the environment, default ../shared beside the source tree.
if(NOT DEFINED XFEAT_SHARED)
  if(DEFINED ENV{XFEAT_SHARED})
    set(_xfeat_shared_default "$ENV{XFEAT_SHARED}")
  else()
    set(_xfeat_shared_default "${PROJECT_SOURCE_DIR}/../shared")
  endif()
  get_filename_component(_xfeat_shared_default "${_xfeat_shared_default}" ABSOLUTE)
  set(XFEAT_SHARED "${_xfeat_shared_default}" CACHE PATH "Shared weights, goldens and data")
endif()
