# Runs xfeat-codegen at build time and compiles its output into `xfeat_model`.
#
# Weights: XFEAT_WEIGHTS (a checkpoint or ONNX files, ;-separated), by default weights/xfeat.pt in
# the source tree if present, else $XFEAT_SHARED/weights/xfeat.pt. Without weights configuration
# stops here: the runtime has no meaning without them.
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
  set(_xfeat_codegen "${XFEAT_HOST_CODEGEN}")
else()
  set(_xfeat_codegen $<TARGET_FILE:xfeat-codegen>)
endif()

if(NOT XFEAT_FRAME_SIZE MATCHES "^([0-9]+)x([0-9]+)$")
  message(FATAL_ERROR "XFEAT_FRAME_SIZE must be WxH, got '${XFEAT_FRAME_SIZE}'")
endif()

set(_gen "${CMAKE_BINARY_DIR}/generated")
file(MAKE_DIRECTORY "${_gen}")
set(_weight_args)
foreach(_w IN LISTS XFEAT_WEIGHTS)
  list(APPEND _weight_args --weights "${_w}")
endforeach()
set(_gen_outputs
  "${_gen}/xfeat_model.h" "${_gen}/xfeat_weights.cc"
  "${_gen}/xfeat_graph_${XFEAT_FRAME_SIZE}.cc" "${_gen}/plan.json")
add_custom_command(
  OUTPUT ${_gen_outputs}
  COMMAND ${_xfeat_codegen} ${_weight_args} --frame-size ${XFEAT_FRAME_SIZE} --out "${_gen}"
  DEPENDS ${XFEAT_WEIGHTS} $<$<NOT:$<BOOL:${CMAKE_CROSSCOMPILING}>>:xfeat-codegen>
  COMMENT "xfeat-codegen: ${XFEAT_FRAME_SIZE} graph from ${XFEAT_WEIGHTS}"
  VERBATIM)

add_library(xfeat_model STATIC "${_gen}/xfeat_weights.cc" "${_gen}/xfeat_graph_${XFEAT_FRAME_SIZE}.cc")
target_include_directories(xfeat_model PUBLIC "${_gen}" ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_model PUBLIC xfeat_kernels)
# The weights file is one large initialiser: optimising it is wasted time.
set_source_files_properties("${_gen}/xfeat_weights.cc" PROPERTIES COMPILE_OPTIONS "-O0;-g0")
set(XFEAT_PLAN_JSON "${_gen}/plan.json")
