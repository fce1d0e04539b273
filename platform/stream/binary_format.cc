#include "platform/stream/binary_format.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "platform/stream/crc32.h"
#include "platform/stream/little_endian.h"

namespace xfeat::stream {

uint32_t binary_confidence_bits(float confidence) {
  // Out-of-range values (and NaN, which fails both comparisons) are clamped: the field has no other.
  const float c = confidence > 0.0f ? std::min(confidence, 1.0f) : 0.0f;
  return static_cast<uint32_t>(std::lround(c * kBinaryConfidenceScale)) << kBinaryConfidenceShift;
}

float binary_confidence(uint32_t record_flags) {
  return static_cast<float>(record_flags >> kBinaryConfidenceShift) / kBinaryConfidenceScale;
}

Status encode_binary(const TrackFrame& frame, uint8_t* buf, size_t cap, size_t* size) {
  *size = 0;
  if (frame.count < 0 || frame.count > frame.capacity() ||
      static_cast<uint32_t>(frame.count) > kBinaryMaxRecords) {
    return Status::error("binary stream: frame %llu has an invalid count %d (capacity %d)",
                         static_cast<unsigned long long>(frame.frame), frame.count,
                         frame.capacity());
  }
  const size_t count = static_cast<size_t>(frame.count);
  const size_t total = binary_frame_bytes(count);
  if (cap < total) {
    return Status::error("binary stream: buffer of %zu bytes too small for frame %llu (%zu bytes)",
                         cap, static_cast<unsigned long long>(frame.frame), total);
  }

  std::memcpy(buf + kBinaryOffsetMagic, kBinaryMagic, sizeof kBinaryMagic);
  store_u16_le(buf + kBinaryOffsetVersion, kBinaryVersion);
  store_u16_le(buf + kBinaryOffsetFlags, static_cast<uint16_t>((frame.has_homography ? kBinaryFlagHomography : 0) |
                                                                (frame.has_confidence ? kBinaryFlagConfidence : 0)));
  store_u64_le(buf + kBinaryOffsetFrame, frame.frame);
  store_u64_le(buf + kBinaryOffsetCaptureUs, static_cast<uint64_t>(frame.t_capture_us));
  store_f32_le(buf + kBinaryOffsetLatencyMs, frame.latency_ms);
  store_u32_le(buf + kBinaryOffsetCount, static_cast<uint32_t>(count));
  for (int i = 0; i < 9; ++i) {
    // Zeros without a homography: the bytes stay deterministic, so equal frames have equal CRCs.
    store_f64_le(buf + kBinaryOffsetHomography + 8 * i,
                 frame.has_homography ? frame.homography[i] : 0.0);
  }

  uint8_t* record = buf + kBinaryHeaderBytes;
  for (size_t i = 0; i < count; ++i, record += kBinaryRecordBytes) {
    const TrackedPoint& p = frame.points[i];
    store_u64_le(record + kBinaryRecordOffsetId, p.track_id);
    store_f32_le(record + kBinaryRecordOffsetX, p.x);
    store_f32_le(record + kBinaryRecordOffsetX + 4, p.y);
    store_f32_le(record + kBinaryRecordOffsetX + 8, p.prev_x);
    store_f32_le(record + kBinaryRecordOffsetX + 12, p.prev_y);
    store_u32_le(record + kBinaryRecordOffsetAge, static_cast<uint32_t>(p.age));
    store_u32_le(record + kBinaryRecordOffsetFlags, (p.inlier ? kBinaryRecordFlagInlier : 0) |
                                  (frame.has_confidence ? binary_confidence_bits(p.confidence) : 0));
  }
  store_u32_le(record, crc32(buf, static_cast<size_t>(record - buf)));
  *size = total;
  return Status::ok();
}

}  // namespace xfeat::stream
