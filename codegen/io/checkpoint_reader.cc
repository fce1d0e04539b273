#include "codegen/io/checkpoint_reader.h"

#include <map>
#include <set>

#include "codegen/codegen_error.h"
#include "codegen/io/file_bytes.h"
#include "codegen/io/pickle_reader.h"
#include "codegen/io/tensor_limits.h"
#include "codegen/io/torch_storage_type.h"
#include "codegen/io/zip_archive.h"

namespace xfeat::codegen {
namespace {

constexpr char kRebuildTensorV2[] = "torch._utils _rebuild_tensor_v2";
// data.pkl of a state dict is a few bytes per tensor; XFeat's is 13 KB.
constexpr uint64_t kMaxPickleBytes = uint64_t{16} << 20;
// _rebuild_tensor_v2(storage, storage_offset, size, stride, requires_grad, backward_hooks, ...)
constexpr size_t kRebuildMinArgs = 4;
// The persistent id of a storage: ('storage', storage_type, key, location, numel).
constexpr size_t kStorageIdFields = 5;

struct StorageRef {
  const TorchStorageType* type = nullptr;
  std::string key;
  int64_t numel = 0;
};

struct TensorRecord {
  StorageRef storage;
  int64_t offset = 0;
  std::vector<int64_t> sizes;
  std::vector<int64_t> strides;
};

class CheckpointDecoder {
 public:
  CheckpointDecoder(const std::vector<uint8_t>& bytes, const std::string& label)
      : label_(label), zip_(bytes.data(), bytes.size(), label) {}

  TensorMap decode();

 private:
  [[noreturn]] void fail_tensor(const std::string& name, const std::string& why) const {
    throw CodegenError("tensor '" + name + "' in " + label_ + ": " + why);
  }

  void find_top_folder();
  void check_byte_order() const;
  int64_t as_int(const PickleValue* v, const std::string& name, const char* what) const;
  std::vector<int64_t> as_int_tuple(const PickleValue* v, const std::string& name,
                                    const char* what) const;
  StorageRef storage_ref(const PickleValue* v, const std::string& name) const;
  TensorRecord tensor_record(const PickleValue& value, const std::string& name) const;
  const std::vector<uint8_t>& storage_bytes(const StorageRef& ref, const std::string& name);
  // Element count of a validated view: in-bounds for its storage and within the file budget.
  int64_t checked_element_count(const TensorRecord& record, const std::string& name);
  Tensor gather(const TensorRecord& record, int64_t count, const std::string& name);

  const std::string& label_;
  ZipArchive zip_;
  std::string folder_;  // "xfeat/": the single top folder, with its slash
  struct LoadedStorage {
    const TorchStorageType* type;
    std::vector<uint8_t> bytes;
  };
  std::map<std::string, LoadedStorage> storages_;  // tensors may share one storage
  int64_t total_elements_ = 0;
};

void CheckpointDecoder::find_top_folder() {
  std::vector<std::string> pickles;
  for (const std::string& name : zip_.entry_names()) {
    const size_t slash = name.find('/');
    if (slash != std::string::npos && slash > 0 &&
        name.compare(slash, std::string::npos, "/data.pkl") == 0) {
      pickles.push_back(name);
    }
  }
  if (pickles.empty()) {
    throw CodegenError(label_ +
                       " has no <folder>/data.pkl: not a torch.save zip checkpoint (legacy "
                       "pre-1.6 checkpoints must be re-saved)");
  }
  if (pickles.size() > 1) {
    throw CodegenError(label_ + " has several top folders with data.pkl ('" + pickles[0] + "', '" +
                       pickles[1] + "'): expected exactly one");
  }
  folder_ = pickles[0].substr(0, pickles[0].size() - std::string("data.pkl").size());
}

// torch records the writer's byte order only since 1.13; older files are little-endian.
void CheckpointDecoder::check_byte_order() const {
  const std::string entry = folder_ + "byteorder";
  if (!zip_.contains(entry)) return;
  const std::vector<uint8_t> order = zip_.read_entry(entry, 16);
  if (std::string(order.begin(), order.end()) != "little") {
    throw CodegenError(label_ + " was saved on a big-endian machine ('" + entry +
                       "'); only little-endian checkpoints are supported");
  }
}

int64_t CheckpointDecoder::as_int(const PickleValue* v, const std::string& name,
                                  const char* what) const {
  if (!v->is(PickleKind::kInt)) {
    fail_tensor(name, std::string(what) + " is a " + pickle_kind_name(v->kind) + ", not an int");
  }
  return v->integer;
}

std::vector<int64_t> CheckpointDecoder::as_int_tuple(const PickleValue* v, const std::string& name,
                                                     const char* what) const {
  if (!v->is(PickleKind::kTuple)) {
    fail_tensor(name, std::string(what) + " is a " + pickle_kind_name(v->kind) + ", not a tuple");
  }
  std::vector<int64_t> ints;
  for (const PickleValue* item : v->items) ints.push_back(as_int(item, name, what));
  return ints;
}

StorageRef CheckpointDecoder::storage_ref(const PickleValue* v, const std::string& name) const {
  if (!v->is(PickleKind::kPersistentId)) {
    fail_tensor(name,
                std::string("storage is a ") + pickle_kind_name(v->kind) + ", not a persistent id");
  }
  const PickleValue* id = v->items[0];
  if (!id->is(PickleKind::kTuple) || id->items.size() != kStorageIdFields ||
      !id->items[0]->is(PickleKind::kString) || id->items[0]->text != "storage") {
    fail_tensor(name, "storage id is not ('storage', type, key, location, numel)");
  }
  StorageRef ref;
  const PickleValue* type = id->items[1];
  if (!type->is(PickleKind::kGlobal) || !(ref.type = find_torch_storage_type(type->text))) {
    fail_tensor(name, "storage type is not a torch.*Storage class");
  }
  if (!id->items[2]->is(PickleKind::kString)) fail_tensor(name, "storage key is not a str");
  ref.key = id->items[2]->text;
  ref.numel = as_int(id->items[4], name, "storage size");
  if (ref.numel < 0 || ref.numel > kMaxTensorElements) {
    fail_tensor(name, "storage of " + std::to_string(ref.numel) + " elements is out of range");
  }
  return ref;
}

TensorRecord CheckpointDecoder::tensor_record(const PickleValue& value,
                                              const std::string& name) const {
  if (!value.is(PickleKind::kCall) || value.text != kRebuildTensorV2) {
    fail_tensor(name, std::string("value is a ") + pickle_kind_name(value.kind) +
                          ", not a tensor (_rebuild_tensor_v2)");
  }
  const PickleValue* args = value.items[0];
  if (args->items.size() < kRebuildMinArgs) {
    fail_tensor(name, "_rebuild_tensor_v2 has " + std::to_string(args->items.size()) +
                          " arguments, expected at least " + std::to_string(kRebuildMinArgs));
  }
  TensorRecord record;
  record.storage = storage_ref(args->items[0], name);
  record.offset = as_int(args->items[1], name, "storage offset");
  record.sizes = as_int_tuple(args->items[2], name, "size");
  record.strides = as_int_tuple(args->items[3], name, "stride");
  if (record.sizes.size() != record.strides.size()) {
    fail_tensor(name, "size " + shape_string(record.sizes) + " and stride " +
                          shape_string(record.strides) + " differ in rank");
  }
  return record;
}

const std::vector<uint8_t>& CheckpointDecoder::storage_bytes(const StorageRef& ref,
                                                             const std::string& name) {
  auto it = storages_.find(ref.key);
  if (it != storages_.end()) {
    if (it->second.type != ref.type) {
      fail_tensor(name, "storage '" + ref.key + "' is read as both " + it->second.type->global +
                            " and " + ref.type->global);
    }
  } else {
    const std::string entry = folder_ + "data/" + ref.key;
    if (!zip_.contains(entry)) fail_tensor(name, "its storage entry '" + entry + "' is missing");
    const uint64_t expected = static_cast<uint64_t>(ref.numel) * ref.type->element_bytes;
    const uint64_t actual = zip_.entry_size(entry);
    if (actual != expected) {
      fail_tensor(name, "storage '" + entry + "' has " + std::to_string(actual) +
                            " bytes, expected " + std::to_string(expected) + " (" +
                            std::to_string(ref.numel) + " x " +
                            std::to_string(ref.type->element_bytes) + ")");
    }
    it =
        storages_.emplace(ref.key, LoadedStorage{ref.type, zip_.read_entry(entry, expected)}).first;
  }
  return it->second.bytes;
}

int64_t CheckpointDecoder::checked_element_count(const TensorRecord& record,
                                                 const std::string& name) {
  int64_t count = 1;
  for (int64_t size : record.sizes) {
    if (size < 0) fail_tensor(name, "negative size in " + shape_string(record.sizes));
    if (size > 0 && count > kMaxTensorElements / size) {
      fail_tensor(name, "shape " + shape_string(record.sizes) + " has more than " +
                            std::to_string(kMaxTensorElements) + " elements");
    }
    count *= size;
  }
  const int64_t numel = record.storage.numel;
  if (record.offset < 0) fail_tensor(name, "negative storage offset");
  if (count > 0) {
    // The largest index a view touches is offset + sum((size-1) * stride); every step is
    // bounded by numel, so nothing below overflows.
    int64_t last = record.offset;
    if (last >= numel) fail_tensor(name, "storage offset lies outside its storage");
    for (size_t d = 0; d < record.sizes.size(); ++d) {
      const int64_t stride = record.strides[d];
      const int64_t steps = record.sizes[d] - 1;
      if (stride < 0) fail_tensor(name, "negative stride in " + shape_string(record.strides));
      if (steps <= 0 || stride == 0) continue;
      if (stride > numel || steps > (numel - 1 - last) / stride) {
        fail_tensor(name, "size " + shape_string(record.sizes) + " with stride " +
                              shape_string(record.strides) + " and offset " +
                              std::to_string(record.offset) + " reaches past its storage of " +
                              std::to_string(numel) + " elements");
      }
      last += steps * stride;
    }
  }

  // Broadcast views (stride 0) let a tiny storage claim a huge tensor; cap the whole file too.
  if (count > kMaxTensorElements - total_elements_) {
    fail_tensor(name, "the checkpoint's tensors add up to more than " +
                          std::to_string(kMaxTensorElements) + " elements");
  }
  total_elements_ += count;
  return count;
}

Tensor CheckpointDecoder::gather(const TensorRecord& record, int64_t count,
                                 const std::string& name) {
  const std::vector<uint8_t>& bytes = storage_bytes(record.storage, name);
  const TorchStorageType& type = *record.storage.type;
  Tensor tensor;
  tensor.shape = record.sizes;
  tensor.is_float = type.is_float;
  tensor.data.resize(static_cast<size_t>(count));
  // Odometer over the multi-index; `index` follows it through the strides.
  const size_t rank = record.sizes.size();
  std::vector<int64_t> position(rank, 0);
  int64_t index = record.offset;
  for (int64_t i = 0; i < count; ++i) {
    tensor.data[static_cast<size_t>(i)] =
        type.to_float(bytes.data() + static_cast<size_t>(index) * type.element_bytes);
    for (size_t d = rank; d-- > 0;) {
      if (++position[d] < record.sizes[d]) {
        index += record.strides[d];
        break;
      }
      index -= (position[d] - 1) * record.strides[d];
      position[d] = 0;
    }
  }
  return tensor;
}

TensorMap CheckpointDecoder::decode() {
  find_top_folder();
  check_byte_order();
  const std::string pickle_entry = folder_ + "data.pkl";
  const std::vector<uint8_t> pickle = zip_.read_entry(pickle_entry, kMaxPickleBytes);
  const PickleDocument doc = read_pickle(pickle.data(), pickle.size(), label_ + ":" + pickle_entry);
  const PickleValue& root = doc.root();
  if (!root.is(PickleKind::kDict)) {
    throw CodegenError(label_ + ":" + pickle_entry + " holds a " + pickle_kind_name(root.kind) +
                       ", expected a state dict");
  }
  // Every record is validated before the first tensor is allocated: all sizes come from the file.
  struct Planned {
    const std::string* name;
    TensorRecord record;
    int64_t count;
  };
  std::vector<Planned> plan;
  std::set<std::string> names;
  for (const auto& [key, value] : root.entries) {
    if (!key->is(PickleKind::kString)) {
      throw CodegenError(label_ + ": state dict key is a " +
                         std::string(pickle_kind_name(key->kind)) + ", not a str");
    }
    const std::string& name = key->text;
    if (!names.insert(name).second) fail_tensor(name, "appears twice in the state dict");
    TensorRecord record = tensor_record(*value, name);
    const int64_t count = checked_element_count(record, name);
    plan.push_back({&name, std::move(record), count});
  }
  if (plan.empty()) throw CodegenError(label_ + " holds an empty state dict");
  TensorMap tensors;
  for (const Planned& planned : plan) {
    tensors.emplace(*planned.name, gather(planned.record, planned.count, *planned.name));
  }
  return tensors;
}

}  // namespace

TensorMap read_checkpoint(const std::vector<uint8_t>& bytes, const std::string& label) {
  if (bytes.empty()) {
    throw CodegenError(label + " is empty (0 bytes), expected a torch.save zip checkpoint");
  }
  return CheckpointDecoder(bytes, label).decode();
}

TensorMap read_checkpoint_file(const std::string& path) {
  return read_checkpoint(read_file_bytes(path), path);
}

}  // namespace xfeat::codegen
