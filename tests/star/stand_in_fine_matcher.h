// A fine_matcher descriptor whose `run` is a test's stand-in for the generated MLP (128 inputs,
// 64 logits, no layers): the StarMatcher's refinement arithmetic on logits the test chooses.
#pragma once

#include "runtime/dense_graph_desc.h"

namespace xfeat::testing {

using FineMatcherRun = void (*)(int rows, const float* in, float* ping, float* pong, float* out, ThreadPool& pool);

inline FineMatcherDesc stand_in_fine_matcher(FineMatcherRun run) {
  FineMatcherDesc d{};
  d.available = true;
  d.input_dim = 128;
  d.output_dim = 64;
  d.hidden_dim = 512;
  d.layer_count = 0;
  d.run = run;
  return d;
}

}  // namespace xfeat::testing
