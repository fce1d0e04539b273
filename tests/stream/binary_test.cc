// Binary framing: byte layout as documented (with and without XFeat* confidences, 64-bit ids),
// bit-exact round trips (confidences within their 1/65535 quantisation), version-1 frames still
// read, and detection of corrupted, truncated and foreign frames.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/binary_format.h"
#include "platform/stream/crc32.h"
#include "tests/stream/random_frames.h"

namespace xfeat::stream {
namespace {

using testing::fill_random_frame;

std::vector<uint8_t> encode(const TrackFrame& f) {
  std::vector<uint8_t> buf(binary_frame_bytes(f.capacity()));
  size_t size = 0;
  const Status s = encode_binary(f, buf.data(), buf.size(), &size);
  EXPECT_TRUE(s.is_ok()) << s.message();
  buf.resize(size);
  return buf;
}

BinaryDecodeError decode_error(const std::vector<uint8_t>& bytes, size_t n, int capacity = 64) {
  TrackFrame out(capacity);
  size_t size = 0;
  BinaryDecodeError error = BinaryDecodeError::kNone;
  const Status s = decode_binary(bytes.data(), n, &out, &size, &error);
  EXPECT_EQ(s.is_ok(), error == BinaryDecodeError::kNone) << s.message();
  return error;
}

TEST(Binary, LayoutIsTheDocumentedOne) {
  TrackFrame f(2);
  f.frame = 0x0102030405060708ull;
  f.t_capture_us = -2;
  f.latency_ms = 1.5f;  // 0x3FC00000
  f.count = 1;
  f.points[0] = {0x11223344A1B2C3D4ull, 1.0f, 2.0f, -1.0f, 0.5f, 7, true};
  f.has_homography = true;
  f.homography[0] = 1.0;  // 0x3FF0000000000000
  const std::vector<uint8_t> b = encode(f);

  ASSERT_EQ(b.size(), 104u + 32u + 4u);
  EXPECT_EQ(std::memcmp(b.data(), "XFMS", 4), 0);
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 4, b.begin() + 8)),
            (std::vector<uint8_t>{2, 0, 1, 0}));  // version 2, flags: homography
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 8, b.begin() + 16)),
            (std::vector<uint8_t>{8, 7, 6, 5, 4, 3, 2, 1}));
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 16, b.begin() + 24)),
            (std::vector<uint8_t>{0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 24, b.begin() + 32)),
            (std::vector<uint8_t>{0x00, 0x00, 0xC0, 0x3F, 1, 0, 0, 0}));
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 32, b.begin() + 40)),
            (std::vector<uint8_t>{0, 0, 0, 0, 0, 0, 0xF0, 0x3F}));
  const uint8_t* r = b.data() + 104;
  EXPECT_EQ((std::vector<uint8_t>(r, r + 32)),
            (std::vector<uint8_t>{0xD4, 0xC3, 0xB2, 0xA1,  0x44, 0x33, 0x22, 0x11,
                                  0x00, 0x00, 0x80, 0x3F,  0x00, 0x00, 0x00, 0x40,
                                  0x00, 0x00, 0x80, 0xBF,  0x00, 0x00, 0x00, 0x3F,
                                  7, 0, 0, 0,  1, 0, 0, 0}));
  const uint32_t crc = crc32(b.data(), 136);
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 136, b.end())),
            (std::vector<uint8_t>{static_cast<uint8_t>(crc), static_cast<uint8_t>(crc >> 8),
                                  static_cast<uint8_t>(crc >> 16),
                                  static_cast<uint8_t>(crc >> 24)}));
}

// Header flag bit 1, and the confidence in record flag bits 16-31 next to the inlier bit.
TEST(Binary, ConfidenceSitsInTheRecordFlagsHighBits) {
  TrackFrame f(2);
  f.count = 2;
  f.points[0] = {1, 0, 0, 0, 0, 1, true, 1.0f};
  f.points[1] = {2, 0, 0, 0, 0, 1, false, 0.5f};
  f.has_confidence = true;
  const std::vector<uint8_t> b = encode(f);
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 6, b.begin() + 8)), (std::vector<uint8_t>{2, 0}));
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 104 + 28, b.begin() + 104 + 32)),
            (std::vector<uint8_t>{1, 0, 0xFF, 0xFF}));  // inlier, 65535
  EXPECT_EQ((std::vector<uint8_t>(b.begin() + 136 + 28, b.begin() + 136 + 32)),
            (std::vector<uint8_t>{0, 0, 0x00, 0x80}));  // round(0.5 * 65535) = 32768
  EXPECT_EQ(binary_confidence_bits(2.0f), binary_confidence_bits(1.0f)) << "clamped to [0, 1]";
  EXPECT_EQ(binary_confidence_bits(-1.0f), 0u);
}

TEST(Binary, RoundTripsRandomFramesBitExactly) {
  const int counts[] = {0, 1, 3, 250, 4096};
  uint32_t seed = 100;
  for (int count : counts) {
    for (int with_h = 0; with_h < 2; ++with_h) {
      const bool with_confidence = with_h != 0 && count % 2 == 1;  // XFeat* runs in reference mode
      SCOPED_TRACE(::testing::Message() << "count " << count << " homography " << with_h << " confidence "
                                        << with_confidence);
      TrackFrame sent(4096), back(4096);
      fill_random_frame(seed++, count, with_h != 0, &sent, with_confidence);
      const std::vector<uint8_t> bytes = encode(sent);
      ASSERT_EQ(bytes.size(), binary_frame_bytes(count));
      size_t size = 0;
      const Status s = decode_binary(bytes.data(), bytes.size(), &back, &size);
      ASSERT_TRUE(s.is_ok()) << s.message();
      EXPECT_EQ(size, bytes.size());
      EXPECT_EQ(back.frame, sent.frame);
      EXPECT_EQ(back.t_capture_us, sent.t_capture_us);
      EXPECT_EQ(back.latency_ms, sent.latency_ms);
      ASSERT_EQ(back.count, sent.count);
      for (int i = 0; i < count; ++i) {
        const TrackedPoint& p = sent.points[i];
        const TrackedPoint& q = back.points[i];
        ASSERT_TRUE(p.track_id == q.track_id && p.x == q.x && p.y == q.y && p.prev_x == q.prev_x &&
                    p.prev_y == q.prev_y && p.age == q.age && p.inlier == q.inlier)
            << "track " << i;
      }
      EXPECT_EQ(back.has_homography, sent.has_homography);
      for (int i = 0; i < 9; ++i) EXPECT_EQ(back.homography[i], sent.homography[i]);
      ASSERT_EQ(back.has_confidence, sent.has_confidence);
      for (int i = 0; i < count && with_confidence; ++i)
        ASSERT_NEAR(back.points[i].confidence, sent.points[i].confidence, 0.5 / 65535 + 1e-7) << "track " << i;
    }
  }
}

// Streams recorded before the 64-bit ids: docs/stream-format.md's version-1 example, byte for byte.
TEST(Binary, VersionOneFramesStillDecode) {
  std::vector<uint8_t> v1 = {'X', 'F', 'M', 'S', 1, 0, 0, 0, 12, 0, 0, 0, 0, 0, 0, 0,
                             0x48, 0x18, 0x44, 0x3b, 0xeb, 0xa2, 0x04, 0x00,
                             0x00, 0x00, 0x92, 0x41, 1, 0, 0, 0};
  v1.resize(104, 0);  // homography: zeros
  const std::vector<uint8_t> record = {7, 0, 0, 0,  0x00, 0x80, 0xca, 0x42,  0x00, 0x00, 0x5e, 0x42,
                                       0x00, 0xc0, 0xc9, 0x42,  0x00, 0x80, 0x5c, 0x42,  3, 0, 0, 0,
                                       1, 0, 0, 0,  0xb9, 0x60, 0x80, 0x1a};  // and the CRC
  v1.insert(v1.end(), record.begin(), record.end());
  TrackFrame out(4);
  size_t size = 0;
  const Status s = decode_binary(v1.data(), v1.size(), &out, &size);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(size, 136u);
  EXPECT_EQ(out.frame, 12u);
  EXPECT_EQ(out.t_capture_us, 1305031102175304);
  EXPECT_EQ(out.latency_ms, 18.25f);
  ASSERT_EQ(out.count, 1);
  const TrackedPoint& p = out.points[0];
  EXPECT_EQ(p.track_id, 7u);
  EXPECT_EQ(p.x, 101.25f);
  EXPECT_EQ(p.y, 55.5f);
  EXPECT_EQ(p.prev_x, 100.875f);
  EXPECT_EQ(p.prev_y, 55.125f);
  EXPECT_EQ(p.age, 3);
  EXPECT_TRUE(p.inlier);
  EXPECT_FALSE(out.has_homography);
  // Its length follows the version's 28-byte records: one byte less is truncated.
  EXPECT_EQ(decode_error(v1, v1.size() - 1), BinaryDecodeError::kTruncated);
}

TEST(Binary, ConcatenatedFramesDecodeOneAfterAnother) {
  std::vector<uint8_t> stream;
  TrackFrame f(32);
  for (uint32_t i = 0; i < 10; ++i) {
    fill_random_frame(i, static_cast<int>(i * 3), i % 2 == 0, &f);
    const std::vector<uint8_t> one = encode(f);
    stream.insert(stream.end(), one.begin(), one.end());
  }
  size_t offset = 0;
  for (uint32_t i = 0; i < 10; ++i) {
    size_t size = 0;
    ASSERT_TRUE(decode_binary(stream.data() + offset, stream.size() - offset, &f, &size).is_ok());
    EXPECT_EQ(f.frame, i);
    EXPECT_EQ(f.count, static_cast<int>(i * 3));
    offset += size;
  }
  EXPECT_EQ(offset, stream.size());
}

TEST(Binary, EveryFlippedBitIsDetected) {
  TrackFrame f(8);
  fill_random_frame(7, 5, true, &f);
  const std::vector<uint8_t> good = encode(f);
  for (size_t byte = 0; byte < good.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> bad = good;
      bad[byte] ^= static_cast<uint8_t>(1u << bit);
      const BinaryDecodeError error = decode_error(bad, bad.size());
      ASSERT_NE(error, BinaryDecodeError::kNone) << "byte " << byte << " bit " << bit;
      // Outside the fields checked before the CRC, the CRC is what catches it.
      const bool checked_before_crc = byte < 6 || (byte >= 28 && byte < 32);
      if (!checked_before_crc) {
        EXPECT_EQ(error, BinaryDecodeError::kBadCrc) << "byte " << byte << " bit " << bit;
      }
    }
  }
}

TEST(Binary, FieldsCheckedBeforeTheCrcGiveTheirOwnReason) {
  TrackFrame f(8);
  fill_random_frame(8, 5, false, &f);
  const std::vector<uint8_t> good = encode(f);
  std::vector<uint8_t> bad = good;
  bad[0] = 'Y';
  EXPECT_EQ(decode_error(bad, bad.size()), BinaryDecodeError::kBadMagic);
  bad = good;
  bad[4] = 3;
  EXPECT_EQ(decode_error(bad, bad.size()), BinaryDecodeError::kBadVersion);
  bad = good;
  bad[31] = 0x7F;  // count of ~2 billion
  EXPECT_EQ(decode_error(bad, bad.size()), BinaryDecodeError::kBadCount);
  bad = good;
  bad[28] = 4;  // count 5 -> 4: the frame now looks 32 bytes shorter; its CRC is wrong
  EXPECT_EQ(decode_error(bad, bad.size()), BinaryDecodeError::kBadCrc);
  bad[28] = 6;  // 5 -> 6: looks longer than the bytes available
  EXPECT_EQ(decode_error(bad, bad.size()), BinaryDecodeError::kTruncated);
  // Valid, but more records than the output can hold.
  EXPECT_EQ(decode_error(good, good.size(), /*capacity=*/4), BinaryDecodeError::kBadCount);
  // Text is not a frame, even a short piece of it.
  const std::vector<uint8_t> text = {'{', '"', 'f'};
  EXPECT_EQ(decode_error(text, text.size()), BinaryDecodeError::kBadMagic);
}

TEST(Binary, EveryTruncationIsReportedAsTruncated) {
  TrackFrame f(8);
  fill_random_frame(9, 6, true, &f);
  const std::vector<uint8_t> good = encode(f);
  for (size_t n = 0; n < good.size(); ++n) {
    EXPECT_EQ(decode_error(good, n), BinaryDecodeError::kTruncated) << n << " bytes";
  }
  EXPECT_EQ(decode_error(good, good.size()), BinaryDecodeError::kNone);
}

TEST(Binary, EncoderRefusesASmallBufferAndABadCount) {
  TrackFrame f(8);
  fill_random_frame(3, 8, false, &f);
  std::vector<uint8_t> buf(binary_frame_bytes(8) - 1);
  size_t size = 99;
  EXPECT_FALSE(encode_binary(f, buf.data(), buf.size(), &size).is_ok());
  EXPECT_EQ(size, 0u);
  f.count = 9;
  buf.resize(binary_frame_bytes(9));
  EXPECT_FALSE(encode_binary(f, buf.data(), buf.size(), &size).is_ok());
}

}  // namespace
}  // namespace xfeat::stream
