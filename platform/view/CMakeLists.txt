# The live view (`xfeat track --view HOST:PORT`): an HTTP/1.1 server on its own thread serving
# one embedded page, the frames as MJPEG and the tracks as Server-Sent Events. POSIX sockets,
# libjpeg-turbo and the match stream's formats; nothing else.
include(${PROJECT_SOURCE_DIR}/cmake/Jpeg.cmake)
find_package(Threads REQUIRED)

set(page_source ${CMAKE_CURRENT_SOURCE_DIR}/view_page.html)
set(page_cc ${CMAKE_CURRENT_BINARY_DIR}/view_page.cc)
add_custom_command(OUTPUT ${page_cc}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${page_source} -DOUTPUT=${page_cc} -DNAMESPACE=xfeat::view
          -DNAME=kViewPage -DSIZE_NAME=kViewPageSize -DHEADER=platform/view/view_page.h
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  DEPENDS ${page_source} ${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake
  COMMENT "Embedding the live view page")

# The request parser and the routes alone: what the fuzzer links (tests/fuzz).
add_library(xfeat_http_request STATIC http_request.cc view_routes.cc)
target_include_directories(xfeat_http_request PUBLIC ${PROJECT_SOURCE_DIR})

add_library(xfeat_view STATIC
  http_response.cc
  jpeg_encoder.cc
  view_feed.cc
  view_stats.cc
  mjpeg_stream.cc
  sse_stream.cc
  view_connection.cc
  view_server.cc
  ${page_cc})
target_include_directories(xfeat_view PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_view PUBLIC xfeat_http_request xfeat_stream Threads::Threads PRIVATE xfeat_jpeg)
