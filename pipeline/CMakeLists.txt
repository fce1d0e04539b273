# Source to tracks to stream, as a library: the loop of `xfeat track`, for programs of their own.
add_library(xfeat_pipeline STATIC
  frame_feed.cc
  lk_track_pipeline.cc
  source_pixels.cc
  sparse_track_pipeline.cc
  star_track_pipeline.cc
  track_drawing.cc
  stop_signals.cc
  track_session.cc)
target_include_directories(xfeat_pipeline PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_pipeline PUBLIC
  xfeat_runtime xfeat_star xfeat_model xfeat_platform xfeat_capture xfeat_stream)

# `--view`: the session's frames to the live view's HTTP server (platform/view).
add_library(xfeat_live_view STATIC live_view.cc)
target_link_libraries(xfeat_live_view PUBLIC xfeat_pipeline xfeat_view)
