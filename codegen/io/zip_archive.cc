#include "codegen/io/zip_archive.h"

#include <zip.h>

#include <memory>

#include "codegen/codegen_error.h"

namespace xfeat::codegen {
namespace {

// The end-of-central-directory record alone is 22 bytes: anything shorter cannot be a zip.
constexpr size_t kMinZipBytes = 22;

std::string not_a_zip(const std::string& label, const std::string& detail) {
  return label + " is not a zip archive (truncated or foreign file): " + detail;
}

}  // namespace

ZipArchive::ZipArchive(const uint8_t* data, size_t size, std::string label)
    : label_(std::move(label)) {
  if (size < kMinZipBytes) {
    throw CodegenError(not_a_zip(label_, std::to_string(size) + " bytes"));
  }
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(data, size, /*freep=*/0, &error);
  if (!source) {
    std::string detail = zip_error_strerror(&error);
    zip_error_fini(&error);
    throw CodegenError(not_a_zip(label_, detail));
  }
  // ZIP_CHECKCONS cross-checks local and central headers, which catches most truncations.
  archive_ = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  if (!archive_) {
    std::string detail = zip_error_strerror(&error);
    zip_error_fini(&error);
    zip_source_free(source);
    throw CodegenError(not_a_zip(label_, detail));
  }
  zip_error_fini(&error);

  const zip_int64_t count = zip_get_num_entries(archive_, 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    const char* name = zip_get_name(archive_, static_cast<zip_uint64_t>(i), ZIP_FL_ENC_RAW);
    if (!name) {
      zip_discard(archive_);
      throw CodegenError(not_a_zip(label_, "unreadable name of entry " + std::to_string(i)));
    }
    if (!index_.emplace(name, static_cast<uint64_t>(i)).second) {
      zip_discard(archive_);
      throw CodegenError(label_ + " has the zip entry '" + name + "' twice");
    }
    names_.emplace_back(name);
  }
}

ZipArchive::~ZipArchive() {
  if (archive_) zip_discard(archive_);  // read-only: nothing to write back
}

uint64_t ZipArchive::index_of(const std::string& name) const {
  auto it = index_.find(name);
  if (it == index_.end()) throw CodegenError(label_ + " has no zip entry '" + name + "'");
  return it->second;
}

uint64_t ZipArchive::entry_size(const std::string& name) const {
  zip_stat_t stat;
  zip_stat_init(&stat);
  if (zip_stat_index(archive_, index_of(name), 0, &stat) != 0 || !(stat.valid & ZIP_STAT_SIZE)) {
    throw CodegenError(label_ + ": cannot stat zip entry '" + name +
                       "': " + zip_strerror(archive_));
  }
  return stat.size;
}

std::vector<uint8_t> ZipArchive::read_entry(const std::string& name, uint64_t max_bytes) const {
  const uint64_t size = entry_size(name);
  if (size > max_bytes) {
    throw CodegenError(label_ + ": zip entry '" + name + "' is " + std::to_string(size) +
                       " bytes, more than the " + std::to_string(max_bytes) + " expected");
  }
  std::unique_ptr<zip_file_t, int (*)(zip_file_t*)> file(
      zip_fopen_index(archive_, index_of(name), 0), &zip_fclose);
  if (!file) {
    throw CodegenError(label_ + ": cannot open zip entry '" + name +
                       "': " + zip_strerror(archive_));
  }
  std::vector<uint8_t> bytes(size);
  uint64_t done = 0;
  while (done < size) {
    const zip_int64_t got = zip_fread(file.get(), bytes.data() + done, size - done);
    if (got <= 0) {
      throw CodegenError(label_ + ": zip entry '" + name + "' is truncated or corrupt (read " +
                         std::to_string(done) + " of " + std::to_string(size) +
                         " bytes): " + zip_file_strerror(file.get()));
    }
    done += static_cast<uint64_t>(got);
  }
  // Reading past the end makes libzip verify the CRC and reveals an entry longer than recorded.
  uint8_t extra = 0;
  if (zip_fread(file.get(), &extra, 1) != 0) {
    throw CodegenError(label_ + ": zip entry '" + name +
                       "' fails its CRC or size check: " + zip_file_strerror(file.get()));
  }
  return bytes;
}

}  // namespace xfeat::codegen
