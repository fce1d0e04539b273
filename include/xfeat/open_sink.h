// Opening a match sink from the URI the user gave (see sink_uri.h for the forms). Errors name the
// URI and the reason: unknown scheme, bad port, address that cannot be bound, unwritable path.
#pragma once

#include <memory>

#include "xfeat/match_sink.h"
#include "xfeat/sink_options.h"

namespace xfeat::stream {

Status open_sink(const char* uri, const SinkOptions& options, std::unique_ptr<MatchSink>* out);

}  // namespace xfeat::stream
