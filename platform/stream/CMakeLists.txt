# The match stream: TrackFrame -> JSON Lines or binary frames (docs/stream-format.md) -> a sink
# (stdout, file, TCP server). POSIX sockets only; no dependency beyond the runtime headers.
add_library(xfeat_stream STATIC
  crc32.cc
  byte_ring.cc
  binary_format.cc
  binary_decoder.cc
  jsonl_format.cc
  jsonl_parser.cc
  frame_encoder.cc
  sink_log.cc
  sink_uri.cc
  fd_sink.cc
  listen_socket.cc
  tcp_sink.cc
  open_sink.cc)
target_include_directories(xfeat_stream PRIVATE ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(xfeat_stream PUBLIC Threads::Threads)  # the TCP sink's I/O thread
