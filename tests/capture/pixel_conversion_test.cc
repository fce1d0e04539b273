// Pixel formats -> grey, fitting and the converter, checked on frames small enough to work out by
// hand.
#include <gtest/gtest.h>

#include <linux/videodev2.h>

#include <string>
#include <vector>

#include "platform/capture/frame_converter.h"
#include "xfeat/frame_fit.h"
#include "platform/capture/luma_extract.h"
#include "platform/capture/pixel_format.h"
#include "tests/capture/test_frames.h"

namespace xfeat::capture {
namespace {

constexpr uint8_t U = 0x11, V = 0xEE;  // chroma values luma never has in these frames

TEST(PixelFormat, NamesRoundTripAndAliases) {
  for (PixelFormat f : {PixelFormat::kGrey, PixelFormat::kYuyv, PixelFormat::kUyvy, PixelFormat::kNv12}) {
    PixelFormat parsed;
    ASSERT_TRUE(parse_pixel_format(pixel_format_name(f), &parsed));
    EXPECT_EQ(parsed, f);
    PixelFormat from_fourcc;
    ASSERT_TRUE(fourcc_to_pixel_format(pixel_format_fourcc(f), &from_fourcc));
    EXPECT_EQ(from_fourcc, f);
  }
  PixelFormat f;
  EXPECT_TRUE(parse_pixel_format("gray", &f));
  EXPECT_EQ(f, PixelFormat::kGrey);
  EXPECT_TRUE(parse_pixel_format("yuyv", &f));
  EXPECT_EQ(f, PixelFormat::kYuyv);
  Status s = parse_pixel_format("MJPG", &f);
  ASSERT_FALSE(s);
  EXPECT_NE(std::string(s.message()).find("MJPG"), std::string::npos) << s.message();
  EXPECT_FALSE(fourcc_to_pixel_format(v4l2_fourcc('M', 'J', 'P', 'G'), &f));
  EXPECT_STREQ(fourcc_text(v4l2_fourcc('M', 'J', 'P', 'G')).text, "MJPG");
}

TEST(PixelFormat, PackedLayoutSizes) {
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kGrey, 7, 3, &l));
  EXPECT_EQ(l.stride_bytes, 7);
  EXPECT_EQ(l.frame_bytes, 21u);
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kYuyv, 640, 480, &l));
  EXPECT_EQ(l.stride_bytes, 1280);
  EXPECT_EQ(l.frame_bytes, 614400u);
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kNv12, 640, 480, &l));
  EXPECT_EQ(l.frame_bytes, 460800u);
  EXPECT_FALSE(packed_frame_layout(PixelFormat::kYuyv, 7, 4, &l));   // odd width: half a pixel pair
  EXPECT_FALSE(packed_frame_layout(PixelFormat::kNv12, 8, 5, &l));   // odd height: half a chroma row
  EXPECT_FALSE(packed_frame_layout(PixelFormat::kGrey, 0, 4, &l));
}

TEST(LumaExtract, YuyvTakesEvenBytes) {
  const std::vector<uint8_t> frame = {10, U, 20, V, 30, U, 40, V,  //
                                      50, U, 60, V, 70, U, 80, V};
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kYuyv, 4, 2, &l));
  uint8_t out[8];
  extract_luma(l, frame.data(), 0, 0, 4, 2, out, 4);
  EXPECT_EQ(std::vector<uint8_t>(out, out + 8), (std::vector<uint8_t>{10, 20, 30, 40, 50, 60, 70, 80}));
  // A window: columns 1..2 of row 1.
  extract_luma(l, frame.data(), 1, 1, 2, 1, out, 2);
  EXPECT_EQ(out[0], 60);
  EXPECT_EQ(out[1], 70);
}

TEST(LumaExtract, UyvyTakesOddBytes) {
  const std::vector<uint8_t> frame = {U, 10, V, 20, U, 30, V, 40,  //
                                      U, 50, V, 60, U, 70, V, 80};
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kUyvy, 4, 2, &l));
  uint8_t out[8];
  extract_luma(l, frame.data(), 0, 0, 4, 2, out, 4);
  EXPECT_EQ(std::vector<uint8_t>(out, out + 8), (std::vector<uint8_t>{10, 20, 30, 40, 50, 60, 70, 80}));
}

TEST(LumaExtract, Nv12IsTheYPlaneWithItsStride) {
  constexpr uint8_t P = 0xFF;  // row padding
  const std::vector<uint8_t> frame = {10, 20, 30, 40, P, P,  //
                                      50, 60, 70, 80, P, P,  //
                                      U,  V,  U,  V,  P, P};  // interleaved UV, half height
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kNv12, 4, 2, &l));
  l.stride_bytes = 6;
  ASSERT_TRUE(luma_is_plane(l.format));
  image::GrayView y = luma_plane_view(l, frame.data());
  EXPECT_EQ(y.width, 4);
  EXPECT_EQ(y.stride_bytes, 6);
  EXPECT_EQ(y.row(1)[3], 80);
  uint8_t out[8];
  extract_luma(l, frame.data(), 0, 0, 4, 2, out, 4);
  EXPECT_EQ(std::vector<uint8_t>(out, out + 8), (std::vector<uint8_t>{10, 20, 30, 40, 50, 60, 70, 80}));
}

TEST(FrameFit, CentreCropKeepsTheGraphAspect) {
  CropRect r = fit_region(640, 480, 480, 360, FitMode::kCentreCrop);  // same 4:3: everything
  EXPECT_EQ(r.x, 0);
  EXPECT_EQ(r.width, 640);
  EXPECT_EQ(r.height, 480);
  r = fit_region(1280, 720, 480, 360, FitMode::kCentreCrop);  // 16:9 -> 4:3: 960 wide, centred
  EXPECT_EQ(r.x, 160);
  EXPECT_EQ(r.y, 0);
  EXPECT_EQ(r.width, 960);
  EXPECT_EQ(r.height, 720);
  r = fit_region(480, 640, 480, 360, FitMode::kCentreCrop);  // portrait: 360 of 640 rows
  EXPECT_EQ(r.y, 140);
  EXPECT_EQ(r.height, 360);
  r = fit_region(1280, 720, 480, 360, FitMode::kResize);
  EXPECT_EQ(r.width, 1280);
  EXPECT_EQ(r.height, 720);
  FitMode m;
  EXPECT_TRUE(parse_fit_mode("crop", &m));
  EXPECT_EQ(m, FitMode::kCentreCrop);
  EXPECT_FALSE(parse_fit_mode("stretch", &m));
}

TEST(FrameConverter, YuyvHalvedIsTwoByTwoBoxAverage) {
  const std::vector<uint8_t> frame = {10, U, 20, V, 30, U, 40, V,  //
                                      50, U, 60, V, 70, U, 80, V};
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kYuyv, 4, 2, &l));
  FrameConverter c;
  ASSERT_TRUE(c.configure(l, 2, 1, FitMode::kResize));
  uint8_t out[2];
  ASSERT_TRUE(c.convert(frame.data(), frame.size(), out, 2));
  // OpenCV INTER_AREA 2x2: (sum + 2) >> 2. (10+20+50+60+2)>>2 = 35, (30+40+70+80+2)>>2 = 55.
  EXPECT_EQ(out[0], 35);
  EXPECT_EQ(out[1], 55);
  Status s = c.convert(frame.data(), 10, out, 2);
  ASSERT_FALSE(s);
  EXPECT_NE(std::string(s.message()).find("needs at least"), std::string::npos) << s.message();
}

TEST(FrameConverter, UyvySameSizeIsTheLumaPlane) {
  const std::vector<uint8_t> frame = {U, 10, V, 20, U, 30, V, 40,  //
                                      U, 50, V, 60, U, 70, V, 80};
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kUyvy, 4, 2, &l));
  FrameConverter c;
  ASSERT_TRUE(c.configure(l, 4, 2, FitMode::kResize));
  uint8_t out[2 * 5];  // destination stride 5 > width
  ASSERT_TRUE(c.convert(frame.data(), frame.size(), out, 5));
  EXPECT_EQ(out[0], 10);
  EXPECT_EQ(out[3], 40);
  EXPECT_EQ(out[5], 50);
  EXPECT_EQ(out[8], 80);
}

TEST(FrameConverter, GreyCentreCropThenBoxAverage) {
  // 8x4 grey, pixel = x + 10 y. To 2x2 with crop: the centre 4x4 (x 2..5), then 2x2 boxes.
  std::vector<uint8_t> frame(32);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) frame[y * 8 + x] = static_cast<uint8_t>(x + 10 * y);
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kGrey, 8, 4, &l));
  FrameConverter c;
  ASSERT_TRUE(c.configure(l, 2, 2, FitMode::kCentreCrop));
  EXPECT_EQ(c.region().x, 2);
  EXPECT_EQ(c.region().width, 4);
  uint8_t out[4];
  ASSERT_TRUE(c.convert(frame.data(), frame.size(), out, 2));
  // (2+3+12+13+2)>>2 = 8, (4+5+14+15+2)>>2 = 10, (22+23+32+33+2)>>2 = 28, (24+25+34+35+2)>>2 = 30
  EXPECT_EQ(out[0], 8);
  EXPECT_EQ(out[1], 10);
  EXPECT_EQ(out[2], 28);
  EXPECT_EQ(out[3], 30);
}

TEST(FrameConverter, Nv12CropWithPaddedRows) {
  // 6x2 NV12 (stride 8) cropped to the centre 2x2 at full size: columns 2..3.
  constexpr uint8_t P = 0xFF;
  const std::vector<uint8_t> frame = {0,  1,  2,  3,  4,  5,  P, P,  //
                                      10, 11, 12, 13, 14, 15, P, P,  //
                                      U,  V,  U,  V,  U,  V,  P, P};
  FrameLayout l;
  ASSERT_TRUE(packed_frame_layout(PixelFormat::kNv12, 6, 2, &l));
  l.stride_bytes = 8;
  FrameConverter c;
  ASSERT_TRUE(c.configure(l, 2, 2, FitMode::kCentreCrop));
  uint8_t out[4];
  ASSERT_TRUE(c.convert(frame.data(), frame.size(), out, 2));
  EXPECT_EQ(std::vector<uint8_t>(out, out + 4), (std::vector<uint8_t>{2, 3, 12, 13}));
}

TEST(FrameConverter, EveryFormatGivesTheSameGreyFrame) {
  // The same synthetic picture in all four formats converts to identical frames.
  const int w = 64, h = 48;
  std::vector<uint8_t> reference;
  for (PixelFormat f : {PixelFormat::kGrey, PixelFormat::kYuyv, PixelFormat::kUyvy, PixelFormat::kNv12}) {
    FrameLayout l;
    ASSERT_TRUE(packed_frame_layout(f, w, h, &l));
    std::vector<uint8_t> frame(l.frame_bytes);
    testing::write_frame(f, w, h, l.stride_bytes, 5, frame.data());
    FrameConverter c;
    ASSERT_TRUE(c.configure(l, 40, 30, FitMode::kResize));
    std::vector<uint8_t> out(40 * 30);
    ASSERT_TRUE(c.convert(frame.data(), frame.size(), out.data(), 40));
    if (reference.empty()) {
      reference = out;
    } else {
      EXPECT_EQ(out, reference) << pixel_format_name(f);
    }
  }
}

}  // namespace
}  // namespace xfeat::capture
