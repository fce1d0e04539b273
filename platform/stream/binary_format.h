// The compact binary match stream (docs/stream-format.md, "Binary framing"): one self-contained,
// CRC-checked frame per TrackFrame, little-endian, fixed-size header and records.
#pragma once

#include <cstddef>
#include <cstdint>

#include "xfeat/status.h"
#include "xfeat/track_frame.h"

namespace xfeat::stream {

// "XFMS" = XFeat Match Stream; a reader resynchronises on it.
constexpr uint8_t kBinaryMagic[4] = {'X', 'F', 'M', 'S'};
constexpr uint16_t kBinaryVersion = 1;
constexpr uint16_t kBinaryFlagHomography = 1u << 0;  // header flags
constexpr uint16_t kBinaryFlagConfidence = 1u << 1;  // records carry a confidence (XFeat* tracking)
constexpr uint32_t kBinaryRecordFlagInlier = 1u << 0;  // record flags
// With kBinaryFlagConfidence, record flag bits 16-31 hold round(confidence * 65535), confidence in
// [0, 1]: within 7.7e-6 of the float. Version-1 readers ignore these bits, so they still read the
// stream; they are 0 without the header flag.
constexpr int kBinaryConfidenceShift = 16;
constexpr float kBinaryConfidenceScale = 65535.0f;

// The record flag bits of a confidence, and back.
uint32_t binary_confidence_bits(float confidence);
float binary_confidence(uint32_t record_flags);

// Byte offsets inside a frame; the document's table is the same list.
constexpr size_t kBinaryOffsetMagic = 0;         // 4 bytes
constexpr size_t kBinaryOffsetVersion = 4;       // u16
constexpr size_t kBinaryOffsetFlags = 6;         // u16
constexpr size_t kBinaryOffsetFrame = 8;         // u64
constexpr size_t kBinaryOffsetCaptureUs = 16;    // i64
constexpr size_t kBinaryOffsetLatencyMs = 24;    // f32
constexpr size_t kBinaryOffsetCount = 28;        // u32
constexpr size_t kBinaryOffsetHomography = 32;   // 9 x f64, row-major
constexpr size_t kBinaryHeaderBytes = 104;
constexpr size_t kBinaryRecordBytes = 28;        // u32 id, 4 x f32, i32 age, u32 flags
constexpr size_t kBinaryCrcBytes = 4;            // trailing CRC-32 of everything before it

// Refuses counts above this, so a corrupted count cannot make a reader wait for gigabytes.
constexpr uint32_t kBinaryMaxRecords = 1u << 20;

constexpr size_t binary_frame_bytes(size_t count) {
  return kBinaryHeaderBytes + count * kBinaryRecordBytes + kBinaryCrcBytes;
}

// Writes `frame` into buf[0, cap); *size receives the frame's length. Fails, writing nothing
// useful, when cap < binary_frame_bytes(frame.count) or count is out of range.
Status encode_binary(const TrackFrame& frame, uint8_t* buf, size_t cap, size_t* size);

}  // namespace xfeat::stream
