// read_checkpoint on a hand-written tiny checkpoint (dtypes, views, offsets), on the real
// xfeat.pt (122 tensors, values checked against Python's zipfile+struct), and on broken files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "codegen/codegen_error.h"
#include "codegen/io/checkpoint_reader.h"
#include "codegen/io/file_bytes.h"
#include "codegen/io/zip_archive.h"
#include "tests/fuzz/seeds/pickle_writer.h"
#include "tests/fuzz/seeds/seed_corpus.h"
#include "tests/fuzz/seeds/tiny_checkpoint.h"
#include "tests/fuzz/seeds/zip_writer.h"
#include "tests/support/child_usage.h"
#include "tests/support/shared_data.h"

namespace xfeat::codegen {
namespace {

using fuzz::PickleWriter;
using fuzz::write_zip;

std::string error_of(const std::vector<uint8_t>& bytes) {
  try {
    read_checkpoint(bytes, "broken.pt");
  } catch (const CodegenError& e) {
    return e.what();
  }
  return "";
}

// One-tensor checkpoint around a hand-written data.pkl, with storage "0" of `storage_bytes`.
std::vector<uint8_t> checkpoint_with(const PickleWriter& pickle, size_t storage_bytes = 16) {
  return write_zip(
      {{"c/data.pkl", pickle.bytes()}, {"c/data/0", std::vector<uint8_t>(storage_bytes, 0)}});
}

PickleWriter one_tensor(int64_t numel, int64_t offset, const std::vector<int64_t>& sizes,
                        const std::vector<int64_t>& strides) {
  PickleWriter p;
  p.proto(2).empty_dict().unicode("t").torch_tensor("FloatStorage", "0", numel, offset, sizes,
                                                    strides);
  p.setitem().stop();
  return p;
}

void expect_same(const TensorMap& actual, const TensorMap& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (const auto& [name, tensor] : expected) {
    auto it = actual.find(name);
    ASSERT_NE(it, actual.end()) << name;
    EXPECT_EQ(it->second.shape, tensor.shape) << name;
    EXPECT_EQ(it->second.data, tensor.data) << name;
    EXPECT_EQ(it->second.is_float, tensor.is_float) << name;
  }
}

TEST(CheckpointReader, TinyCheckpointDtypesViewsAndOffsets) {
  const fuzz::TinyCheckpoint tiny = fuzz::tiny_checkpoint();
  expect_same(read_checkpoint(tiny.zip, "tiny.pt"), tiny.expected);
}

TEST(CheckpointReader, TopFolderNameIsFree) {
  for (const char* folder : {"archive", "some_model-v2"}) {
    const fuzz::TinyCheckpoint tiny = fuzz::tiny_checkpoint(folder);
    expect_same(read_checkpoint(tiny.zip, folder), tiny.expected);
  }
}

TEST(CheckpointReader, ProtocolFourStreamWithMetadata) {
  // STACK_GLOBAL, MEMOIZE and BUILD of {'_metadata': ...}, as newer torch versions write.
  PickleWriter p;
  p.proto(4).short_unicode("collections").short_unicode("OrderedDict").op(0x93).op(0x94);
  p.empty_tuple().reduce().op(0x94);
  p.short_unicode("w").torch_tensor("FloatStorage", "0", 2, 0, {2}, {1}).setitem();
  p.empty_dict().short_unicode("_metadata").empty_dict().setitem().build().stop();
  const std::vector<uint8_t> zip =
      write_zip({{"m/data.pkl", p.bytes()}, {"m/data/0", {0, 0, 128, 63, 0, 0, 0, 64}}});
  const TensorMap tensors = read_checkpoint(zip, "p4.pt");
  ASSERT_EQ(tensors.size(), 1u);
  EXPECT_EQ(tensors.at("w").data, (std::vector<float>{1.0f, 2.0f}));
}

TEST(CheckpointReader, FuzzSeedsAreValidCheckpoints) {
  for (const fuzz::Corpus& corpus : fuzz::seed_corpora()) {
    if (corpus.reader != "checkpoint_reader") continue;
    for (const fuzz::Seed& seed : corpus.seeds) {
      EXPECT_NO_THROW(read_checkpoint(seed.bytes, seed.name)) << seed.name;
    }
  }
}

TEST(CheckpointReader, BroadcastViewsCountTowardsTheFileBudget) {
  // Each [2^21] stride-0 view of one float is legal alone; three exceed the 2^22 total.
  PickleWriter p;
  p.proto(2).empty_dict().mark();
  for (const char* name : {"a", "b", "c"}) {
    p.unicode(name).torch_tensor("FloatStorage", "0", 4, 0, {int64_t{1} << 21}, {0});
  }
  p.setitems().stop();
  EXPECT_NE(error_of(checkpoint_with(p)).find("add up to more than 4194304 elements"),
            std::string::npos);
}

TEST(CheckpointReader, StridesAreCheckedAgainstTheStorage) {
  // Storage "0" holds 4 floats; a [3] view with stride 2 would read element 4.
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 0, {3}, {2}))).find("reaches past its storage"),
            std::string::npos);
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 3, {2}, {1}))).find("reaches past"),
            std::string::npos);
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 4, {1}, {1}))).find("offset lies outside"),
            std::string::npos);
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 0, {2}, {-1}))).find("negative stride"),
            std::string::npos);
  // A broadcast view (stride 0) stays inside and is legal.
  const TensorMap ok = read_checkpoint(checkpoint_with(one_tensor(4, 1, {3}, {0})), "ok.pt");
  EXPECT_EQ(ok.at("t").data.size(), 3u);
}

TEST(CheckpointReader, AbsurdShapesAreRefusedBeforeAllocating) {
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 0, {1 << 20, 1 << 20}, {0, 0})))
                .find("more than 4194304 elements"),
            std::string::npos);
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 0, {-1}, {1}))).find("negative size"),
            std::string::npos);
  EXPECT_NE(
      error_of(checkpoint_with(one_tensor(int64_t{1} << 40, 0, {1}, {1}))).find("out of range"),
      std::string::npos);
  EXPECT_NE(error_of(checkpoint_with(one_tensor(4, 0, {2, 2}, {1}))).find("differ in rank"),
            std::string::npos);
}

TEST(CheckpointReader, StorageMustHaveNumelTimesElementSize) {
  const std::string error = error_of(checkpoint_with(one_tensor(4, 0, {4}, {1}), 15));
  EXPECT_NE(error.find("tensor 't' in broken.pt"), std::string::npos) << error;
  EXPECT_NE(error.find("has 15 bytes, expected 16"), std::string::npos) << error;
}

TEST(CheckpointReader, ForbiddenGlobalInDataPkl) {
  PickleWriter p;
  p.proto(2).global("os", "system").unicode("ls").op(0x85).reduce().stop();
  const std::string error = error_of(checkpoint_with(p));
  EXPECT_NE(error.find("forbidden global 'os system'"), std::string::npos) << error;
  EXPECT_NE(error.find("c/data.pkl"), std::string::npos) << error;
}

// Issue 14: a 471-byte checkpoint forging its storage size and a deflate bomb both made
// xfeat-codegen reach 2-3 GB. Storage sizes are bounded by what XFeat's tensors need
// (kMaxTensorElements) before any entry is inflated: refused within 100 ms and 64 MB.
TEST(CheckpointReader, ForgedStorageSizesAndDeflateBombsFailFast) {
  std::vector<uint8_t> bomb;
  {
    // 64 MB of zeros deflate to ~64 KB; the pickle claims exactly that many floats.
    std::vector<uint8_t> zeros(64u << 20, 0);
    PickleWriter p;
    p.proto(2).empty_dict().unicode("t").torch_tensor("FloatStorage", "0", int64_t{16} << 20, 0,
                                                      {int64_t{16} << 20}, {1});
    p.setitem().stop();
    bomb = write_zip({{"c/data.pkl", p.bytes()}, {"c/data/0", zeros, /*deflate=*/true}});
  }
  std::vector<uint8_t> small_claim_bomb;
  {
    std::vector<uint8_t> zeros(64u << 20, 0);
    small_claim_bomb = write_zip(
        {{"c/data.pkl", one_tensor(4, 0, {4}, {1}).bytes()}, {"c/data/0", zeros, true}});
  }
  const std::vector<uint8_t> forged = checkpoint_with(one_tensor(int64_t{1} << 28, 0, {1}, {1}));
  const struct {
    const char* name;
    const std::vector<uint8_t>& bytes;
    const char* reason;
  } cases[] = {{"deflate bomb claiming 16M floats", bomb, "out of range"},
               {"deflate bomb behind a 4-float storage", small_claim_bomb, "expected 16"},
               {"forged 2^28-element storage", forged, "out of range"}};
  const xfeat::testing::FailFastBound bound = xfeat::testing::fail_fast_bound();
  for (const auto& c : cases) {
    const xfeat::testing::ChildUsage usage = xfeat::testing::run_in_child(
        [&] { return error_of(c.bytes).find(c.reason) != std::string::npos; });
    std::printf("%s (%zu bytes): %.1f ms CPU, %.1f MB peak RSS\n", c.name, c.bytes.size(),
                usage.cpu_ms, usage.max_rss_bytes / 1048576.0);
    EXPECT_TRUE(usage.succeeded) << c.name << ": " << error_of(c.bytes);
    EXPECT_LT(usage.cpu_ms, bound.cpu_ms) << c.name;
    EXPECT_LT(usage.max_rss_bytes, bound.max_rss_bytes) << c.name;
  }
}

TEST(CheckpointReader, RefusesWrongLayouts) {
  PickleWriter p = one_tensor(4, 0, {4}, {1});
  const std::vector<uint8_t> storage(16, 0);
  EXPECT_NE(error_of(write_zip({{"data.pkl", p.bytes()}})).find("has no <folder>/data.pkl"),
            std::string::npos);
  EXPECT_NE(error_of(write_zip({{"a/data.pkl", p.bytes()}, {"b/data.pkl", p.bytes()}}))
                .find("several top folders"),
            std::string::npos);
  EXPECT_NE(error_of(write_zip({{"a/data.pkl", p.bytes()}})).find("'a/data/0' is missing"),
            std::string::npos);
  EXPECT_NE(error_of(write_zip({{"a/data.pkl", p.bytes()},
                                {"a/data/0", storage},
                                {"a/byteorder", {'b', 'i', 'g'}}}))
                .find("big-endian"),
            std::string::npos);
  PickleWriter not_tensor;
  not_tensor.proto(2).empty_dict().unicode("x").integer(3).setitem().stop();
  EXPECT_NE(error_of(checkpoint_with(not_tensor)).find("tensor 'x' in broken.pt: value is a int"),
            std::string::npos);
  PickleWriter list_root;
  list_root.proto(2).empty_list().stop();
  EXPECT_NE(error_of(checkpoint_with(list_root)).find("holds a list, expected a state dict"),
            std::string::npos);
}

TEST(CheckpointReader, EmptyAndUnreadableFiles) {
  EXPECT_NE(error_of({}).find("broken.pt is empty (0 bytes)"), std::string::npos);
  const std::string path = ::testing::TempDir() + "/xfeat_empty_checkpoint.pt";
  { std::ofstream touch(path, std::ios::binary); }
  try {
    read_checkpoint_file(path);
    FAIL() << "expected CodegenError";
  } catch (const CodegenError& e) {
    EXPECT_NE(std::string(e.what()).find(path + " is empty"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
  EXPECT_THROW(read_checkpoint_file("/nonexistent/xfeat.pt"), CodegenError);
  EXPECT_THROW(read_checkpoint_file("/"), CodegenError);
}

// Values below were read with Python's zipfile + struct from xfeat/data/<key>.
TEST(CheckpointReader, RealXFeatCheckpoint) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat.pt");
  const TensorMap tensors = read_checkpoint_file(path);
  ASSERT_EQ(tensors.size(), 122u);

  const Tensor& conv = tensors.at("block5.1.layer.0.weight");
  EXPECT_EQ(conv.shape, (std::vector<int64_t>{128, 128, 3, 3}));
  EXPECT_TRUE(conv.is_float);
  EXPECT_FLOAT_EQ(conv.data[0], -0.06687645614147186f);
  EXPECT_FLOAT_EQ(conv.data[1], 0.004293370060622692f);
  EXPECT_FLOAT_EQ(conv.data[147455], 0.08653739839792252f);

  const Tensor& var = tensors.at("block1.0.layer.1.running_var");
  EXPECT_EQ(var.shape, (std::vector<int64_t>{4}));
  EXPECT_FLOAT_EQ(var.data[0], 0.02619933895766735f);
  EXPECT_FLOAT_EQ(var.data[3], 0.02623767778277397f);
  EXPECT_FLOAT_EQ(tensors.at("block1.0.layer.1.running_mean").data[3], 0.0009461470181122422f);

  const Tensor& tracked = tensors.at("block1.0.layer.1.num_batches_tracked");
  EXPECT_TRUE(tracked.shape.empty());
  EXPECT_FALSE(tracked.is_float);
  EXPECT_EQ(tracked.data, (std::vector<float>{0.0f}));

  EXPECT_EQ(tensors.at("skip1.1.weight").shape, (std::vector<int64_t>{24, 1, 1, 1}));
  EXPECT_FLOAT_EQ(tensors.at("skip1.1.bias").data[23], 1.7057889699935913f);
  EXPECT_EQ(tensors.at("keypoint_head.3.weight").shape, (std::vector<int64_t>{65, 64, 1, 1}));
  EXPECT_FLOAT_EQ(tensors.at("keypoint_head.3.weight").data[4159], -0.2841905951499939f);
  const Tensor& fine = tensors.at("fine_matcher.0.weight");
  EXPECT_EQ(fine.shape, (std::vector<int64_t>{512, 128}));
  EXPECT_FLOAT_EQ(fine.data[128], -0.02028701640665531f);  // row 1, column 0: [out,in]
  EXPECT_FLOAT_EQ(tensors.at("fine_matcher.12.bias").data[63], -0.18978945910930634f);

  int integer_tensors = 0;
  for (const auto& [name, tensor] : tensors) {
    EXPECT_EQ(static_cast<int64_t>(tensor.data.size()), element_count(tensor.shape)) << name;
    if (!tensor.is_float) {
      ++integer_tensors;
      EXPECT_NE(name.find("num_batches_tracked"), std::string::npos) << name;
    }
  }
  EXPECT_EQ(integer_tensors, 27);  // 23 BasicLayers + 4 fine-matcher BatchNorms
}

TEST(CheckpointReader, RealCheckpointUnderAnotherTopFolder) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat.pt");
  const std::vector<uint8_t> original = read_file_bytes(path);
  ZipArchive zip(original.data(), original.size(), path);
  std::vector<fuzz::ZipFileEntry> renamed;
  for (const std::string& name : zip.entry_names()) {
    ASSERT_EQ(name.rfind("xfeat/", 0), 0u) << name;
    renamed.push_back({"archive/" + name.substr(6), zip.read_entry(name, 1 << 24)});
  }
  expect_same(read_checkpoint(write_zip(renamed), "archive.pt"), read_checkpoint(original, path));
}

TEST(CheckpointReader, TruncatedRealCheckpointIsRefused) {
  XFEAT_REQUIRE_SHARED(path, "weights/xfeat.pt");
  const std::vector<uint8_t> whole = read_file_bytes(path);
  for (size_t cut : {size_t{0}, size_t{10}, size_t{1000}, whole.size() / 2, whole.size() - 1,
                     whole.size() - 100}) {
    const std::vector<uint8_t> truncated(whole.begin(),
                                         whole.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_THROW(read_checkpoint(truncated, "truncated.pt"), CodegenError) << "cut at " << cut;
  }
}

}  // namespace
}  // namespace xfeat::codegen
