#include "runtime/kernels/isa_support.h"

#include <cstring>

namespace xfeat::kernels {

bool cpu_runs_isa(const char* isa) {
  if (std::strcmp(isa, "generic") == 0) return true;
#if defined(__aarch64__)
  if (std::strcmp(isa, "neon") == 0) return true;
#endif
#if defined(__x86_64__)
  if (std::strcmp(isa, "avx512") == 0) return __builtin_cpu_supports("avx512f");
#endif
  return false;
}

Status check_cpu_runs_graph(const char* graph_name, const char* isa) {
  if (cpu_runs_isa(isa)) return Status::ok();
  return Status::error("graph %s was generated for %s kernels, which this CPU cannot run; rebuild with "
                       "-DXFEAT_ISA=generic (or the ISA of this CPU)",
                       graph_name, isa);
}

}  // namespace xfeat::kernels
