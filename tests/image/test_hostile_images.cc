// Issue 14's hostile image files, as regression tests: the inputs that broke stb_image decode to
// a clear error or to the same image every time; headers claiming huge images, oversized files,
// FIFOs and devices fail at once, within 100 ms of CPU and 64 MB of peak RSS, measured in a child
// process (tests/support/child_usage.h) so the test process's own memory does not count.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "platform/io/image_file.h"
#include "tests/image/hostile_images.h"
#include "tests/support/child_usage.h"

namespace xfeat::io {
namespace {

using Bytes = std::vector<uint8_t>;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "xfeat_hostile_" + std::to_string(::getpid()) + "_" + name;
}

std::string write_temp(const std::string& name, const Bytes& bytes) {
  const std::string path = temp_path(name);
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Fills freed heap with a pattern, so a decoder reading uninitialised memory would see different
// garbage on its next run.
void scribble_heap(uint8_t pattern) {
  std::vector<Bytes> blocks;
  for (size_t size = 64; size <= (size_t{1} << 20); size *= 4) blocks.emplace_back(size, pattern);
}

// The error names the file and contains `reason`; the read ran within the fail-fast bounds.
void expect_fails_fast(const std::string& path, const std::string& reason,
                       const ImageLimits& limits = ImageLimits{}) {
  const testing::FailFastBound bound = testing::fail_fast_bound();
  const testing::ChildUsage usage = testing::run_in_child([&] {
    image::GrayImage img;
    const Status s = read_gray_image(path, &img, limits);
    const std::string message = s.message();
    if (s) std::fprintf(stderr, "%s: decoded %dx%d, expected an error\n", path.c_str(), img.width, img.height);
    else if (message.find(path) == std::string::npos || message.find(reason) == std::string::npos)
      std::fprintf(stderr, "unexpected message: %s\n", message.c_str());
    return !s && message.find(path) != std::string::npos && message.find(reason) != std::string::npos;
  });
  std::printf("%s: %.1f ms CPU, %.1f MB peak RSS\n", path.c_str(), usage.cpu_ms,
              usage.max_rss_bytes / 1048576.0);
  EXPECT_TRUE(usage.succeeded) << path << " should fail with '" << reason << "'";
  EXPECT_LT(usage.cpu_ms, bound.cpu_ms) << path;
  EXPECT_LT(usage.max_rss_bytes, bound.max_rss_bytes) << path;
}

TEST(HostileImages, ChildUsageSeesTheChildsOwnAllocations) {
  // The measurement itself: 96 MB touched in the child shows in its peak RSS.
  const testing::ChildUsage usage = testing::run_in_child([] {
    std::vector<uint8_t> block(96u << 20, 1);
    return block[12345] == 1;
  });
  EXPECT_TRUE(usage.succeeded);
  if (!usage.measured) GTEST_SKIP() << "no forked child under the emulator (tests/support/child_usage.h)";
  EXPECT_GE(usage.max_rss_bytes, 96L << 20);
}

TEST(HostileImages, StbReproducersGiveAClearErrorOrTheSameImageEveryTime) {
  const struct {
    const char* name;
    Bytes bytes;
  } cases[] = {{"huffman_counts_past_256.jpg", testing::jpeg_huffman_counts_past_256()},
               {"palette_index_beyond_palette.png", testing::png_palette_index_beyond_palette()},
               {"undefined_huffman_table.jpg", testing::jpeg_scan_with_undefined_huffman_table()}};
  for (const auto& c : cases) {
    const std::string path = write_temp(c.name, c.bytes);
    image::GrayImage first, second;
    scribble_heap(0x00);
    const Status a = read_gray_image(path, &first);
    scribble_heap(0xA5);
    const Status b = read_gray_image(path, &second);
    std::printf("%s: %s\n", c.name, a ? "decoded" : a.message());
    ASSERT_EQ(a.is_ok(), b.is_ok()) << c.name;
    if (a) {
      EXPECT_EQ(first.width, second.width);
      EXPECT_EQ(first.pixels, second.pixels) << c.name << " decodes differently run to run";
    } else {
      EXPECT_STREQ(a.message(), b.message());
      EXPECT_NE(std::string(a.message()).find(path), std::string::npos) << a.message();
    }
    std::remove(path.c_str());
  }
}

TEST(HostileImages, PixelsBeyondThePaletteReadAsLibpngsZeroedEntries) {
  const std::string path = write_temp("palette.png", testing::png_palette_index_beyond_palette());
  image::GrayImage img;
  const Status s = read_gray_image(path, &img);
  ASSERT_TRUE(s.is_ok()) << s.message();
  // (R*9797 + G*19234 + B*3737) >> 15 of the two entries, then black for indices 2 and 200.
  EXPECT_EQ(img.pixels, (Bytes{(10 * 9797 + 20 * 19234 + 30 * 3737) >> 15,
                               (200 * 9797 + 150 * 19234 + 100 * 3737) >> 15, 0, 0}));
  std::remove(path.c_str());
}

TEST(HostileImages, HeadersClaimingHugeImagesFailFast) {
  const struct {
    const char* name;
    Bytes bytes;
    const char* reason;
  } cases[] = {
      {"claims_16384x16384.ppm", testing::ppm_claiming(16384, 16384), "exceeds the limit of 67108864 pixels"},
      {"claims_8192x8192.ppm", testing::ppm_claiming(8192, 8192), "truncated pixel data"},
      {"claims_8192x8192_ascii.pgm", [] {
         Bytes b = testing::ppm_claiming(8192, 8192);
         b[1] = '2';
         return b;
       }(), "truncated pixel data"},
      {"claims_16384x16384.png", testing::png_claiming(16384, 16384), "exceeds the limit"},
      {"claims_100000x1.png", testing::png_claiming(100000, 1, 1), "cannot decode PNG"},
      {"claims_65000x65000.jpg", testing::jpeg_claiming(65000, 65000), "exceeds the limit"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp(c.name, c.bytes);
    std::printf("%s: %zu bytes\n", c.name, c.bytes.size());
    expect_fails_fast(path, c.reason);
    std::remove(path.c_str());
  }
}

TEST(HostileImages, LoweredPixelLimitIsNamedInTheError) {
  std::vector<std::vector<uint8_t>> rows(64, std::vector<uint8_t>(64, 7));
  const std::string path = write_temp("64x64.png", testing::PngBuilder(64, 64, 8, 0).build(rows));
  ImageLimits limits;
  limits.max_pixels = 4095;
  expect_fails_fast(path, "image size 64x64 exceeds the limit of 4095 pixels", limits);
  limits.max_pixels = 4096;
  image::GrayImage img;
  EXPECT_TRUE(read_gray_image(path, &img, limits).is_ok());
  std::remove(path.c_str());
}

TEST(HostileImages, OversizedFilesAreRefusedBeforeReading) {
  // A sparse 2.2 GB file: refused from its size, never read.
  const std::string big = temp_path("huge.png");
  const int fd = ::open(big.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t{2200} << 20), 0);
  ::close(fd);
  expect_fails_fast(big, "file too large");
  std::remove(big.c_str());
}

TEST(HostileImages, FifosDevicesAndDirectoriesFailAtOnce) {
  const std::string fifo = temp_path("fifo.png");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string zero = temp_path("zero.png");
  ASSERT_EQ(::symlink("/dev/zero", zero.c_str()), 0);
  const std::string dir = temp_path("directory.jpg");
  ASSERT_EQ(::mkdir(dir.c_str(), 0700), 0);
  for (const auto& [path, kind] : {std::pair<std::string, std::string>{fifo, "is a FIFO"},
                                   {zero, "is a character device"},
                                   {dir, "is a directory"}}) {
    const testing::ChildUsage usage = testing::run_in_child([&] {
      ::alarm(5);  // a hang fails the test instead of blocking it
      image::GrayImage img;
      const Status s = read_gray_image(path, &img);
      return !s && std::strstr(s.message(), path.c_str()) && std::strstr(s.message(), kind.c_str());
    });
    EXPECT_TRUE(usage.succeeded) << path << ": expected '" << kind << "'";
    EXPECT_LT(usage.wall_ms, 1000) << path;
  }
  std::remove(fifo.c_str());
  std::remove(zero.c_str());
  ::rmdir(dir.c_str());
}

}  // namespace
}  // namespace xfeat::io
