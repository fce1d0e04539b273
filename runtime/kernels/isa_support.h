// Whether this CPU runs the kernels of an ISA, by the names codegen's --isa takes (generic, neon,
// avx512). Generated graphs record their ISA (GraphDesc::isa), and the extractors refuse a graph this
// CPU cannot run with an error instead of dying on an illegal instruction.
#pragma once

#include "xfeat/status.h"

namespace xfeat::kernels {

// generic: always. neon: on aarch64 (AdvSIMD is part of ARMv8-A). avx512: on x86-64 with
// AVX-512F. Anything else: false.
bool cpu_runs_isa(const char* isa);

// ok, or the error an extractor gives for graph `graph_name` built for kernels of `isa`.
Status check_cpu_runs_graph(const char* graph_name, const char* isa);

}  // namespace xfeat::kernels
