// skip_blocks_below__neon (peak_scan_neon.h): the candidates scan's 16-pixel block test.
#include <arm_neon.h>

#include "runtime/postprocess/arm/peak_scan_neon.h"

namespace xfeat {

int skip_blocks_below__neon(const float* row, int x, int w, float threshold) {
  int blocks = (w - x) / 16;
  if (blocks <= 0) return x;
  const float* p = row + x;
  const float32x4_t t = vdupq_n_f32(threshold);
  asm volatile(
      "1:\n"
      "ldp q0, q1, [%[p]]\n ldp q2, q3, [%[p], #32]\n"
      "fcmgt v0.4s, v0.4s, %[t].4s\n fcmgt v1.4s, v1.4s, %[t].4s\n"
      "fcmgt v2.4s, v2.4s, %[t].4s\n fcmgt v3.4s, v3.4s, %[t].4s\n"
      "orr v0.16b, v0.16b, v1.16b\n orr v2.16b, v2.16b, v3.16b\n orr v0.16b, v0.16b, v2.16b\n"
      "umaxv s0, v0.4s\n fmov w9, s0\n cbnz w9, 2f\n"
      "add %[p], %[p], #64\n subs %w[blocks], %w[blocks], #1\n b.ne 1b\n"
      "2:\n"
      : [p] "+r"(p), [blocks] "+r"(blocks)
      : [t] "w"(t)
      : "cc", "memory", "x9", "v0", "v1", "v2", "v3");
  return static_cast<int>(p - row);
}

}  // namespace xfeat
