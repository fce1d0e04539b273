# The build's own model, `xfeat_model`, made by xfeat_generate_model (cmake/XfeatGenerateModel.cmake,
# which board projects get from find_package(xfeat-edge)) for XFEAT_FRAME_SIZE and XFEAT_ISA.
#
# Weights: XFEAT_WEIGHTS (a checkpoint or ONNX files, ;-separated), by default weights/xfeat.pt in
# the source tree if present, else $XFEAT_SHARED/weights/xfeat.pt. Without weights configuration
# stops here: the runtime has no meaning without them.
include(${CMAKE_CURRENT_LIST_DIR}/XfeatGenerateModel.cmake)
if(NOT XFEAT_WEIGHTS)
  if(EXISTS "${PROJECT_SOURCE_DIR}/weights/xfeat.pt")
    set(_xfeat_weights_default "${PROJECT_SOURCE_DIR}/weights/xfeat.pt")
  elseif(EXISTS "${XFEAT_SHARED}/weights/xfeat.pt")
    set(_xfeat_weights_default "${XFEAT_SHARED}/weights/xfeat.pt")
  else()
    message(FATAL_ERROR
      "XFeat weights not found: neither ${PROJECT_SOURCE_DIR}/weights/xfeat.pt nor "
      "${XFEAT_SHARED}/weights/xfeat.pt exists.\n"
      "Get the official checkpoint with `weights/fetch_xfeat_pt.sh` (see weights/README.md), "
      "or point -DXFEAT_WEIGHTS=/path/to/xfeat.pt (or an ONNX export) at a copy, "
      "or set XFEAT_SHARED to the folder holding weights/xfeat.pt.")
  endif()
  set(XFEAT_WEIGHTS "${_xfeat_weights_default}" CACHE STRING "XFeat weight files (.pt or .onnx, ;-separated)")
endif()
foreach(_w IN LISTS XFEAT_WEIGHTS)
  if(NOT EXISTS "${_w}")
    message(FATAL_ERROR "XFEAT_WEIGHTS names ${_w}, which does not exist (see weights/README.md)")
  endif()
endforeach()

# Cross builds run a codegen built for the build host (XFEAT_HOST_CODEGEN), not the target's.
if(CMAKE_CROSSCOMPILING)
  if(NOT XFEAT_HOST_CODEGEN)
    message(FATAL_ERROR "Cross build: set -DXFEAT_HOST_CODEGEN=<host build>/bin/xfeat-codegen")
  endif()
  set(_xfeat_codegen "${XFEAT_HOST_CODEGEN}")  # a rebuilt host codegen regenerates
else()
  set(_xfeat_codegen xfeat-codegen)
endif()

xfeat_generate_model(TARGET xfeat_model FRAME_SIZE "${XFEAT_FRAME_SIZE}" ISA "${XFEAT_ISA}"
  WEIGHTS ${XFEAT_WEIGHTS} CODEGEN ${_xfeat_codegen} OUTPUT_DIR "${PROJECT_BINARY_DIR}/generated")
set(XFEAT_PLAN_JSON "${PROJECT_BINARY_DIR}/generated/plan.json")
