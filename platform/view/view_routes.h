// The live view's fixed routes: no file serving and no path handling, so no request can reach
// anything but these, and none changes the tracker's state (every route only reads).
//
//   /             the page (view_page.html, embedded in the binary)
//   /stream.mjpg  the frames as MJPEG (multipart/x-mixed-replace of JPEGs)
//   /tracks       Server-Sent Events: "tracks" events carry the match stream's JSON Lines records
//                 (docs/stream-format.md), "stats" events the live figures (view_stats.h)
//   /stats        the live figures once, as JSON
#pragma once

#include <cstddef>

namespace xfeat::view {

enum class Route { kPage, kMjpegStream, kTrackEvents, kStats };

struct RouteMatch {
  int status = 0;  // 0: route found; else 404 (no such path) or 405 (not GET or HEAD)
  Route route = Route::kPage;
  bool head_only = false;  // HEAD: the response head without the body
};

RouteMatch find_route(const char* method, size_t method_size, const char* path, size_t path_size);

}  // namespace xfeat::view
