// xfeat-codegen as the build runs it, fed every kind of bad weights: each must give a clear
// error, exit status 1, and leave the output directory exactly as it was (empty).
#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "codegen/io/zip_archive.h"
#include "tests/fuzz/seeds/zip_writer.h"
#include "tests/support/run_command.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using ::xfeat::testing::count_entries;
using ::xfeat::testing::make_temp_dir;
using ::xfeat::testing::run_command;
using ::xfeat::testing::slurp;

const std::string kCodegen = XFEAT_CODEGEN_PATH;

void write_file(const std::string& path, const std::string& bytes) {
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

// Copies a checkpoint entry by entry, letting `edit` change any entry's bytes: a checkpoint with
// one thing wrong and valid CRCs.
void rewrite_zip(const std::string& from, const std::string& to,
                 const std::function<void(const std::string&, std::string*)>& edit) {
  const std::string bytes = slurp(from);
  const codegen::ZipArchive zip(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), from);
  std::vector<fuzz::ZipFileEntry> entries;
  for (const std::string& name : zip.entry_names()) {
    const std::vector<uint8_t> data = zip.read_entry(name, 64 << 20);
    std::string text(data.begin(), data.end());
    edit(name, &text);
    entries.push_back({name, std::vector<uint8_t>(text.begin(), text.end())});
  }
  const std::vector<uint8_t> out = fuzz::write_zip(entries);
  write_file(to, std::string(out.begin(), out.end()));
}

struct Outcome {
  int exit_code;
  std::string err;
  int files_written;
};

Outcome run_codegen(const std::string& weights) {
  const std::string out = make_temp_dir("codegen_out");
  const auto r = run_command(kCodegen + " --weights '" + weights + "' --out " + out);
  return {r.exit_code, r.err, count_entries(out)};
}

void expect_refused(const Outcome& o, const std::string& message_part) {
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("xfeat-codegen: error:"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(message_part), std::string::npos) << "expected '" << message_part << "' in: " << o.err;
  EXPECT_EQ(o.files_written, 0) << "a failed run must leave nothing behind";
}

TEST(CodegenCli, Help) {
  const auto r = run_command(kCodegen + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("usage: xfeat-codegen"), std::string::npos);
}

TEST(CodegenCli, GeneratesFromTheOfficialCheckpoint) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const std::string out = make_temp_dir("codegen_ok");
  const auto r = run_command(kCodegen + " --weights " + pt + " --frame-size 480x360 --frame-size 640x480 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("xfeat 480x360 (network 480x352)"), std::string::npos) << r.out;
  for (const char* f : {"xfeat_model.h", "xfeat_weights.cc", "xfeat_graph_480x360.cc", "xfeat_graph_640x480.cc",
                        "plan.json", "plan_640x480.json"})
    EXPECT_TRUE(::xfeat::testing::path_exists(out + "/" + f)) << f;
  // XFeat*: per size two dense graphs (scales 0.6, 1.3) with their plans, and one fine_matcher.
  for (const char* f : {"xfeat_dense_graph_480x360_s0_6.cc", "xfeat_dense_graph_480x360_s1_3.cc",
                        "xfeat_dense_graph_640x480_s0_6.cc", "xfeat_dense_graph_640x480_s1_3.cc",
                        "plan_dense_480x360_s0_6.json", "plan_dense_480x360_s1_3.json",
                        "plan_dense_640x480_s0_6.json", "plan_dense_640x480_s1_3.json", "xfeat_fine_matcher.cc"})
    EXPECT_TRUE(::xfeat::testing::path_exists(out + "/" + f)) << f;
  EXPECT_EQ(count_entries(out), 15);
  const std::string dense_plan = slurp(out + "/plan_dense_480x360_s1_3.json");
  for (const char* key : {"\"input_scale\": 1.3", "\"scaled_size\": [624, 468]", "\"network_size\": [608, 448]"})
    EXPECT_NE(dense_plan.find(key), std::string::npos) << key;
  EXPECT_EQ(dense_plan.find("keypoint_head"), std::string::npos) << "dense graphs compute no keypoint head";
  EXPECT_NE(slurp(out + "/xfeat_fine_matcher.cc").find("true, 128, 64, 512, 5"), std::string::npos);
  const std::string plan = slurp(out + "/plan.json");
  for (const char* key : {"\"frame_size\": [480, 360]", "\"arena_bytes\"", "\"weight_bytes\"", "\"layers\"",
                          "\"macs\"", "\"offset\""})
    EXPECT_NE(plan.find(key), std::string::npos) << key;
}

TEST(CodegenCli, GeneratesFromTheFoldedOnnxExport) {
  XFEAT_REQUIRE_SHARED(onnx, "weights/xfeat_backbone.onnx");
  const std::string out = make_temp_dir("codegen_onnx");
  const auto r = run_command(kCodegen + " --weights " + onnx + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count_entries(out), 9);  // 4 sparse + 2 dense graphs, their plans, the fine_matcher
  // The backbone export has no fine_matcher: XFeat* is marked unavailable, not an error.
  EXPECT_NE(slurp(out + "/xfeat_fine_matcher.cc").find("{false,"), std::string::npos);
}

TEST(CodegenCli, MissingEmptyAndForeignFiles) {
  const std::string dir = make_temp_dir("codegen_bad");
  expect_refused(run_codegen(dir + "/nothing.pt"), "cannot open weights");
  write_file(dir + "/empty.pt", "");
  expect_refused(run_codegen(dir + "/empty.pt"), "empty");
  write_file(dir + "/notes.txt", "these are not the weights you are looking for\n");
  expect_refused(run_codegen(dir + "/notes.txt"), "notes.txt");
}

TEST(CodegenCli, TruncatedCheckpoint) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const std::string full = slurp(pt);
  const std::string dir = make_temp_dir("codegen_trunc");
  for (size_t cut : {size_t{4}, size_t{100}, size_t{13000}, full.size() / 2, full.size() - 100, full.size() - 1}) {
    SCOPED_TRACE("truncated at " + std::to_string(cut) + " of " + std::to_string(full.size()));
    const std::string path = dir + "/cut_" + std::to_string(cut) + ".pt";
    write_file(path, full.substr(0, cut));
    expect_refused(run_codegen(path), "cut_" + std::to_string(cut) + ".pt");
  }
}

TEST(CodegenCli, WrongTensorShape) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const std::string path = make_temp_dir("codegen_shape") + "/wrong_shape.pt";
  // skip1.1.weight is pickled with size (24, 1, 1, 1) as BININT1 opcodes: make it (23, 1, 1, 1).
  rewrite_zip(pt, path, [](const std::string& name, std::string* data) {
    if (name.find("data.pkl") == std::string::npos) return;
    const size_t at = data->find(std::string("(K\x18K\x01K\x01K\x01t", 10));
    ASSERT_NE(at, std::string::npos);
    (*data)[at + 2] = '\x17';
  });
  expect_refused(run_codegen(path), "tensor skip1.1.weight has shape [23,1,1,1], expected [24,1,1,1]");
}

TEST(CodegenCli, ForbiddenPickleGlobal) {
  XFEAT_REQUIRE_SHARED(pt, "weights/xfeat.pt");
  const std::string path = make_temp_dir("codegen_global") + "/evil.pt";
  // A pickle that would call os.system if a normal unpickler loaded it.
  rewrite_zip(pt, path, [](const std::string& name, std::string* data) {
    if (name.find("data.pkl") != std::string::npos) *data = std::string("\x80\x02" "cposix\nsystem\nX\x04\x00\x00\x00true\x85R.", 28);
  });
  expect_refused(run_codegen(path), "posix system");
}

TEST(CodegenCli, BadArguments) {
  auto r = run_command(kCodegen + " --weights x.pt");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = run_command(kCodegen + " --weights x.pt --out /tmp --frame-size 480by360");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad --frame-size"), std::string::npos) << r.err;
  r = run_command(kCodegen + " --weights x.pt --out /nonexistent/dir");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace xfeat
