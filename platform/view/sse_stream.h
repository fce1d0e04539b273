// Server-Sent Events (text/event-stream): named events whose data is one line of JSON. The match
// stream's JSON Lines records (docs/stream-format.md) are single lines, so each becomes one event
// unchanged.
#pragma once

#include <cstddef>
#include <cstdint>

namespace xfeat::view {

constexpr char kSseContentType[] = "text/event-stream";
constexpr size_t kSseEventOverheadBytes = 32;  // "event: NAME\ndata: " and the blank line

// Appends "event: NAME\ndata: LINE\n\n" at out[*size, cap), LINE being data[0, n) without a final
// '\n'. False, *size unchanged, when it does not fit or the line holds another line break.
bool append_sse_event(const char* name, const char* data, size_t n, uint8_t* out, size_t cap, size_t* size);

}  // namespace xfeat::view
