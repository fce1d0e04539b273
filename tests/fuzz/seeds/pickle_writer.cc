#include "tests/fuzz/seeds/pickle_writer.h"

#include <cstring>

namespace xfeat::fuzz {

void PickleWriter::le(uint64_t v, int count) {
  for (int i = 0; i < count; ++i) bytes_.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

PickleWriter& PickleWriter::op(uint8_t opcode) {
  bytes_.push_back(opcode);
  return *this;
}

PickleWriter& PickleWriter::proto(uint8_t protocol) {
  op(0x80);
  bytes_.push_back(protocol);
  return *this;
}

PickleWriter& PickleWriter::unicode(const std::string& s) {
  op('X');
  le(s.size(), 4);
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  return *this;
}

PickleWriter& PickleWriter::short_unicode(const std::string& s) {
  op(0x8c);
  le(s.size(), 1);
  bytes_.insert(bytes_.end(), s.begin(), s.end());
  return *this;
}

PickleWriter& PickleWriter::integer(int64_t v) {
  if (v >= 0 && v < 256) {
    op('K');
    le(static_cast<uint64_t>(v), 1);
  } else if (v >= 0 && v < 65536) {
    op('M');
    le(static_cast<uint64_t>(v), 2);
  } else if (v >= INT32_MIN && v <= INT32_MAX) {
    op('J');
    le(static_cast<uint64_t>(v), 4);
  } else {
    op(0x8a);
    bytes_.push_back(8);
    le(static_cast<uint64_t>(v), 8);
  }
  return *this;
}

PickleWriter& PickleWriter::binfloat(double v) {
  op('G');
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  for (int i = 7; i >= 0; --i) bytes_.push_back(static_cast<uint8_t>(bits >> (8 * i)));
  return *this;
}

PickleWriter& PickleWriter::global(const std::string& module, const std::string& name) {
  op('c');
  const std::string text = module + "\n" + name + "\n";
  bytes_.insert(bytes_.end(), text.begin(), text.end());
  return *this;
}

PickleWriter& PickleWriter::binput(uint8_t key) {
  op('q');
  bytes_.push_back(key);
  return *this;
}

PickleWriter& PickleWriter::binget(uint8_t key) {
  op('h');
  bytes_.push_back(key);
  return *this;
}

PickleWriter& PickleWriter::int_tuple(const std::vector<int64_t>& values) {
  mark();
  for (int64_t v : values) integer(v);
  return tuple();
}

PickleWriter& PickleWriter::torch_tensor(const std::string& storage_type, const std::string& key,
                                         int64_t numel, int64_t offset,
                                         const std::vector<int64_t>& sizes,
                                         const std::vector<int64_t>& strides) {
  global("torch._utils", "_rebuild_tensor_v2");
  mark();
  mark().unicode("storage").global("torch", storage_type).unicode(key).unicode("cpu");
  integer(numel).tuple().binpersid();
  integer(offset);
  int_tuple(sizes);
  int_tuple(strides);
  boolean(false);
  global("collections", "OrderedDict").empty_tuple().reduce();
  tuple();
  return reduce();
}

PickleWriter& PickleWriter::raw(const std::vector<uint8_t>& bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
  return *this;
}

}  // namespace xfeat::fuzz
