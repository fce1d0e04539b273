// The value tree the restricted unpickler builds instead of Python objects. Nothing in it can
// run code: globals are just names, and a "call" only records an allowed callable with its args.
//
// Values may be shared (the memo hands out the same value twice) and may even form cycles (a
// list appended to itself), so walk them with a fixed shape in mind, never by blind recursion.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace xfeat::codegen {

enum class PickleKind {
  kNone,
  kBool,
  kInt,
  kFloat,
  kString,  // str (unicode, or a py2 str read as text)
  kBytes,
  kTuple,
  kList,
  kDict,
  kGlobal,        // a class or function reference, "module name"
  kPersistentId,  // BINPERSID: items[0] is the id (torch: a tuple describing a storage)
  kCall,          // REDUCE of an allowed callable: `text` names it, items[0] is the args tuple
};

const char* pickle_kind_name(PickleKind kind);

struct PickleValue {
  PickleKind kind = PickleKind::kNone;
  bool boolean = false;
  int64_t integer = 0;
  double real = 0.0;
  std::string text;                       // kString/kBytes payload; kGlobal/kCall: "module name"
  std::vector<const PickleValue*> items;  // kTuple/kList elements; kPersistentId/kCall operand
  std::vector<std::pair<const PickleValue*, const PickleValue*>> entries;  // kDict, in order

  bool is(PickleKind k) const { return kind == k; }
};

// Owns every value of one unpickled stream; pointers stay valid for its lifetime (and across a
// move, as std::deque keeps its elements in place).
class PickleDocument {
 public:
  PickleDocument() = default;
  PickleDocument(PickleDocument&&) = default;
  PickleDocument& operator=(PickleDocument&&) = default;
  PickleDocument(const PickleDocument&) = delete;
  PickleDocument& operator=(const PickleDocument&) = delete;

  const PickleValue& root() const { return *root_; }

  PickleValue* make(PickleKind kind) {
    nodes_.emplace_back();
    nodes_.back().kind = kind;
    return &nodes_.back();
  }
  void set_root(const PickleValue* root) { root_ = root; }
  size_t size() const { return nodes_.size(); }

 private:
  std::deque<PickleValue> nodes_;
  const PickleValue* root_ = nullptr;
};

}  // namespace xfeat::codegen
