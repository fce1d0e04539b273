# xfeat_generate_model(): a model library for one frame size, generated from XFeat weights by
# xfeat-codegen at build time. The source tree makes its own `xfeat_model` with it
# (cmake/GeneratedModel.cmake); a board project gets it from find_package(xfeat-edge):
#
#   xfeat_generate_model(TARGET my_model FRAME_SIZE 640x480 ISA neon WEIGHTS /path/to/xfeat.pt)
#   target_link_libraries(my_program PRIVATE my_model xfeat::runtime)
#   // my_program: #include "xfeat_model.h" ... xfeat::model::default_graph()
#
#   TARGET      the static library to make (its header xfeat_model.h is on its include path)
#   FRAME_SIZE  WxH of the grey frames the graph takes
#   ISA         kernels the graph calls: generic, neon (aarch64 targets) or avx512 (x86-64)
#   WEIGHTS     a torch checkpoint (.pt) or ONNX export(s) of XFeat
#   CODEGEN     the xfeat-codegen program or target to run (default: the installed one, or the
#               target xfeat-codegen in the source tree)
#   OUTPUT_DIR  where the generated sources go (default: <binary dir>/<TARGET>_generated)
function(xfeat_generate_model)
  cmake_parse_arguments(M "" "TARGET;FRAME_SIZE;ISA;CODEGEN;OUTPUT_DIR" "WEIGHTS" ${ARGN})
  if(NOT M_TARGET OR NOT M_FRAME_SIZE OR NOT M_WEIGHTS)
    message(FATAL_ERROR "xfeat_generate_model: TARGET, FRAME_SIZE and WEIGHTS are required")
  endif()
  if(NOT M_FRAME_SIZE MATCHES "^([0-9]+)x([0-9]+)$")
    message(FATAL_ERROR "xfeat_generate_model: FRAME_SIZE must be WxH, got '${M_FRAME_SIZE}'")
  endif()
  if(NOT M_ISA)
    set(M_ISA generic)
  endif()
  if(NOT M_ISA MATCHES "^(generic|neon|avx512)$")
    message(FATAL_ERROR "xfeat_generate_model: ISA must be generic, neon or avx512, got '${M_ISA}'")
  endif()
  if(NOT M_CODEGEN)
    if(TARGET xfeat-codegen)
      set(M_CODEGEN xfeat-codegen)
    elseif(XFEAT_CODEGEN_EXECUTABLE)
      set(M_CODEGEN "${XFEAT_CODEGEN_EXECUTABLE}")
    else()
      message(FATAL_ERROR "xfeat_generate_model: no xfeat-codegen (pass CODEGEN)")
    endif()
  endif()
  if(TARGET ${M_CODEGEN})
    set(_codegen $<TARGET_FILE:${M_CODEGEN}>)
  else()
    set(_codegen "${M_CODEGEN}")
  endif()
  if(NOT M_OUTPUT_DIR)
    set(M_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/${M_TARGET}_generated")
  endif()
  set(_gen "${M_OUTPUT_DIR}")
  set(_size "${M_FRAME_SIZE}")
  foreach(_w IN LISTS M_WEIGHTS)
    if(NOT EXISTS "${_w}")
      message(FATAL_ERROR "xfeat_generate_model: weights ${_w} do not exist")
    endif()
  endforeach()

  file(MAKE_DIRECTORY "${_gen}")
  set(_weight_args)
  foreach(_w IN LISTS M_WEIGHTS)
    list(APPEND _weight_args --weights "${_w}")
  endforeach()
  # XFeat*: the dense graphs at scales 0.6 and 1.3, and the fine_matcher MLP.
  set(_star_sources "${_gen}/xfeat_dense_graph_${_size}_s0_6.cc" "${_gen}/xfeat_dense_graph_${_size}_s1_3.cc"
    "${_gen}/xfeat_fine_matcher.cc")
  set(_outputs "${_gen}/xfeat_model.h" "${_gen}/xfeat_weights.cc" "${_gen}/xfeat_graph_${_size}.cc"
    "${_gen}/plan.json" ${_star_sources}
    "${_gen}/plan_dense_${_size}_s0_6.json" "${_gen}/plan_dense_${_size}_s1_3.json")
  add_custom_command(
    OUTPUT ${_outputs}
    COMMAND ${_codegen} ${_weight_args} --frame-size ${_size} --isa ${M_ISA} --out "${_gen}"
    DEPENDS ${M_WEIGHTS} ${M_CODEGEN}
    COMMENT "xfeat-codegen: ${_size} graph (${M_ISA} kernels) from ${M_WEIGHTS}"
    VERBATIM)

  add_library(${M_TARGET} STATIC "${_gen}/xfeat_weights.cc" "${_gen}/xfeat_graph_${_size}.cc" ${_star_sources})
  target_include_directories(${M_TARGET} PUBLIC $<BUILD_INTERFACE:${_gen}>)
  # The generated code includes the kernel and thread-pool headers (xfeat::model_support).
  target_link_libraries(${M_TARGET} PUBLIC xfeat::model_support)
  # The weights file is one large initialiser: optimising it is wasted time.
  set_source_files_properties("${_gen}/xfeat_weights.cc" PROPERTIES COMPILE_OPTIONS "-O0;-g0")
endfunction()
