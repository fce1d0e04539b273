#include "codegen/io/pickle_reader.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "codegen/codegen_error.h"
#include "codegen/io/pickle_opcodes.h"
#include "codegen/io/torch_storage_type.h"

namespace xfeat::codegen {
namespace {

constexpr char kOrderedDict[] = "collections OrderedDict";
constexpr char kRebuildTensorV2[] = "torch._utils _rebuild_tensor_v2";
constexpr int kHighestProtocol = 5;
// GLOBAL spells "module\nname\n"; real names are short, so a long line means a broken stream.
constexpr size_t kMaxGlobalLineBytes = 256;
// Each value costs ~100 bytes; a state dict has a few per tensor.
constexpr size_t kMaxPickleValues = size_t{1} << 20;

class PickleMachine {
 public:
  PickleMachine(const uint8_t* data, size_t size, const std::string& label)
      : data_(data), size_(size), label_(label) {}

  PickleDocument run();

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw CodegenError(what + " at offset " + std::to_string(op_offset_) + " in " + label_);
  }
  [[noreturn]] void fail_opcode(const std::string& why) const {
    fail(why + " pickle opcode '" + pickle_op::opcode_spelling(op_) + "' (" +
         pickle_op::opcode_name(op_) + ")");
  }

  size_t remaining() const { return size_ - pos_; }
  uint64_t read_le(size_t bytes);
  std::string read_bytes(uint64_t count);
  std::string read_line();

  PickleValue* make(PickleKind kind);
  void push(PickleValue* value);
  PickleValue* pop();
  PickleValue* top();
  std::vector<PickleValue*> pop_to_mark();
  PickleValue* pop_string(const char* role);

  void push_text(PickleKind kind, uint64_t length);
  void push_int(int64_t v);
  void push_long1();
  void push_float_be();
  void push_tuple(std::vector<PickleValue*> items);
  void push_global(const std::string& module, const std::string& name);
  void memo_put(uint64_t key);
  void memo_get(uint64_t key);
  void reduce();
  void build();
  void set_items(const std::vector<PickleValue*>& key_values);
  void append_items(const std::vector<PickleValue*>& values);

  const uint8_t* data_;
  size_t size_;
  const std::string& label_;
  size_t pos_ = 0;
  size_t op_offset_ = 0;
  uint8_t op_ = 0;
  PickleDocument doc_;
  std::vector<PickleValue*> stack_;
  std::vector<size_t> marks_;  // stack_ sizes at each open MARK
  std::unordered_map<uint64_t, PickleValue*> memo_;
};

uint64_t PickleMachine::read_le(size_t bytes) {
  if (remaining() < bytes) fail_opcode("truncated operand of");
  uint64_t v = 0;
  for (size_t i = bytes; i-- > 0;) v = (v << 8) | data_[pos_ + i];
  pos_ += bytes;
  return v;
}

std::string PickleMachine::read_bytes(uint64_t count) {
  // Checked against what is left before allocating: a forged length cannot exhaust memory.
  if (count > remaining()) {
    fail("string of " + std::to_string(count) + " bytes runs past the end (" +
         std::to_string(remaining()) + " left)");
  }
  std::string s(reinterpret_cast<const char*>(data_ + pos_), static_cast<size_t>(count));
  pos_ += static_cast<size_t>(count);
  return s;
}

std::string PickleMachine::read_line() {
  const size_t limit = std::min(remaining(), kMaxGlobalLineBytes);
  const void* newline = std::memchr(data_ + pos_, '\n', limit);
  if (!newline) fail_opcode("unterminated name in");
  const size_t length = static_cast<size_t>(static_cast<const uint8_t*>(newline) - (data_ + pos_));
  std::string line(reinterpret_cast<const char*>(data_ + pos_), length);
  pos_ += length + 1;
  return line;
}

PickleValue* PickleMachine::make(PickleKind kind) {
  if (doc_.size() >= kMaxPickleValues) {
    fail("more than " + std::to_string(kMaxPickleValues) + " pickle values");
  }
  return doc_.make(kind);
}

void PickleMachine::push(PickleValue* value) {
  if (stack_.size() >= kMaxPickleStackDepth) fail("pickle stack deeper than the limit");
  stack_.push_back(value);
}

PickleValue* PickleMachine::pop() {
  // Python's unpickler cannot pop across a MARK either: the marked items are a separate stack.
  const size_t floor = marks_.empty() ? 0 : marks_.back();
  if (stack_.size() <= floor) fail_opcode("stack underflow in");
  PickleValue* v = stack_.back();
  stack_.pop_back();
  return v;
}

PickleValue* PickleMachine::top() {
  const size_t floor = marks_.empty() ? 0 : marks_.back();
  if (stack_.size() <= floor) fail_opcode("stack underflow in");
  return stack_.back();
}

std::vector<PickleValue*> PickleMachine::pop_to_mark() {
  if (marks_.empty()) fail_opcode("no MARK open for");
  const size_t mark = marks_.back();
  marks_.pop_back();
  std::vector<PickleValue*> items(stack_.begin() + static_cast<std::ptrdiff_t>(mark), stack_.end());
  stack_.resize(mark);
  return items;
}

PickleValue* PickleMachine::pop_string(const char* role) {
  PickleValue* v = pop();
  if (!v->is(PickleKind::kString)) {
    fail(std::string("STACK_GLOBAL ") + role + " is a " + pickle_kind_name(v->kind) +
         ", not a str");
  }
  return v;
}

void PickleMachine::push_text(PickleKind kind, uint64_t length) {
  std::string text = read_bytes(length);
  PickleValue* v = make(kind);
  v->text = std::move(text);
  push(v);
}

void PickleMachine::push_int(int64_t value) {
  PickleValue* v = make(PickleKind::kInt);
  v->integer = value;
  push(v);
}

// LONG1: a length byte, then that many bytes of little-endian two's complement.
void PickleMachine::push_long1() {
  const size_t length = static_cast<size_t>(read_le(1));
  if (length > 8) fail("LONG1 integer of " + std::to_string(length) + " bytes exceeds 64 bits");
  uint64_t bits = read_le(length);
  if (length > 0 && length < 8 && (bits >> (8 * length - 1)) & 1) {
    bits |= ~uint64_t{0} << (8 * length);  // sign-extend
  }
  int64_t value;
  std::memcpy(&value, &bits, sizeof value);
  push_int(value);
}

// BINFLOAT is the one big-endian operand in the protocol.
void PickleMachine::push_float_be() {
  if (remaining() < 8) fail_opcode("truncated operand of");
  uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits = (bits << 8) | data_[pos_ + i];
  pos_ += 8;
  PickleValue* v = make(PickleKind::kFloat);
  std::memcpy(&v->real, &bits, sizeof v->real);
  push(v);
}

void PickleMachine::push_tuple(std::vector<PickleValue*> items) {
  PickleValue* v = make(PickleKind::kTuple);
  v->items.assign(items.begin(), items.end());
  push(v);
}

void PickleMachine::push_global(const std::string& module, const std::string& name) {
  const std::string global = module + " " + name;
  if (!is_allowed_pickle_global(global)) {
    throw CodegenError("forbidden global '" + global + "' in " + label_ + " at offset " +
                       std::to_string(op_offset_) + " (the checkpoint reader never runs code)");
  }
  PickleValue* v = make(PickleKind::kGlobal);
  v->text = global;
  push(v);
}

void PickleMachine::memo_put(uint64_t key) {
  if (memo_.size() >= kMaxPickleMemoEntries && !memo_.count(key)) {
    fail("pickle memo larger than the limit");
  }
  memo_[key] = top();
}

void PickleMachine::memo_get(uint64_t key) {
  auto it = memo_.find(key);
  if (it == memo_.end()) fail("memo key " + std::to_string(key) + " was never stored");
  push(it->second);
}

// Only two callables exist: OrderedDict() makes an empty dict, _rebuild_tensor_v2(...) is kept
// as a call record for the checkpoint reader to interpret.
void PickleMachine::reduce() {
  PickleValue* args = pop();
  PickleValue* callable = pop();
  if (!callable->is(PickleKind::kGlobal)) {
    fail(std::string("REDUCE of a ") + pickle_kind_name(callable->kind) +
         ": only allowed globals can be called");
  }
  if (!args->is(PickleKind::kTuple)) {
    fail("REDUCE of '" + callable->text + "' with " + pickle_kind_name(args->kind) +
         " arguments instead of a tuple");
  }
  if (callable->text == kOrderedDict) {
    if (!args->items.empty()) fail("OrderedDict called with arguments");
    push(make(PickleKind::kDict));
  } else if (callable->text == kRebuildTensorV2) {
    PickleValue* call = make(PickleKind::kCall);
    call->text = callable->text;
    call->items.push_back(args);
    push(call);
  } else {
    fail("global '" + callable->text + "' is not callable");
  }
}

// BUILD sets object state; on an OrderedDict that is attributes such as _metadata, which do not
// change the items, and on a tensor it is hook state. Neither affects the weights: ignored.
void PickleMachine::build() {
  PickleValue* state = pop();
  (void)state;
  PickleValue* target = top();
  if (!target->is(PickleKind::kDict) && !target->is(PickleKind::kCall)) {
    fail(std::string("BUILD on a ") + pickle_kind_name(target->kind) +
         " (only state dicts and tensors accept state)");
  }
}

void PickleMachine::set_items(const std::vector<PickleValue*>& key_values) {
  if (key_values.size() % 2 != 0) fail("SETITEMS with an odd number of items");
  PickleValue* dict = top();
  if (!dict->is(PickleKind::kDict)) {
    fail(std::string("SETITEM on a ") + pickle_kind_name(dict->kind) + ", not a dict");
  }
  for (size_t i = 0; i < key_values.size(); i += 2) {
    dict->entries.emplace_back(key_values[i], key_values[i + 1]);
  }
}

void PickleMachine::append_items(const std::vector<PickleValue*>& values) {
  PickleValue* list = top();
  if (!list->is(PickleKind::kList)) {
    fail(std::string("APPEND on a ") + pickle_kind_name(list->kind) + ", not a list");
  }
  list->items.insert(list->items.end(), values.begin(), values.end());
}

PickleDocument PickleMachine::run() {
  namespace op = pickle_op;
  while (pos_ < size_) {
    op_offset_ = pos_;
    op_ = data_[pos_++];
    switch (op_) {
      case op::kProto: {
        const uint64_t protocol = read_le(1);
        if (protocol > kHighestProtocol) fail("pickle protocol " + std::to_string(protocol));
        break;
      }
      case op::kFrame: {  // a framing hint of protocol 4: the ops follow unchanged
        const uint64_t frame = read_le(8);
        if (frame > remaining()) fail("FRAME longer than the rest of the stream");
        break;
      }
      case op::kMark:
        if (marks_.size() >= kMaxPickleStackDepth) fail("too many nested MARKs");
        marks_.push_back(stack_.size());
        break;
      case op::kStop: {
        PickleValue* result = pop();
        doc_.set_root(result);
        return std::move(doc_);
      }
      case op::kNone: push(make(PickleKind::kNone)); break;
      case op::kNewTrue:
      case op::kNewFalse: {
        PickleValue* v = make(PickleKind::kBool);
        v->boolean = op_ == op::kNewTrue;
        push(v);
        break;
      }
      case op::kBinInt: push_int(static_cast<int32_t>(static_cast<uint32_t>(read_le(4)))); break;
      case op::kBinInt1: push_int(static_cast<int64_t>(read_le(1))); break;
      case op::kBinInt2: push_int(static_cast<int64_t>(read_le(2))); break;
      case op::kLong1: push_long1(); break;
      case op::kBinFloat: push_float_be(); break;
      case op::kShortBinUnicode: push_text(PickleKind::kString, read_le(1)); break;
      case op::kBinUnicode: push_text(PickleKind::kString, read_le(4)); break;
      case op::kBinUnicode8: push_text(PickleKind::kString, read_le(8)); break;
      case op::kShortBinString: push_text(PickleKind::kString, read_le(1)); break;
      case op::kBinString: {
        const int32_t length = static_cast<int32_t>(static_cast<uint32_t>(read_le(4)));
        if (length < 0) fail("BINSTRING with negative length");
        push_text(PickleKind::kString, static_cast<uint64_t>(length));
        break;
      }
      case op::kShortBinBytes: push_text(PickleKind::kBytes, read_le(1)); break;
      case op::kBinBytes: push_text(PickleKind::kBytes, read_le(4)); break;
      case op::kBinBytes8: push_text(PickleKind::kBytes, read_le(8)); break;
      case op::kEmptyDict: push(make(PickleKind::kDict)); break;
      case op::kEmptyList: push(make(PickleKind::kList)); break;
      case op::kEmptyTuple: push_tuple({}); break;
      case op::kTuple: push_tuple(pop_to_mark()); break;
      case op::kTuple1: {
        PickleValue* a = pop();
        push_tuple({a});
        break;
      }
      case op::kTuple2: {
        PickleValue* b = pop();
        PickleValue* a = pop();
        push_tuple({a, b});
        break;
      }
      case op::kTuple3: {
        PickleValue* c = pop();
        PickleValue* b = pop();
        PickleValue* a = pop();
        push_tuple({a, b, c});
        break;
      }
      case op::kGlobal: {
        const std::string module = read_line();
        const std::string name = read_line();
        push_global(module, name);
        break;
      }
      case op::kStackGlobal: {
        const std::string name = pop_string("name")->text;
        const std::string module = pop_string("module")->text;
        push_global(module, name);
        break;
      }
      case op::kBinPut: memo_put(read_le(1)); break;
      case op::kLongBinPut: memo_put(read_le(4)); break;
      case op::kMemoize: memo_put(memo_.size()); break;
      case op::kBinGet: memo_get(read_le(1)); break;
      case op::kLongBinGet: memo_get(read_le(4)); break;
      case op::kBinPersId: {
        PickleValue* id = pop();
        PickleValue* v = make(PickleKind::kPersistentId);
        v->items.push_back(id);
        push(v);
        break;
      }
      case op::kReduce: reduce(); break;
      case op::kBuild: build(); break;
      case op::kSetItem: {
        PickleValue* value = pop();
        PickleValue* key = pop();
        set_items({key, value});
        break;
      }
      case op::kSetItems: set_items(pop_to_mark()); break;
      case op::kAppend: {
        PickleValue* value = pop();
        append_items({value});
        break;
      }
      case op::kAppends: append_items(pop_to_mark()); break;
      default: fail_opcode("unsupported");
    }
  }
  op_offset_ = pos_;
  fail("pickle stream ends without STOP (truncated)");
}

}  // namespace

bool is_allowed_pickle_global(const std::string& global) {
  return global == kOrderedDict || global == kRebuildTensorV2 ||
         find_torch_storage_type(global) != nullptr;
}

PickleDocument read_pickle(const uint8_t* data, size_t size, const std::string& label) {
  return PickleMachine(data, size, label).run();
}

}  // namespace xfeat::codegen
