# The `xfeat` program. Shared pieces (option parsing, image frames) are a library so that bench/
# and tests link them too.
add_library(xfeat_cli_support STATIC command_line.cc image_frame.cc)
target_include_directories(xfeat_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_cli_support PUBLIC xfeat_platform xfeat_image)

add_executable(xfeat
  main.cc
  extract_command.cc
  match_command.cc
  star_match.cc
  track_command.cc
  devices_command.cc)
target_link_libraries(xfeat PRIVATE
  xfeat_cli_support xfeat_pipeline xfeat_bench xfeat_runtime xfeat_star xfeat_model xfeat_platform xfeat_capture xfeat_stream)
