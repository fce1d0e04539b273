#include "platform/stream/binary_decoder.h"

#include <cstring>

#include "platform/stream/binary_format.h"
#include "platform/stream/crc32.h"
#include "platform/stream/little_endian.h"

namespace xfeat::stream {

const char* binary_decode_error_name(BinaryDecodeError error) {
  switch (error) {
    case BinaryDecodeError::kNone: return "none";
    case BinaryDecodeError::kTruncated: return "truncated";
    case BinaryDecodeError::kBadMagic: return "bad magic";
    case BinaryDecodeError::kBadVersion: return "bad version";
    case BinaryDecodeError::kBadCount: return "bad count";
    case BinaryDecodeError::kBadCrc: return "bad CRC";
  }
  return "unknown";
}

namespace {

Status fail(BinaryDecodeError why, BinaryDecodeError* error, Status status) {
  if (error != nullptr) *error = why;
  return status;
}

}  // namespace

Status decode_binary(const uint8_t* data, size_t n, TrackFrame* out, size_t* frame_size,
                     BinaryDecodeError* error) {
  *frame_size = 0;
  if (error != nullptr) *error = BinaryDecodeError::kNone;

  // A partial magic is checked too, so garbage is reported as such instead of "wait for more".
  const size_t magic_bytes = n < sizeof kBinaryMagic ? n : sizeof kBinaryMagic;
  if (std::memcmp(data, kBinaryMagic, magic_bytes) != 0) {
    return fail(BinaryDecodeError::kBadMagic, error,
                Status::error("binary stream: bad magic (expected \"XFMS\")"));
  }
  if (n < kBinaryHeaderBytes) {
    return fail(BinaryDecodeError::kTruncated, error,
                Status::error("binary stream: truncated header (%zu of %zu bytes)", n,
                              kBinaryHeaderBytes));
  }
  const uint16_t version = load_u16_le(data + kBinaryOffsetVersion);
  if (version != kBinaryVersion && version != kBinaryVersion1) {
    return fail(BinaryDecodeError::kBadVersion, error,
                Status::error("binary stream: unsupported version %u (this reader knows %u and %u)",
                              version, kBinaryVersion1, kBinaryVersion));
  }
  // Version 1 records are version 2's with a 4-byte id: the fields after it move by 4.
  const size_t id_bytes = version == kBinaryVersion1 ? kBinaryRecordIdBytesV1 : kBinaryRecordIdBytes;
  const size_t shift = kBinaryRecordIdBytes - id_bytes;
  const size_t record_bytes = kBinaryRecordBytes - shift;
  const uint64_t frame_index = load_u64_le(data + kBinaryOffsetFrame);
  const uint32_t count = load_u32_le(data + kBinaryOffsetCount);
  if (count > kBinaryMaxRecords) {
    return fail(BinaryDecodeError::kBadCount, error,
                Status::error("binary stream: frame %llu claims %u records (limit %u)",
                              static_cast<unsigned long long>(frame_index), count,
                              kBinaryMaxRecords));
  }
  const size_t total = binary_frame_bytes(count, record_bytes);
  if (n < total) {
    return fail(BinaryDecodeError::kTruncated, error,
                Status::error("binary stream: frame %llu truncated (%zu of %zu bytes)",
                              static_cast<unsigned long long>(frame_index), n, total));
  }
  const size_t covered = total - kBinaryCrcBytes;
  const uint32_t stored_crc = load_u32_le(data + covered);
  const uint32_t actual_crc = crc32(data, covered);
  if (stored_crc != actual_crc) {
    return fail(BinaryDecodeError::kBadCrc, error,
                Status::error("binary stream: frame %llu is corrupted (CRC 0x%08X, stored "
                              "0x%08X)", static_cast<unsigned long long>(frame_index), actual_crc,
                              stored_crc));
  }
  if (count > static_cast<uint32_t>(out->capacity())) {
    return fail(BinaryDecodeError::kBadCount, error,
                Status::error("binary stream: frame %llu has %u records, output holds %d",
                              static_cast<unsigned long long>(frame_index), count,
                              out->capacity()));
  }

  const uint16_t flags = load_u16_le(data + kBinaryOffsetFlags);
  out->frame = frame_index;
  out->t_capture_us = static_cast<int64_t>(load_u64_le(data + kBinaryOffsetCaptureUs));
  out->latency_ms = load_f32_le(data + kBinaryOffsetLatencyMs);
  out->count = static_cast<int>(count);
  out->has_homography = (flags & kBinaryFlagHomography) != 0;
  out->has_confidence = (flags & kBinaryFlagConfidence) != 0;
  for (int i = 0; i < 9; ++i) {
    out->homography[i] =
        out->has_homography ? load_f64_le(data + kBinaryOffsetHomography + 8 * i) : 0.0;
  }
  const uint8_t* record = data + kBinaryHeaderBytes;
  for (uint32_t i = 0; i < count; ++i, record += record_bytes) {
    TrackedPoint& p = out->points[i];
    p.track_id = id_bytes == kBinaryRecordIdBytes ? load_u64_le(record + kBinaryRecordOffsetId)
                                                  : load_u32_le(record + kBinaryRecordOffsetId);
    const uint8_t* fields = record - shift;  // x onwards, at version 2's offsets
    p.x = load_f32_le(fields + kBinaryRecordOffsetX);
    p.y = load_f32_le(fields + kBinaryRecordOffsetX + 4);
    p.prev_x = load_f32_le(fields + kBinaryRecordOffsetX + 8);
    p.prev_y = load_f32_le(fields + kBinaryRecordOffsetX + 12);
    p.age = static_cast<int32_t>(load_u32_le(fields + kBinaryRecordOffsetAge));
    const uint32_t record_flags = load_u32_le(fields + kBinaryRecordOffsetFlags);
    p.inlier = (record_flags & kBinaryRecordFlagInlier) != 0;
    p.confidence = out->has_confidence ? binary_confidence(record_flags) : 0.0f;
  }
  *frame_size = total;
  return Status::ok();
}

}  // namespace xfeat::stream
