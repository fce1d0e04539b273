// Seeds for fuzz_http_request: requests the live view's server accepts, and the shapes it refuses.
#pragma once

#include "tests/fuzz/seeds/seed_corpus.h"

namespace xfeat::fuzz {

Corpus http_request_corpus();

}  // namespace xfeat::fuzz
