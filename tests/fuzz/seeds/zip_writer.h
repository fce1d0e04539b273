// Builds zip archives in memory (libzip), for test fixtures and fuzz seeds: checkpoints with a
// renamed top folder, tiny synthetic checkpoints.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::fuzz {

struct ZipFileEntry {
  std::string name;
  std::vector<uint8_t> bytes;
  bool deflate = false;  // torch.save stores entries uncompressed; deflate exercises libzip
};

// Throws std::runtime_error if libzip fails (a broken fixture, not a reader error).
std::vector<uint8_t> write_zip(const std::vector<ZipFileEntry>& entries);

}  // namespace xfeat::fuzz
