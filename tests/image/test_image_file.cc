// read_gray_image / write_pgm / write_png_rgb: round trips, OpenCV's grey rules per format with
// hand-computed pixels, and every error path naming the file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "platform/io/exif_orientation.h"
#include "platform/io/image_file.h"
#include "tests/image/exif_fixture.h"
#include "tests/image/jpeg_fixture.h"
#include "tests/image/png_builder.h"

namespace xfeat::io {
namespace {

using image::GrayImage;
using image::GrayView;
using Bytes = std::vector<uint8_t>;

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "xfeat_image_" + std::to_string(::getpid()) + "_" + name;
}

void write_bytes(const std::string& path, const Bytes& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

void write_text(const std::string& path, const std::string& text) {
  write_bytes(path, Bytes(text.begin(), text.end()));
}

Bytes read_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(f), {});
}

// Byte by byte: GCC 12's -Warray-bounds misfires on vector::insert of small vectors at -O3.
void append(Bytes* out, const Bytes& more) {
  for (uint8_t b : more) out->push_back(b);
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

GrayImage read_ok(const std::string& path) {
  GrayImage img;
  const Status s = read_gray_image(path, &img);
  EXPECT_TRUE(s.is_ok()) << s.message();
  return img;
}

// The error must name the file and contain `reason`.
void expect_read_error(const std::string& path, const std::string& reason) {
  GrayImage img;
  img.width = 123;
  const Status s = read_gray_image(path, &img);
  ASSERT_FALSE(s.is_ok()) << path;
  EXPECT_NE(std::string(s.message()).find(path), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find(reason), std::string::npos) << s.message();
  EXPECT_EQ(img.width, 123) << "output touched on failure";
}

TEST(ImageFile, PgmRoundTripFromStridedView) {
  const int w = 5, h = 3, stride = 8;
  Bytes buffer(stride * h, 0xFF);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) buffer[y * stride + x] = static_cast<uint8_t>(y * 50 + x);
  const std::string path = temp_path("round.pgm");
  ASSERT_TRUE(write_pgm(path, GrayView{buffer.data(), w, h, stride}).is_ok());
  const GrayImage img = read_ok(path);
  ASSERT_EQ(img.width, w);
  ASSERT_EQ(img.height, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(img.pixels[y * w + x], y * 50 + x);
  EXPECT_FALSE(exists(path + ".part"));
  std::remove(path.c_str());
}

TEST(ImageFile, PngColourToGreyFollowsLibpngNotCvtColor) {
  // (R*9797 + G*19234 + B*3737) >> 15, truncated. Pure green gives 149 here, where cvtColor's
  // rounded 14-bit rule would give 150: OpenCV's PNG reader uses libpng's rule.
  const Bytes rgb = {0, 255, 0, 255, 0, 0, 0, 0, 255, 77, 77, 77, 200, 100, 50, 255, 255, 255};
  const std::string path = temp_path("colour.png");
  ASSERT_TRUE(write_png_rgb(path, rgb.data(), 3, 2).is_ok());
  EXPECT_FALSE(exists(path + ".part"));
  const GrayImage img = read_ok(path);
  ASSERT_EQ(img.width, 3);
  ASSERT_EQ(img.height, 2);
  EXPECT_EQ(img.pixels, (Bytes{149, 76, 29, 77, 124, 255}));
  std::remove(path.c_str());
}

TEST(ImageFile, PngWithSrgbChunkConvertsInLinearLight) {
  // libpng linearises with the file gamma (sRGB -> 1/2.2) before averaging: red 255 becomes
  // linear 76, shown as 255 * (76/255)^0.45455 = 147; grey pixels pass through.
  const Bytes row = {255, 0, 0, 90, 90, 90};
  const std::string path = temp_path("srgb.png");
  write_bytes(path, testing::PngBuilder(2, 1, 8, 2).add_chunk("sRGB", {0}).build({row}));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{147, 90}));
  write_bytes(path, testing::PngBuilder(2, 1, 8, 2).build({row}));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{76, 90}));
  std::remove(path.c_str());
}

TEST(ImageFile, SixteenBitPngKeepsHighByte) {
  // Colour at 16 bits, rounded: (0x1234*9797 + 0xFFFF*19234 + 0x0100*3737 + 16384) >> 15 = 39890,
  // high byte 155. Grey: 0xABCD -> 0xAB.
  const std::string path = temp_path("sixteen.png");
  write_bytes(path, testing::PngBuilder(1, 1, 16, 2).build({{0x12, 0x34, 0xFF, 0xFF, 0x01, 0x00}}));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{155}));
  write_bytes(path, testing::PngBuilder(2, 1, 16, 0).build({{0xAB, 0xCD, 0x00, 0xFF}}));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{0xAB, 0x00}));
  std::remove(path.c_str());
}

TEST(ImageFile, PngAlphaIsDropped) {
  const std::string path = temp_path("alpha.png");
  write_bytes(path, testing::PngBuilder(2, 1, 8, 4).build({{10, 0, 20, 255}}));  // grey+alpha
  EXPECT_EQ(read_ok(path).pixels, (Bytes{10, 20}));
  write_bytes(path, testing::PngBuilder(1, 1, 8, 6).build({{0, 255, 0, 7}}));  // RGBA
  EXPECT_EQ(read_ok(path).pixels, (Bytes{149}));
  std::remove(path.c_str());
}

TEST(ImageFile, PpmUsesCvtColorRule) {
  // OpenCV's PPM reader: (R*4899 + G*9617 + B*1868 + 8192) >> 14; pure green -> 150.
  const std::string path = temp_path("colour.ppm");
  std::string ppm = "P6\n# made by a test\n2 1\n255\n";
  ppm += std::string("\x00\xFF\x00\xC8\x64\x32", 6);
  write_text(path, ppm);
  EXPECT_EQ(read_ok(path).pixels, (Bytes{150, 124}));
  write_text(path, "P3 2 1 255\n0 255 0\n200 100 50\n");
  EXPECT_EQ(read_ok(path).pixels, (Bytes{150, 124}));
  std::remove(path.c_str());
}

TEST(ImageFile, PgmMaxvalRulesMatchOpenCV) {
  const std::string path = temp_path("maxval.pgm");
  // Binary 8-bit: stored values, not rescaled by maxval.
  write_text(path, std::string("P5 3 1 100\n") + std::string("\x00\x32\x64", 3));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{0, 50, 100}));
  // ASCII: clamped to maxval, then v * 255 / maxval truncated; comments anywhere in the header.
  write_text(path, "P2\n# c1\n3 # c2\n1\n100\n0 50 150\n");
  EXPECT_EQ(read_ok(path).pixels, (Bytes{0, 127, 255}));
  // 16-bit big-endian: high byte, whatever maxval (a 12-bit 0x0FFF reads as 15, as in OpenCV).
  write_text(path, std::string("P5 2 1 65535\n") + std::string("\x12\x34\xFF\x00", 4));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{0x12, 0xFF}));
  write_text(path, std::string("P5 1 1 4095\n") + std::string("\x0F\xFF", 2));
  EXPECT_EQ(read_ok(path).pixels, (Bytes{0x0F}));
  std::remove(path.c_str());
}

TEST(ImageFile, ExifOrientationTurnsImageUpright) {
  // 3x2 image a b c / d e f, in each of the 8 EXIF orientations (OpenCV's ApplyExifOrientation).
  const Bytes src = {'a', 'b', 'c', 'd', 'e', 'f'};
  struct Case {
    int orientation, width, height;
    const char* pixels;
  };
  const Case cases[] = {{1, 3, 2, "abcdef"}, {2, 3, 2, "cbafed"}, {3, 3, 2, "fedcba"},
                        {4, 3, 2, "defabc"}, {5, 2, 3, "adbecf"}, {6, 2, 3, "daebfc"},
                        {7, 2, 3, "fcebda"}, {8, 2, 3, "cfbead"}};
  for (const Case& c : cases) {
    GrayImage img{3, 2, src};
    apply_exif_orientation(c.orientation, &img);
    EXPECT_EQ(img.width, c.width) << c.orientation;
    EXPECT_EQ(img.height, c.height) << c.orientation;
    EXPECT_EQ(std::string(img.pixels.begin(), img.pixels.end()), c.pixels) << c.orientation;
  }
}

TEST(ImageFile, ExifOrientationIsParsedInBothByteOrders) {
  for (int o = 1; o <= 8; ++o) {
    const Bytes le = testing::jpeg_header_with_orientation(o, true);
    const Bytes be = testing::jpeg_header_with_orientation(o, false);
    EXPECT_EQ(jpeg_exif_orientation(le.data(), le.size()), o);
    EXPECT_EQ(jpeg_exif_orientation(be.data(), be.size()), o);
  }
  const Bytes no_exif = {0xFF, 0xD8, 0xFF, 0xDA, 0, 2, 0xFF, 0xD9};
  EXPECT_EQ(jpeg_exif_orientation(no_exif.data(), no_exif.size()), 1);
  Bytes cut = testing::jpeg_header_with_orientation(6, true);
  cut.resize(20);  // segment length runs past the end
  EXPECT_EQ(jpeg_exif_orientation(cut.data(), cut.size()), 1);
}

TEST(ImageFile, JpegReadsLumaAndAppliesOrientation) {
  // 32x16, dark top-left 16x8 block on white. Orientation 6 (rotate 90 clockwise) moves the block
  // to the top-right of a 16x32 image.
  const int w = 32, h = 16;
  Bytes rgb(w * h * 3, 255);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) rgb[(y * w + x) * 3 + c] = 0;
  const Bytes jpeg = testing::encode_jpeg(rgb.data(), w, h, 3, 100);

  const std::string path = temp_path("photo.jpg");
  write_bytes(path, jpeg);
  GrayImage upright = read_ok(path);
  ASSERT_EQ(upright.width, w);
  ASSERT_EQ(upright.height, h);
  EXPECT_LT(upright.pixels[4 * w + 4], 40);
  EXPECT_GT(upright.pixels[4 * w + 28], 215);

  // Splice the APP1 segment of the header-only stream (after its SOI and tiny APP0, before SOS
  // and EOI) in right after the real JPEG's SOI.
  const Bytes exif = testing::jpeg_header_with_orientation(6, true);
  const Bytes app1(exif.begin() + 8, exif.end() - 6);
  Bytes rotated = {jpeg[0], jpeg[1]};
  append(&rotated, app1);
  append(&rotated, Bytes(jpeg.begin() + 2, jpeg.end()));
  write_bytes(path, rotated);
  GrayImage turned = read_ok(path);
  ASSERT_EQ(turned.width, h);
  ASSERT_EQ(turned.height, w);
  EXPECT_LT(turned.pixels[4 * h + 12], 40) << "block should be top-right";
  EXPECT_GT(turned.pixels[4 * h + 3], 215);
  EXPECT_GT(turned.pixels[28 * h + 12], 215);
  std::remove(path.c_str());
}

TEST(ImageFile, ErrorsNameTheFileAndReason) {
  expect_read_error(temp_path("does_not_exist.png"), "No such file");

  const std::string empty = temp_path("empty.png");
  write_bytes(empty, {});
  expect_read_error(empty, "empty file");

  const std::string text = temp_path("text.png");
  write_text(text, "this is a text file, not a picture\n");
  expect_read_error(text, "not a PNG, JPEG, PGM or PPM");

  const std::string truncated = temp_path("truncated.png");
  Bytes rgb(64 * 64 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 31 % 256);
  ASSERT_TRUE(write_png_rgb(truncated, rgb.data(), 64, 64).is_ok());
  Bytes png = read_bytes(truncated);
  png.resize(png.size() / 2);
  write_bytes(truncated, png);
  expect_read_error(truncated, "cannot decode PNG");

  const std::string short_pgm = temp_path("short.pgm");
  write_text(short_pgm, "P5 4 4 255\nabc");
  expect_read_error(short_pgm, "truncated pixel data");

  const std::string bad_header = temp_path("bad.pgm");
  write_text(bad_header, "P5 4 x 255\n");
  expect_read_error(bad_header, "bad P5 header");

  const std::string bitmap = temp_path("bitmap.pbm");
  write_text(bitmap, "P1 1 1 0\n");
  expect_read_error(bitmap, "PBM");

  for (const std::string& p : {empty, text, truncated, short_pgm, bad_header, bitmap})
    std::remove(p.c_str());
}

TEST(ImageFile, FailedWriteLeavesNoFile) {
  const Bytes pixels(4, 9);
  const std::string in_missing_dir = temp_path("no_such_dir/out.pgm");
  const Status s = write_pgm(in_missing_dir, GrayView{pixels.data(), 2, 2, 2});
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find(in_missing_dir), std::string::npos) << s.message();

  // Renaming onto a directory fails after the data was written: the temporary must be removed.
  const std::string dir = temp_path("a_directory");
  ASSERT_EQ(::mkdir(dir.c_str(), 0700), 0);
  EXPECT_FALSE(write_png_rgb(dir, Bytes(12, 1).data(), 2, 2).is_ok());
  EXPECT_FALSE(exists(dir + ".part"));
  ::rmdir(dir.c_str());

  EXPECT_FALSE(write_pgm(temp_path("x.pgm"), GrayView{nullptr, 2, 2, 2}).is_ok());
  EXPECT_FALSE(write_png_rgb(temp_path("x.png"), pixels.data(), 0, 2).is_ok());
}

}  // namespace
}  // namespace xfeat::io
