#include "platform/view/view_routes.h"

#include <cstring>

namespace xfeat::view {
namespace {

bool equals(const char* s, size_t n, const char* literal) {
  return n == std::strlen(literal) && std::memcmp(s, literal, n) == 0;
}

}  // namespace

RouteMatch find_route(const char* method, size_t method_size, const char* path, size_t path_size) {
  static constexpr struct {
    const char* path;
    Route route;
  } kRoutes[] = {
      {"/", Route::kPage},
      {"/index.html", Route::kPage},
      {"/stream.mjpg", Route::kMjpegStream},
      {"/tracks", Route::kTrackEvents},
      {"/stats", Route::kStats},
  };
  RouteMatch m;
  m.status = 404;
  for (const auto& r : kRoutes)
    if (equals(path, path_size, r.path)) {
      m.status = 0;
      m.route = r.route;
    }
  if (m.status != 0) return m;
  const bool get = equals(method, method_size, "GET");
  m.head_only = equals(method, method_size, "HEAD");
  if (!get && !m.head_only) m.status = 405;
  return m;
}

}  // namespace xfeat::view
