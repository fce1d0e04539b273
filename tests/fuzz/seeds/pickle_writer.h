// Emits pickle opcodes by hand, for test streams and the tiny checkpoint seed. Each call writes
// exactly the opcode it names (no memo or framing added behind your back).
//
//   PickleWriter p;
//   p.proto(2).empty_dict().unicode("a").int1(1).setitem().stop();
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace xfeat::fuzz {

class PickleWriter {
 public:
  PickleWriter& op(uint8_t opcode);         // any opcode without operands
  PickleWriter& proto(uint8_t protocol);    // PROTO
  PickleWriter& mark() { return op('('); }  // MARK
  PickleWriter& stop() { return op('.'); }  // STOP
  PickleWriter& empty_dict() { return op('}'); }
  PickleWriter& empty_list() { return op(']'); }
  PickleWriter& empty_tuple() { return op(')'); }
  PickleWriter& tuple() { return op('t'); }  // TUPLE (from MARK)
  PickleWriter& setitem() { return op('s'); }
  PickleWriter& setitems() { return op('u'); }
  PickleWriter& append() { return op('a'); }
  PickleWriter& appends() { return op('e'); }
  PickleWriter& reduce() { return op('R'); }
  PickleWriter& build() { return op('b'); }
  PickleWriter& binpersid() { return op('Q'); }
  PickleWriter& none() { return op('N'); }
  PickleWriter& boolean(bool v) { return op(v ? 0x88 : 0x89); }  // NEWTRUE / NEWFALSE

  PickleWriter& unicode(const std::string& s);        // BINUNICODE
  PickleWriter& short_unicode(const std::string& s);  // SHORT_BINUNICODE
  PickleWriter& integer(int64_t v);                   // smallest of BININT1, BININT2, BININT, LONG1
  PickleWriter& binfloat(double v);                   // BINFLOAT (big-endian)
  PickleWriter& global(const std::string& module, const std::string& name);  // GLOBAL
  PickleWriter& binput(uint8_t key);
  PickleWriter& binget(uint8_t key);

  // _rebuild_tensor_v2((storage, <type>, key, 'cpu', numel), offset, sizes, strides, False,
  // OrderedDict()), as torch.save writes one state-dict value.
  PickleWriter& torch_tensor(const std::string& storage_type, const std::string& key, int64_t numel,
                             int64_t offset, const std::vector<int64_t>& sizes,
                             const std::vector<int64_t>& strides);

  PickleWriter& raw(const std::vector<uint8_t>& bytes);
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  void le(uint64_t v, int count);
  PickleWriter& int_tuple(const std::vector<int64_t>& values);

  std::vector<uint8_t> bytes_;
};

}  // namespace xfeat::fuzz
