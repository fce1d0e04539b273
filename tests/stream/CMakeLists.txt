# The match stream: formats (JSON Lines, binary + CRC-32), parsers, and the stdout/file/TCP sinks.
# The TCP tests have their own binary: other tests make the process ignore SIGPIPE (the stdout
# sink does), and the TCP tests must prove no SIGPIPE is raised while it is still fatal.
find_package(Threads REQUIRED)
xfeat_add_test(test_stream_format
  SOURCES
    crc32_test.cc
    byte_ring_test.cc
    jsonl_test.cc
    binary_test.cc
    sink_uri_test.cc
    file_sink_test.cc
  LIBS xfeat_stream
  TIMEOUT 60)
# The tracker's ids past 32 bits, through both encodings.
xfeat_add_test(test_stream_track_ids
  SOURCES track_id_range_test.cc
  LIBS xfeat_stream xfeat_track
  TIMEOUT 60)
xfeat_add_test(test_stream_tcp
  SOURCES tcp_sink_test.cc
  LIBS xfeat_stream Threads::Threads)
# Its own binary: it replaces the global allocation functions.
xfeat_add_test(test_stream_no_allocation
  SOURCES no_allocation_test.cc
  LIBS xfeat_stream Threads::Threads
  TIMEOUT 60)
