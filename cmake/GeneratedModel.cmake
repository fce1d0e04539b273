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
  set(_xfeat_codegen_depends "${XFEAT_HOST_CODEGEN}")  # a rebuilt host codegen regenerates
else()
  set(_xfeat_codegen $<TARGET_FILE:xfeat-codegen>)
  set(_xfeat_codegen_depends xfeat-codegen)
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
# XFeat*: the dense graphs at scales 0.6 and 1.3, and the fine_matcher MLP.
set(_gen_star_sources
  "${_gen}/xfeat_dense_graph_${XFEAT_FRAME_SIZE}_s0_6.cc" "${_gen}/xfeat_dense_graph_${XFEAT_FRAME_SIZE}_s1_3.cc"
  "${_gen}/xfeat_fine_matcher.cc")
list(APPEND _gen_outputs ${_gen_star_sources}
  "${_gen}/plan_dense_${XFEAT_FRAME_SIZE}_s0_6.json" "${_gen}/plan_dense_${XFEAT_FRAME_SIZE}_s1_3.json")
add_custom_command(
  OUTPUT ${_gen_outputs}
  COMMAND ${_xfeat_codegen} ${_weight_args} --frame-size ${XFEAT_FRAME_SIZE} --isa ${XFEAT_ISA} --out "${_gen}"
  DEPENDS ${XFEAT_WEIGHTS} ${_xfeat_codegen_depends}
  COMMENT "xfeat-codegen: ${XFEAT_FRAME_SIZE} graph (${XFEAT_ISA} kernels) from ${XFEAT_WEIGHTS}"
  VERBATIM)

add_library(xfeat_model STATIC "${_gen}/xfeat_weights.cc" "${_gen}/xfeat_graph_${XFEAT_FRAME_SIZE}.cc"
  ${_gen_star_sources})
target_include_directories(xfeat_model PUBLIC "${_gen}" ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_model PUBLIC xfeat_kernels xfeat_threads)  # run() splits layers over a ThreadPool
# The weights file is one large initialiser: optimising it is wasted time.
set_source_files_properties("${_gen}/xfeat_weights.cc" PROPERTIES COMPILE_OPTIONS "-O0;-g0")
set(XFEAT_PLAN_JSON "${_gen}/plan.json")
