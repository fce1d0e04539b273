// The goldens' 480x360 inputs are cv2.imread(source, IMREAD_GRAYSCALE) then cv2.resize(...,
// INTER_AREA) (see golden/manifest.json). Reading the source here and resizing with AreaResizer
// must give the same frame exactly, for every format: PNG through libpng with OpenCV's
// transformations, JPEG through libjpeg-turbo as OpenCV decodes it, PPM with OpenCV's rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

#include "platform/io/image_file.h"
#include "runtime/image/resize_area.h"
#include "tests/support/shared_data.h"

namespace xfeat {
namespace {

struct GoldenInput {
  const char* name;
  const char* source;  // relative to the shared root
};

const GoldenInput kGoldenInputs[] = {
    {"graffiti_1", "data/hpatches/v_graffiti/1.ppm"},
    {"graffiti_2", "data/hpatches/v_graffiti/2.ppm"},
    {"tum_00", "data/tum_fr2_desk/1311868169.163498.png"},
    {"tum_05", "data/tum_fr2_desk/1311868169.663240.png"},
    {"scannet_a", "data/scannet/scene0711_00_frame-001680.jpg"},
    {"scannet_b", "data/scannet/scene0711_00_frame-001995.jpg"},
};

void PrintTo(const GoldenInput& g, std::ostream* os) { *os << g.name; }

class GoldenInputTest : public ::testing::TestWithParam<GoldenInput> {};

TEST_P(GoldenInputTest, ReaderPlusAreaResizeReproducesGoldenFrame) {
  const GoldenInput& g = GetParam();
  XFEAT_REQUIRE_SHARED(source_path, g.source);
  XFEAT_REQUIRE_SHARED(golden_path, std::string("golden/") + g.name + ".pgm");

  image::GrayImage golden, source;
  Status s = io::read_gray_image(golden_path, &golden);
  ASSERT_TRUE(s.is_ok()) << s.message();
  ASSERT_EQ(golden.width, 480);
  ASSERT_EQ(golden.height, 360);
  s = io::read_gray_image(source_path, &source);
  ASSERT_TRUE(s.is_ok()) << s.message();

  image::AreaResizer resizer(source.width, source.height, golden.width, golden.height);
  std::vector<uint8_t> frame(golden.pixels.size());
  s = resizer.resize(image::view_of(source), frame.data(), golden.width);
  ASSERT_TRUE(s.is_ok()) << s.message();

  int max_diff = 0;
  long differing = 0;
  for (size_t i = 0; i < frame.size(); ++i) {
    const int d = std::abs(frame[i] - golden.pixels[i]);
    max_diff = std::max(max_diff, d);
    differing += d != 0;
  }
  std::cout << g.name << " (" << source.width << "x" << source.height
            << " -> 480x360): max abs diff " << max_diff << ", differing pixels " << differing
            << " of " << frame.size() << "\n";
  RecordProperty("max_abs_diff", max_diff);
  RecordProperty("differing_pixels", static_cast<int>(differing));
  EXPECT_EQ(max_diff, 0);
  EXPECT_EQ(differing, 0);
}

std::string golden_name(const ::testing::TestParamInfo<GoldenInput>& p) { return p.param.name; }

INSTANTIATE_TEST_SUITE_P(Manifest, GoldenInputTest, ::testing::ValuesIn(kGoldenInputs),
                         golden_name);

}  // namespace
}  // namespace xfeat
