// Runs a fuzz entry point without libFuzzer: over the generated seeds of every reader (each
// must survive the others' input too) and deterministic mutations of them, or over the files
// given on the command line (to replay a crash found by run_fuzzers.sh). Exits non-zero only by
// crashing, as libFuzzer would report it.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "tests/fuzz/seeds/seed_corpus.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

constexpr int kMutationsPerSeed = 300;

void run(const std::vector<uint8_t>& input) { LLVMFuzzerTestOneInput(input.data(), input.size()); }

// Truncations at fixed fractions, then byte overwrites and bit flips from a fixed-seed LCG, so
// every run (and CI) replays the same inputs.
size_t replay_with_mutations(const std::vector<uint8_t>& seed) {
  size_t runs = 0;
  run(seed);
  ++runs;
  for (size_t cut : {size_t{0}, size_t{1}, seed.size() / 4, seed.size() / 2, seed.size() - 1}) {
    if (cut < seed.size()) {
      run(std::vector<uint8_t>(seed.begin(), seed.begin() + static_cast<std::ptrdiff_t>(cut)));
      ++runs;
    }
  }
  uint64_t state = 0x9e3779b97f4a7c15ull ^ seed.size();
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(state >> 33);
  };
  for (int m = 0; m < kMutationsPerSeed && !seed.empty(); ++m) {
    std::vector<uint8_t> mutated = seed;
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = next() % mutated.size();
      if (next() % 2) {
        mutated[at] = static_cast<uint8_t>(next());
      } else {
        mutated[at] ^= static_cast<uint8_t>(1u << (next() % 8));
      }
    }
    run(mutated);
    ++runs;
  }
  return runs;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    for (int i = 1; i < argc; ++i) {
      std::ifstream file(argv[i], std::ios::binary);
      if (!file) {
        std::fprintf(stderr, "cannot read %s\n", argv[i]);
        return 2;
      }
      run(std::vector<uint8_t>(std::istreambuf_iterator<char>(file), {}));
      std::printf("replayed %s\n", argv[i]);
    }
    return 0;
  }
  size_t runs = 0;
  size_t seeds = 0;
  for (const xfeat::fuzz::Corpus& corpus : xfeat::fuzz::seed_corpora()) {
    for (const xfeat::fuzz::Seed& seed : corpus.seeds) {
      runs += replay_with_mutations(seed.bytes);
      ++seeds;
    }
  }
  std::printf("fuzz seed replay: %zu inputs from %zu seeds, no crash\n", runs, seeds);
  return 0;
}
