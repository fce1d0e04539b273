#include "tests/fuzz/seeds/zip_writer.h"

#include <zip.h>

#include <cstdio>
#include <stdexcept>

namespace xfeat::fuzz {
namespace {

[[noreturn]] void fail(const std::string& what, zip_error_t* error) {
  const std::string detail = error ? zip_error_strerror(error) : "";
  throw std::runtime_error("write_zip: " + what + ": " + detail);
}

std::vector<uint8_t> drain(zip_source_t* source) {
  if (zip_source_open(source) < 0) fail("reopen output", zip_source_error(source));
  zip_source_seek(source, 0, SEEK_END);
  const zip_int64_t size = zip_source_tell(source);
  zip_source_seek(source, 0, SEEK_SET);
  std::vector<uint8_t> bytes(size > 0 ? static_cast<size_t>(size) : 0);
  if (size > 0 && zip_source_read(source, bytes.data(), bytes.size()) != size) {
    fail("read output", zip_source_error(source));
  }
  zip_source_close(source);
  return bytes;
}

}  // namespace

std::vector<uint8_t> write_zip(const std::vector<ZipFileEntry>& entries) {
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* output = zip_source_buffer_create(nullptr, 0, 0, &error);
  if (!output) fail("create output", &error);
  zip_source_keep(output);  // survives zip_close so the written bytes can be read back
  zip_t* archive = zip_open_from_source(output, ZIP_TRUNCATE, &error);
  if (!archive) {
    zip_source_free(output);
    fail("open output", &error);
  }
  for (const ZipFileEntry& entry : entries) {
    zip_source_t* data = zip_source_buffer(archive, entry.bytes.data(), entry.bytes.size(), 0);
    const zip_int64_t index =
        data ? zip_file_add(archive, entry.name.c_str(), data, ZIP_FL_ENC_UTF_8) : -1;
    if (index < 0) {
      if (data) zip_source_free(data);
      zip_discard(archive);
      zip_source_free(output);
      throw std::runtime_error("write_zip: cannot add '" + entry.name + "'");
    }
    zip_set_file_compression(archive, static_cast<zip_uint64_t>(index),
                             entry.deflate ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
  }
  if (zip_close(archive) < 0) {
    zip_discard(archive);
    zip_source_free(output);
    throw std::runtime_error("write_zip: cannot finish the archive");
  }
  std::vector<uint8_t> bytes = drain(output);
  zip_source_free(output);
  return bytes;
}

}  // namespace xfeat::fuzz
