// Fully connected layer over a batch of rows (a GEMM with bias and clamp fused):
//   out[r][o] = clamp(bias[o] + sum_i in[r][i] * W[o][i], out_min, out_max)
// with W stored transposed, weights_t[i][o] = W[o][i] (codegen packs it so). The specification
// for every optimised linear kernel; XFeat's fine_matcher MLP is five of these.
//
// Layout: in is rows x in_dim, out is rows x out_dim, both row-major; weights_t is in_dim x
// out_dim ("K x N", the GEMM B-matrix layout), so a weight row is contiguous along the outputs.
// Loop order: a block of kColumnBlock outputs is finished for all rows before the next, so its
// weight panel (in_dim x kColumnBlock, 128 KiB at in_dim 512) stays in L2 while kRowBlock rows
// share each load of it; each output accumulates bias + products in ascending i, in place, along
// contiguous outputs, which GCC -O3 vectorises.
#include "runtime/kernels/generic/kernels.h"

#include <algorithm>
#include <cassert>

namespace xfeat::kernels {
namespace {

constexpr int kRowBlock = 8;
constexpr int kColumnBlock = 64;

template <int block_rows>
void linear_block(int in_dim, const float* __restrict in, int out_dim, int cols, const float* __restrict weights_t,
                  const float* __restrict bias, float* __restrict out, float out_min, float out_max) {
  float* __restrict row[block_rows];
  const float* __restrict src[block_rows];
  for (int r = 0; r < block_rows; ++r) {
    row[r] = out + static_cast<size_t>(r) * out_dim;
    src[r] = in + static_cast<size_t>(r) * in_dim;
    for (int o = 0; o < cols; ++o) row[r][o] = bias[o];
  }
  for (int i = 0; i < in_dim; ++i) {
    const float* __restrict w = weights_t + static_cast<size_t>(i) * out_dim;
    for (int r = 0; r < block_rows; ++r) {
      const float a = src[r][i];
      for (int o = 0; o < cols; ++o) row[r][o] += a * w[o];
    }
  }
  for (int r = 0; r < block_rows; ++r) {
    for (int o = 0; o < cols; ++o) row[r][o] = std::min(std::max(row[r][o], out_min), out_max);
  }
}

}  // namespace

void f32_linear__generic(int rows, int in_dim, const float* in, int out_dim, const float* weights_t,
                         const float* bias, float* out, float out_min, float out_max) {
  assert(rows > 0 && in_dim > 0 && out_dim > 0);
  assert(in != nullptr && weights_t != nullptr && bias != nullptr && out != nullptr);
  assert(!(out_min > out_max));
  // out accumulates in place, so it must not overlap the input it reads.
  assert(out + static_cast<size_t>(rows) * out_dim <= in || in + static_cast<size_t>(rows) * in_dim <= out);

  for (int o0 = 0; o0 < out_dim; o0 += kColumnBlock) {
    const int cols = std::min(kColumnBlock, out_dim - o0);
    int r = 0;
    for (; r + kRowBlock <= rows; r += kRowBlock) {
      linear_block<kRowBlock>(in_dim, in + static_cast<size_t>(r) * in_dim, out_dim, cols, weights_t + o0, bias + o0,
                              out + static_cast<size_t>(r) * out_dim + o0, out_min, out_max);
    }
    for (; r < rows; ++r) {
      linear_block<1>(in_dim, in + static_cast<size_t>(r) * in_dim, out_dim, cols, weights_t + o0, bias + o0,
                      out + static_cast<size_t>(r) * out_dim + o0, out_min, out_max);
    }
  }
}

}  // namespace xfeat::kernels
