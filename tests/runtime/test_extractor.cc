// Extractor input checks: each bad call is refused with a message that says what is wrong.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "xfeat/extractor.h"
#include "xfeat_model.h"

namespace xfeat {
namespace {

TEST(Extractor, RejectsAFrameOfAnotherSize) {
  Extractor extractor(model::default_graph());
  std::vector<uint8_t> pixels(640 * 480, 128);
  Features f;
  const Status s = extractor.extract(image::GrayView{pixels.data(), 640, 480, 640}, f);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("frame is 640x480"), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find("takes 480x360"), std::string::npos) << s.message();
}

TEST(Extractor, RefusesAGraphForKernelsThisCpuCannotRun) {
  // A graph records the ISA of its kernels (codegen --isa); one for an ISA this CPU lacks must
  // fail with a message instead of dying on an illegal instruction.
  GraphDesc foreign = model::default_graph();
  foreign.isa = "no-such-isa";
  Extractor extractor(foreign);
  std::vector<uint8_t> pixels(static_cast<size_t>(extractor.frame_width()) * extractor.frame_height(), 128);
  Features f;
  const Status s = extractor.extract(pixels.data(), extractor.frame_width(), f);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("no-such-isa kernels, which this CPU cannot run"), std::string::npos)
      << s.message();
  EXPECT_NE(std::string(s.message()).find("-DXFEAT_ISA=generic"), std::string::npos) << s.message();
  Extractor own(model::default_graph());
  EXPECT_TRUE(own.extract(pixels.data(), own.frame_width(), f).is_ok()) << "this build's own graph runs here";
}

TEST(Extractor, RejectsTopKAboveCapacity) {
  ExtractorOptions options;
  options.top_k = kDefaultTopK + 1;
  Extractor extractor(model::default_graph(), options);
  std::vector<uint8_t> pixels(static_cast<size_t>(extractor.frame_width()) * extractor.frame_height(), 128);
  Features f;
  const Status s = extractor.extract(pixels.data(), extractor.frame_width(), f);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("capacity"), std::string::npos) << s.message();
}

TEST(Extractor, RejectsSmallFeatureStorage) {
  Extractor extractor(model::default_graph());
  std::vector<uint8_t> pixels(static_cast<size_t>(extractor.frame_width()) * extractor.frame_height(), 128);
  Features small(10);
  const Status s = extractor.extract(pixels.data(), extractor.frame_width(), small);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("Features capacity 10"), std::string::npos) << s.message();
}

TEST(Extractor, TopKLimitsTheCountAndScoresAreSorted) {
  ExtractorOptions options;
  options.top_k = 7;
  Extractor extractor(model::default_graph(), options);
  const int w = extractor.frame_width(), h = extractor.frame_height();
  std::vector<uint8_t> pixels(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) pixels[y * w + x] = ((x / 16 + y / 16) & 1) ? 200 : 40;
  Features f;
  ASSERT_TRUE(extractor.extract(pixels.data(), w, f).is_ok());
  EXPECT_LE(f.count, 7);
  for (int i = 1; i < f.count; ++i) EXPECT_GE(f.scores[i - 1], f.scores[i]);
}

}  // namespace
}  // namespace xfeat
