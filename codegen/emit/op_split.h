// How the generated code shares one op among the threads of the runtime's ThreadPool: which
// dimension is cut into contiguous ranges, and at what granularity, by the split rule and grain of
// the op's kernel configuration (codegen/configs/kernel_config.h). The emitter turns a split op
// into `pool.parallel_for(n, grain, [&](int b, int e) { kernel(range [b, e)); })`, a sub-call of
// the same kernel with offset pointers, so every element is computed by the same code whatever
// the thread count: results are bit-identical at 1, 2, 3 or 4 threads.
#pragma once

#include "codegen/configs/kernel_config.h"
#include "codegen/graph/graph.h"

namespace xfeat::codegen {

enum class SplitDim {
  kNone,         // one call on the calling thread (ops whose kernels take no sub-range)
  kOutChannels,  // convolutions: a range of output channels, weights and bias offset with it
  kChannels,     // per-channel ops (resize, instance norm, pooling of several channels)
  kRows,         // output rows of a single plane (the frame conversion, pooling of one channel)
  kElements,     // elementwise ops over the flat tensor
};

struct OpSplit {
  SplitDim dim = SplitDim::kNone;
  int n = 0;      // the split dimension's extent
  int grain = 1;  // range boundaries are multiples of this (except n)
  bool split() const { return dim != SplitDim::kNone; }
};

// The split of `op` run by `kernel` (its row of the table: select_kernel).
OpSplit choose_split(const Graph& g, const Op& op, const KernelConfig& kernel);
const char* split_dim_name(SplitDim dim);  // "out_channels", "channels", "rows", "elements", "none"

}  // namespace xfeat::codegen
