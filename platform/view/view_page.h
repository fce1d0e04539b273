// The live view's page (view_page.html), embedded in the binary at build time by
// cmake/embed_text.cmake: boards are often offline, so the page loads nothing from elsewhere.
#pragma once

#include <cstddef>

namespace xfeat::view {

extern const char* const kViewPage;  // NUL-terminated
extern const size_t kViewPageSize;  // bytes, without a terminating NUL

}  // namespace xfeat::view
