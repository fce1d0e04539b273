# The live view (platform/view): request parser and routes, formats, the hand-over from the
# tracker, and the server against bad clients. The allocation test has its own binary: it
# replaces the global allocation functions.
find_package(Threads REQUIRED)
xfeat_add_test(test_view
  SOURCES
    http_request_test.cc
    view_formats_test.cc
  LIBS xfeat_view xfeat_jpeg
  TIMEOUT 60)
xfeat_add_test(test_view_server
  SOURCES view_server_test.cc
  LIBS xfeat_view Threads::Threads
  TIMEOUT 120)
xfeat_add_test(test_view_feed
  SOURCES view_feed_test.cc
  LIBS xfeat_view Threads::Threads
  TIMEOUT 60)
