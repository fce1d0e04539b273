// Seed corpora for the fuzzers of untrusted runtime input (images, EXIF, match streams, raw
// frames, URIs), generated with the project's own encoders: one corpus per fuzz target.
#pragma once

#include <vector>

#include "tests/fuzz/seeds/seed_corpus.h"

namespace xfeat::fuzz {

// image_file, pnm_decode, exif_orientation, jsonl_parser, binary_decoder, frame_converter,
// source_uri.
std::vector<Corpus> untrusted_input_corpora();

}  // namespace xfeat::fuzz
