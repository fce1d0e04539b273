// Writes the generated seed corpora for run_fuzzers.sh, one folder per fuzz target:
//   xfeat_write_fuzz_seeds OUT_DIR   ->  OUT_DIR/checkpoint_reader/..., OUT_DIR/onnx_reader/...
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tests/fuzz/seeds/seed_corpus.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  for (const xfeat::fuzz::Corpus& corpus : xfeat::fuzz::seed_corpora()) {
    const std::string dir = std::string(argv[1]) + "/" + corpus.reader;
    ::mkdir(dir.c_str(), 0755);  // may exist already
    for (const xfeat::fuzz::Seed& seed : corpus.seeds) {
      const std::string path = dir + "/" + seed.name;
      std::ofstream file(path, std::ios::binary);
      file.write(reinterpret_cast<const char*>(seed.bytes.data()),
                 static_cast<std::streamsize>(seed.bytes.size()));
      if (!file) {
        std::fprintf(stderr, "cannot write %s\n", path.c_str());
        return 1;
      }
    }
    std::printf("%s: %zu seeds\n", dir.c_str(), corpus.seeds.size());
  }
  return 0;
}
