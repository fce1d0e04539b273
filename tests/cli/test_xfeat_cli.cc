// The `xfeat` program as a user runs it: help, `devices`, a golden image, and every bad input
// path of `extract` (match and track have their own files).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "platform/io/npy.h"
#include "tests/support/run_command.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

using ::xfeat::testing::count_entries;
using ::xfeat::testing::make_temp_dir;
using ::xfeat::testing::run_command;

const std::string kXfeat = XFEAT_CLI_PATH;

TEST(XfeatCli, HelpOnEveryCommand) {
  for (const char* cmd : {"--help", "extract --help", "bench --help", "match --help", "track --help", "devices --help"}) {
    const auto r = run_command(kXfeat + " " + cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("usage: xfeat"), std::string::npos) << cmd << ": " << r.out;
  }
}

TEST(XfeatCli, DevicesListsCamerasOrSaysThereAreNone) {
  const auto r = run_command(kXfeat + " devices");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const bool none = r.out.find("no V4L2 capture devices found") != std::string::npos;
  const bool some = r.out.find("/dev/video") != std::string::npos;
  EXPECT_TRUE(none != some) << "either devices or the 'none found' message: " << r.out;
  const auto extra = run_command(kXfeat + " devices extra");
  EXPECT_EQ(extra.exit_code, 1);
  EXPECT_NE(extra.err.find("xfeat devices: error:"), std::string::npos) << extra.err;
}

TEST(XfeatCli, UnknownCommandAndOptionAreErrors) {
  auto r = run_command(kXfeat + " frobnicate");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
  r = run_command(kXfeat + " extract --top-kk 5 x.pgm");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("unknown option --top-kk"), std::string::npos) << r.err;
  r = run_command(kXfeat + " extract --top-k 0 x.pgm");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--top-k takes a whole number"), std::string::npos) << r.err;
}

TEST(XfeatCli, ExtractWritesTheGoldenLayout) {
  XFEAT_REQUIRE_SHARED(image, "golden/tum_00.pgm");
  const std::string out = make_temp_dir("extract") + "/features";
  const auto r = run_command(kXfeat + " extract " + image + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::NpyArray kp, sc, desc;
  ASSERT_TRUE(io::read_npy(out + "/keypoints.npy", &kp).is_ok());
  ASSERT_TRUE(io::read_npy(out + "/scores.npy", &sc).is_ok());
  ASSERT_TRUE(io::read_npy(out + "/descriptors.npy", &desc).is_ok());
  ASSERT_EQ(kp.shape.size(), 2u);
  EXPECT_EQ(kp.shape[1], 2);
  EXPECT_GT(kp.shape[0], 1000);
  EXPECT_EQ(sc.shape[0], kp.shape[0]);
  EXPECT_EQ(desc.shape[0], kp.shape[0]);
  EXPECT_EQ(desc.shape[1], 64);
  EXPECT_EQ(count_entries(out), 3) << "only the three arrays, no temporaries";
}

TEST(XfeatCli, ExtractSummaryAndTopK) {
  XFEAT_REQUIRE_SHARED(image, "golden/graffiti_1.pgm");
  const auto r = run_command(kXfeat + " extract " + image + " --top-k 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("100 keypoints"), std::string::npos) << r.out;
}

TEST(XfeatCli, ExtractReportsKeypointsInTheInputImagesPixels) {
  // A 640x480 source is area-resized to the 480x360 graph; keypoints come back in 640x480 pixels.
  XFEAT_REQUIRE_SHARED(image, "data/tum_fr2_desk/1311868169.163498.png");
  const std::string out = make_temp_dir("extract_big");
  const auto r = run_command(kXfeat + " extract " + image + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  io::NpyArray kp;
  ASSERT_TRUE(io::read_npy(out + "/keypoints.npy", &kp).is_ok());
  float max_x = 0, max_y = 0;
  for (int64_t i = 0; i < kp.shape[0]; ++i) {
    max_x = std::max(max_x, kp.f32[2 * i]);
    max_y = std::max(max_y, kp.f32[2 * i + 1]);
  }
  EXPECT_GT(max_x, 480.0f);
  EXPECT_LT(max_x, 640.0f);
  EXPECT_GT(max_y, 360.0f);
  EXPECT_LT(max_y, 480.0f);
}

TEST(XfeatCli, UnreadableImageIsAClearErrorWithNoOutput) {
  const std::string dir = make_temp_dir("bad_image");
  ASSERT_EQ(run_command("printf 'not an image' > " + dir + "/fake.png").exit_code, 0);
  for (const std::string& input : {dir + "/fake.png", dir + "/missing.pgm"}) {
    const std::string out = dir + "/out";
    const auto r = run_command(kXfeat + " extract " + input + " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << input;
    EXPECT_NE(r.err.find("xfeat extract: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(input), std::string::npos) << "the message names the file: " << r.err;
    EXPECT_EQ(run_command("test -e " + out).exit_code, 1) << "no output directory for a failed extract";
  }
}

TEST(XfeatCli, FifoDevicesAndHugeImagesAreClearErrorsAtOnce) {
  // Issue 14: `xfeat extract FIFO` blocked forever in open(); a .png symlink to /dev/zero was read
  // whole. Both are refused before reading; so is an image above --max-image-pixels.
  const std::string dir = make_temp_dir("hostile_image");
  ASSERT_EQ(run_command("mkfifo " + dir + "/fifo.png && ln -s /dev/zero " + dir + "/zero.png").exit_code, 0);
  {
    std::ofstream big(dir + "/big.pgm", std::ios::binary);
    big << "P5 64 64 255\n" << std::string(64 * 64, '\0');
  }
  const struct {
    std::string args, reason;
  } cases[] = {{dir + "/fifo.png", "is a FIFO, not a regular file"},
               {dir + "/zero.png", "is a character device, not a regular file"},
               {dir + "/big.pgm --max-image-pixels 4095", "exceeds the limit of 4095 pixels"},
               {dir + "/big.pgm --max-image-pixels 0", "--max-image-pixels"}};
  for (const auto& c : cases) {
    // `timeout` first: the emulator prefix (cross builds) goes before xfeat, not before timeout.
    const auto r = run_command("timeout 60 " + ::xfeat::testing::with_emulator(kXfeat + " extract " + c.args));
    EXPECT_EQ(r.exit_code, 1) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.reason), std::string::npos) << r.err;
  }
  const auto at_limit = run_command(kXfeat + " extract " + dir + "/big.pgm --max-image-pixels 4096");
  EXPECT_EQ(at_limit.exit_code, 0) << at_limit.err;
  const auto help = run_command(kXfeat + " track --help");
  EXPECT_NE(help.out.find("--max-image-pixels N"), std::string::npos) << help.out;
  run_command("rm -rf " + dir);
}

}  // namespace
}  // namespace xfeat
