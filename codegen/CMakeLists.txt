# Host tool: weights in, fixed C++ graph out. Never part of the device build, except
# xfeat_codegen_model (XFeat's layer table) and xfeat_kernel_configs (the kernel configuration
# table), both dependency-free, which the kernel tests use everywhere.
add_subdirectory(model)    # xfeat_codegen_model: layer table, TensorMap, BatchNorm folding
add_subdirectory(configs)  # xfeat_kernel_configs: which kernel runs each op, its layout, tile and split

if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(io)   # xfeat_codegen_io: zip, restricted unpickler, checkpoint and ONNX readers

  add_library(xfeat_codegen_lib STATIC
    graph/graph_builder.cc
    graph/xfeat_graph_builder.cc
    graph/xfeat_dense_graph_builder.cc
    planner/arena_planner.cc
    planner/plan_graph.cc
    emit/kernel_selection.cc
    emit/weight_packer.cc
    emit/cpp_emitter.cc
    emit/op_split.cc
    emit/dense_graph_emitter.cc
    emit/fine_matcher_emitter.cc
    emit/plan_report.cc
    emit/output_files.cc
    load_weights.cc)
  target_include_directories(xfeat_codegen_lib PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(xfeat_codegen_lib PUBLIC xfeat_codegen_io xfeat_codegen_model xfeat_kernel_configs)

  add_executable(xfeat-codegen main.cc)
  target_link_libraries(xfeat-codegen PRIVATE xfeat_codegen_lib)
endif()
