// Read-only view of a zip archive held in memory (torch.save checkpoints are zips).
//
//   ZipArchive zip(bytes.data(), bytes.size(), "xfeat.pt");
//   for (const std::string& name : zip.entry_names()) ...
//   std::vector<uint8_t> pkl = zip.read_entry("xfeat/data.pkl", 64 << 20);
//
// The bytes are not copied: they must outlive the archive. Errors throw CodegenError naming the
// label and the entry.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

struct zip;  // libzip's archive handle; kept out of this header

namespace xfeat::codegen {

class ZipArchive {
 public:
  ZipArchive(const uint8_t* data, size_t size, std::string label);
  ~ZipArchive();
  ZipArchive(const ZipArchive&) = delete;
  ZipArchive& operator=(const ZipArchive&) = delete;

  // Entry names in central-directory order.
  const std::vector<std::string>& entry_names() const { return names_; }
  bool contains(const std::string& name) const { return index_.count(name) != 0; }

  // Uncompressed size as recorded in the central directory.
  uint64_t entry_size(const std::string& name) const;

  // The whole entry, decompressed and CRC-checked. Refuses entries above `max_bytes` before
  // allocating, so a forged size cannot exhaust memory.
  std::vector<uint8_t> read_entry(const std::string& name, uint64_t max_bytes) const;

  const std::string& label() const { return label_; }

 private:
  uint64_t index_of(const std::string& name) const;

  struct zip* archive_ = nullptr;
  std::string label_;
  std::vector<std::string> names_;
  std::map<std::string, uint64_t> index_;
};

}  // namespace xfeat::codegen
