// The fuzz seeds, generated (nothing is committed): tiny but valid inputs that reach deep into
// each reader, so mutations start past the format checks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::fuzz {

struct Seed {
  std::string name;  // file name in a corpus directory
  std::vector<uint8_t> bytes;
};

struct Corpus {
  std::string reader;  // "checkpoint_reader": the fuzz target is fuzz_<reader>
  std::vector<Seed> seeds;
};

// One corpus per fuzz target: checkpoint_reader, onnx_reader, pickle_reader, those of
// untrusted_input_seeds.h, then http_request.
std::vector<Corpus> seed_corpora();

}  // namespace xfeat::fuzz
