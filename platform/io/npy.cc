#include "platform/io/npy.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "platform/io/atomic_write.h"

namespace xfeat::io {
namespace {

struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

bool parse_shape(const std::string& header, std::vector<int64_t>* shape) {
  size_t p = header.find("'shape':");
  if (p == std::string::npos) return false;
  p = header.find('(', p);
  size_t e = header.find(')', p);
  if (p == std::string::npos || e == std::string::npos) return false;
  shape->clear();
  const char* s = header.c_str() + p + 1;
  const char* end = header.c_str() + e;
  while (s < end) {
    while (s < end && (*s == ' ' || *s == ',')) ++s;
    if (s >= end) break;
    char* next = nullptr;
    long long v = std::strtoll(s, &next, 10);
    if (next == s || v < 0) return false;
    shape->push_back(v);
    s = next;
  }
  return true;
}

template <typename T>
Status write_impl(const std::string& path, const T* data, const std::vector<int64_t>& shape,
                  const char* descr) {
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (";
  int64_t n = 1;
  for (size_t i = 0; i < shape.size(); ++i) {
    dict += std::to_string(shape[i]) + (shape.size() == 1 || i + 1 < shape.size() ? "," : "");
    if (i + 1 < shape.size()) dict += " ";
    n *= shape[i];
  }
  dict += "), }";
  const size_t preamble = 10;  // magic(6) + version(2) + header length(2)
  size_t total = preamble + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');  // header padded so data starts 64-byte aligned
  dict += '\n';

  const unsigned char head[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0,
                                  static_cast<unsigned char>(dict.size() & 0xff),
                                  static_cast<unsigned char>(dict.size() >> 8)};
  std::string bytes(reinterpret_cast<const char*>(head), sizeof head);
  bytes += dict;
  bytes.append(reinterpret_cast<const char*>(data), sizeof(T) * static_cast<size_t>(n));
  return write_file_atomically(path, bytes.data(), bytes.size());
}

}  // namespace

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

Status read_npy(const std::string& path, NpyArray* out) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) return Status::error("cannot open %s: %s", path.c_str(), std::strerror(errno));
  unsigned char head[10];
  if (std::fread(head, 1, 10, f.get()) != 10 || std::memcmp(head, "\x93NUMPY", 6) != 0)
    return Status::error("%s is not a .npy file", path.c_str());
  size_t header_len = head[8] | (head[9] << 8);
  if (head[6] != 1) {  // versions 2 and 3 have a 4-byte header length
    unsigned char more[2];
    if (std::fread(more, 1, 2, f.get()) != 2) return Status::error("%s: truncated header", path.c_str());
    header_len |= (static_cast<size_t>(more[0]) << 16) | (static_cast<size_t>(more[1]) << 24);
  }
  std::string header(header_len, '\0');
  if (std::fread(&header[0], 1, header_len, f.get()) != header_len)
    return Status::error("%s: truncated header", path.c_str());
  if (header.find("'fortran_order': False") == std::string::npos)
    return Status::error("%s: only C-order arrays are supported", path.c_str());
  if (!parse_shape(header, &out->shape)) return Status::error("%s: cannot parse shape", path.c_str());
  const int64_t n = out->size();
  auto read_all = [&](void* dst, size_t bytes) {
    return std::fread(dst, 1, bytes, f.get()) == bytes;
  };
  if (header.find("'<f4'") != std::string::npos) {
    out->is_float = true;
    out->f32.resize(n);
    if (!read_all(out->f32.data(), n * 4)) return Status::error("%s: truncated data", path.c_str());
  } else if (header.find("'<i4'") != std::string::npos) {
    out->is_float = false;
    out->i32.resize(n);
    if (!read_all(out->i32.data(), n * 4)) return Status::error("%s: truncated data", path.c_str());
  } else if (header.find("'<i8'") != std::string::npos) {
    out->is_float = false;
    std::vector<int64_t> wide(n);
    if (!read_all(wide.data(), n * 8)) return Status::error("%s: truncated data", path.c_str());
    out->i32.resize(n);
    for (int64_t i = 0; i < n; ++i) {
      if (wide[i] < std::numeric_limits<int32_t>::min() || wide[i] > std::numeric_limits<int32_t>::max())
        return Status::error("%s: value out of int32 range", path.c_str());
      out->i32[i] = static_cast<int32_t>(wide[i]);
    }
  } else {
    return Status::error("%s: unsupported dtype (need <f4, <i4 or <i8)", path.c_str());
  }
  return Status::ok();
}

Status write_npy(const std::string& path, const float* data, const std::vector<int64_t>& shape) {
  return write_impl(path, data, shape, "<f4");
}

Status write_npy(const std::string& path, const int32_t* data, const std::vector<int64_t>& shape) {
  return write_impl(path, data, shape, "<i4");
}

}  // namespace xfeat::io
