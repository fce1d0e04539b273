# Host tool: weights in, fixed C++ graph out. Never part of the device build.
add_subdirectory(io)   # xfeat_codegen_io: zip, restricted unpickler, checkpoint and ONNX readers

add_library(xfeat_codegen_lib STATIC
  model/xfeat_architecture.cc
  model/folded_model.cc
  graph/xfeat_graph_builder.cc
  planner/arena_planner.cc
  planner/plan_graph.cc
  emit/weight_packer.cc
  emit/cpp_emitter.cc
  emit/plan_report.cc
  emit/output_files.cc
  load_weights.cc)
target_include_directories(xfeat_codegen_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_codegen_lib PUBLIC xfeat_codegen_io)

add_executable(xfeat-codegen main.cc)
target_link_libraries(xfeat-codegen PRIVATE xfeat_codegen_lib)
