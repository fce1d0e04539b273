#include "tests/fuzz/seeds/tiny_checkpoint.h"

#include <cstring>

#include "tests/fuzz/seeds/pickle_writer.h"
#include "tests/fuzz/seeds/zip_writer.h"

namespace xfeat::fuzz {
namespace {

template <typename T>
std::vector<uint8_t> little_endian(const std::vector<T>& values) {
  std::vector<uint8_t> bytes;
  for (T v : values) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // the test hosts are little-endian, as torch's files
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
  }
  return bytes;
}

codegen::Tensor tensor(std::vector<int64_t> shape, std::vector<float> data, bool is_float = true) {
  codegen::Tensor t;
  t.shape = std::move(shape);
  t.data = std::move(data);
  t.is_float = is_float;
  return t;
}

}  // namespace

TinyCheckpoint tiny_checkpoint(const std::string& folder) {
  PickleWriter p;
  p.proto(2).empty_dict().binput(0).mark();
  p.unicode("conv.weight").torch_tensor("FloatStorage", "0", 4, 0, {2, 1, 1, 2}, {2, 2, 2, 1});
  p.unicode("conv.weight_t").torch_tensor("FloatStorage", "0", 4, 0, {2, 2}, {1, 2});
  p.unicode("bn.running_var").torch_tensor("DoubleStorage", "1", 2, 0, {2}, {1});
  p.unicode("bn.num_batches_tracked").torch_tensor("LongStorage", "2", 1, 0, {}, {});
  p.unicode("head.bias").torch_tensor("HalfStorage", "3", 3, 1, {2}, {1});
  p.setitems().stop();

  const std::vector<uint16_t> halves = {0x3c00, 0xc000, 0x3800};  // 1.0, -2.0, 0.5
  TinyCheckpoint out;
  out.zip = write_zip({
      {folder + "/data.pkl", p.bytes()},
      {folder + "/byteorder", {'l', 'i', 't', 't', 'l', 'e'}},
      {folder + "/data/0", little_endian<float>({0.5f, -1.0f, 2.0f, 3.25f})},
      {folder + "/data/1", little_endian<double>({1.5, 0.25}), /*deflate=*/true},
      {folder + "/data/2", little_endian<int64_t>({7})},
      {folder + "/data/3", little_endian<uint16_t>(halves)},
      {folder + "/version", {'3', '\n'}},
  });
  out.expected["conv.weight"] = tensor({2, 1, 1, 2}, {0.5f, -1.0f, 2.0f, 3.25f});
  out.expected["conv.weight_t"] = tensor({2, 2}, {0.5f, 2.0f, -1.0f, 3.25f});
  out.expected["bn.running_var"] = tensor({2}, {1.5f, 0.25f});
  out.expected["bn.num_batches_tracked"] = tensor({}, {7.0f}, /*is_float=*/false);
  out.expected["head.bias"] = tensor({2}, {-2.0f, 0.5f});
  return out;
}

}  // namespace xfeat::fuzz
