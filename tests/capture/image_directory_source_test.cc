// images:DIR on the shared TUM sequence and on directories that are missing, empty or broken.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "platform/capture/image_directory_source.h"
#include "xfeat/open_frame_source.h"
#include "platform/io/image_file.h"
#include "runtime/image/resize_area.h"
#include "tests/capture/temp_dir.h"
#include "tests/support/shared_data.h"

namespace xfeat::capture {
namespace {

bool contains(const Status& s, const std::string& text) {
  return std::string(s.message()).find(text) != std::string::npos;
}

TEST(ImageDirectorySource, TumSequenceIsTwentyFramesAtGraphSize) {
  XFEAT_REQUIRE_SHARED(dir, "data/tum_fr2_desk");
  std::unique_ptr<FrameSource> source;
  ASSERT_TRUE(open_frame_source("images:" + dir, 480, 360, &source));
  Status s = source->start();
  ASSERT_TRUE(s) << s.message();
  EXPECT_NE(std::string(source->describe()).find("(20 files)"), std::string::npos) << source->describe();

  // Frame 0 must be exactly what `xfeat extract` makes of the same file.
  image::GrayImage first;
  ASSERT_TRUE(io::read_gray_image(dir + "/1311868169.163498.png", &first));
  ASSERT_EQ(first.width, 640);
  std::vector<uint8_t> want(480 * 360);
  ASSERT_TRUE(image::resize_area_u8(image::view_of(first), want.data(), 480, 360, 480));

  CapturedFrame frame;
  int64_t previous_t = 0;
  for (int i = 0; i < 20; ++i) {
    s = source->next(&frame, 0);
    ASSERT_TRUE(s) << s.message();
    ASSERT_FALSE(frame.end_of_stream) << i;
    EXPECT_EQ(frame.image.width, 480);
    EXPECT_EQ(frame.image.height, 360);
    EXPECT_EQ(frame.sequence, static_cast<uint64_t>(i));
    EXPECT_GT(frame.t_capture_us, previous_t);
    previous_t = frame.t_capture_us;
    if (i == 0) {
      EXPECT_EQ(frame.t_capture_us, 1311868169163498LL);  // from the file name
      EXPECT_EQ(frame.source.source_width, 640);
      EXPECT_EQ(frame.source.source_height, 480);
      EXPECT_FLOAT_EQ(frame.source.to_source_x, 640.0f / 480.0f);
      EXPECT_FLOAT_EQ(frame.source.to_source_y, 480.0f / 360.0f);
      for (int y = 0; y < 360; ++y) {
        ASSERT_EQ(0, std::memcmp(frame.image.row(y), &want[static_cast<size_t>(y) * 480], 480)) << "row " << y;
      }
    }
  }
  EXPECT_EQ(frame.t_capture_us, 1311868171063438LL);  // the last name
  ASSERT_TRUE(source->next(&frame, 0));
  EXPECT_TRUE(frame.end_of_stream);
  ASSERT_TRUE(source->next(&frame, 0));  // end stays end
  EXPECT_TRUE(frame.end_of_stream);
}

TEST(ImageDirectorySource, MissingDirectoryIsNamed) {
  ImageDirectorySource source("/nonexistent/frames", 480, 360, FitMode::kResize);
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "images:/nonexistent/frames: cannot open directory /nonexistent/frames")) << s.message();
  EXPECT_TRUE(contains(s, "No such file or directory")) << s.message();
}

TEST(ImageDirectorySource, DirectoryWithoutImagesIsNamed) {
  testing::TempDir tmp;
  ASSERT_FALSE(tmp.path().empty());
  ASSERT_TRUE(tmp.write("notes.txt", "hello", 5));
  ImageDirectorySource source(tmp.path(), 480, 360, FitMode::kResize);
  Status s = source.start();
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "no image files")) << s.message();
  EXPECT_TRUE(contains(s, tmp.path())) << s.message();
}

TEST(ImageDirectorySource, UnreadableImageNamesTheFile) {
  testing::TempDir tmp;
  const char pgm[] = "P5\n2 2\n255\n\x01\x02\x03\x04";
  ASSERT_TRUE(tmp.write("a.pgm", pgm, sizeof pgm - 1));
  ASSERT_TRUE(tmp.write("b.png", "not a png at all", 16));
  ImageDirectorySource source(tmp.path(), 2, 2, FitMode::kResize);
  ASSERT_TRUE(source.start());
  CapturedFrame frame;
  ASSERT_TRUE(source.next(&frame, 0));
  EXPECT_EQ(frame.image.row(1)[1], 4);
  Status s = source.next(&frame, 0);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s, "frame 1")) << s.message();
  EXPECT_TRUE(contains(s, tmp.file("b.png"))) << s.message();
}

TEST(ImageDirectorySource, SortedNamesMixedSizesAndReadTimes) {
  testing::TempDir tmp;
  const char big[] = "P5\n4 2\n255\n\x0a\x14\x1e\x28\x32\x3c\x46\x50";  // 10 20 30 40 / 50 60 70 80
  const char small[] = "P5\n2 1\n255\n\x07\x09";
  ASSERT_TRUE(tmp.write("frame_b.PGM", small, sizeof small - 1));
  ASSERT_TRUE(tmp.write("frame_a.pgm", big, sizeof big - 1));
  ImageDirectorySource source(tmp.path(), 2, 1, FitMode::kResize);
  ASSERT_TRUE(source.start());
  ASSERT_EQ(source.files().size(), 2u);
  EXPECT_EQ(source.files()[0], tmp.file("frame_a.pgm"));
  CapturedFrame frame;
  ASSERT_TRUE(source.next(&frame, 0));
  EXPECT_EQ(frame.image.row(0)[0], 35);  // (10+20+50+60+2)>>2
  EXPECT_EQ(frame.image.row(0)[1], 55);
  const int64_t t0 = frame.t_capture_us;
  ASSERT_TRUE(source.next(&frame, 0));  // a different size: copied as is
  EXPECT_EQ(frame.image.row(0)[0], 7);
  EXPECT_EQ(frame.image.row(0)[1], 9);
  EXPECT_GE(frame.t_capture_us, t0);  // names are not times: monotonic read time
}

TEST(ImageFileNameTimestamp, TumNamesOnly) {
  int64_t t = 0;
  ASSERT_TRUE(timestamp_from_file_name("1311868169.163498.png", &t));
  EXPECT_EQ(t, 1311868169163498LL);
  ASSERT_TRUE(timestamp_from_file_name("12.5.pgm", &t));
  EXPECT_EQ(t, 12500000);
  ASSERT_TRUE(timestamp_from_file_name("3.1234567.jpg", &t));  // sub-microsecond digits dropped
  EXPECT_EQ(t, 3123456);
  EXPECT_FALSE(timestamp_from_file_name("000123.png", &t));  // a frame index, not a time
  EXPECT_FALSE(timestamp_from_file_name("frame_0001.png", &t));
  EXPECT_FALSE(timestamp_from_file_name(".5.png", &t));
  EXPECT_FALSE(timestamp_from_file_name("12.x5.png", &t));
}

}  // namespace
}  // namespace xfeat::capture
