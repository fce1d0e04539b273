#include "tests/fuzz/seeds/untrusted_input_seeds.h"

#include <string>

#include "platform/io/png_encode.h"
#include "platform/stream/binary_format.h"
#include "platform/stream/jsonl_format.h"
#include "tests/image/exif_fixture.h"
#include "tests/image/hostile_images.h"
#include "tests/image/jpeg_fixture.h"
#include "tests/image/png_builder.h"

namespace xfeat::fuzz {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes text(const std::string& s) { return Bytes(s.begin(), s.end()); }

// A w x h ramp with `channels` samples a pixel.
Bytes ramp(int w, int h, int channels) {
  Bytes samples(static_cast<size_t>(w) * h * channels);
  for (size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<uint8_t>(i * 37 % 251);
  return samples;
}

Bytes png(int channels) {
  Bytes out;
  const Bytes samples = ramp(8, 6, channels);
  (void)io::encode_png(samples.data(), 8, 6, channels, "seed", &out);
  return out;
}

Bytes jpeg(int channels, bool progressive) {
  const Bytes samples = ramp(16, 16, channels);
  return testing::encode_jpeg(samples.data(), 16, 16, channels, 90, progressive);
}

// A real JPEG with an EXIF orientation-6 APP1 right after its SOI.
Bytes jpeg_with_exif() {
  const Bytes base = jpeg(1, false);
  const Bytes exif = testing::jpeg_header_with_orientation(6, true);
  Bytes out = {base[0], base[1]};
  out.insert(out.end(), exif.begin() + 8, exif.end() - 6);  // its APP1 segment
  out.insert(out.end(), base.begin() + 2, base.end());
  return out;
}

std::vector<Seed> pnm_seeds() {
  std::string p6 = "P6\n# seed\n2 2\n255\n";
  p6 += std::string("\x00\xFF\x00\xC8\x64\x32\x01\x02\x03\x04\x05\x06", 12);
  std::string p5_16 = "P5 2 1 65535\n";
  p5_16 += std::string("\x12\x34\xFF\x00", 4);
  return {{"p5.pgm", text("P5 3 2 255\nabcdef")},
          {"p5_16bit.pgm", text(p5_16)},
          {"p2.pgm", text("P2\n# c\n3 # c\n1\n100\n0 50 150\n")},
          {"p6.ppm", text(p6)},
          {"p3.ppm", text("P3 2 1 255\n0 255 0\n200 100 50\n")}};
}

TrackFrame seed_frame(bool homography, bool confidence) {
  TrackFrame frame(4);
  frame.frame = 7;
  frame.t_capture_us = 1311868169163498;
  frame.latency_ms = 12.5f;
  frame.count = 3;
  for (int i = 0; i < 3; ++i) {
    frame.points[i] = TrackedPoint{static_cast<decltype(TrackedPoint::track_id)>(100 + i), 10.5f * i, 20.25f, 9.5f * i, 19.0f,
                                   i + 1, i != 1, confidence ? 0.5f + 0.1f * i : 0.0f};
  }
  frame.has_confidence = confidence;
  frame.has_homography = homography;
  for (int k = 0; k < 9; ++k) frame.homography[k] = k % 4 == 0 ? 1.0 : 0.01 * k;
  return frame;
}

Bytes jsonl(const TrackFrame& frame, bool reference_mode) {
  std::string line(stream::jsonl_max_bytes(static_cast<size_t>(frame.capacity())), '\0');
  size_t length = 0;
  stream::JsonlOptions options;
  options.reference_mode = reference_mode;
  (void)stream::format_jsonl(frame, options, &line[0], line.size(), &length);
  return Bytes(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(length));
}

Bytes binary(const TrackFrame& frame) {
  Bytes out(64 << 10);
  size_t size = 0;
  (void)stream::encode_binary(frame, out.data(), out.size(), &size);
  out.resize(size);
  return out;
}

// The frame converter fuzzer's 8-byte header (format, width, height, fit, output size) + a frame.
Seed raw_frame(const char* name, uint8_t format, int w, int h, size_t frame_bytes) {
  const int wire_w = w + 2, wire_h = h + 2;  // the fuzzer subtracts 2
  Bytes bytes = {format, uint8_t(wire_w), uint8_t(wire_w >> 8), uint8_t(wire_h), uint8_t(wire_h >> 8),
                 0, 31, 23};
  const Bytes frame = ramp(static_cast<int>(frame_bytes), 1, 1);
  bytes.insert(bytes.end(), frame.begin(), frame.end());
  return {name, bytes};
}

}  // namespace

std::vector<Corpus> untrusted_input_corpora() {
  Corpus image{"image_file", {}};
  image.seeds = {{"grey.png", png(1)},
                 {"rgb.png", png(3)},
                 {"rgb16.png", testing::PngBuilder(1, 1, 16, 2).build({{0x12, 0x34, 0xFF, 0xFF, 0x01, 0x00}})},
                 {"srgb.png", testing::PngBuilder(2, 1, 8, 2).add_chunk("sRGB", {0}).build({{255, 0, 0, 90, 90, 90}})},
                 {"palette.png", testing::PngBuilder(2, 1, 8, 3).add_chunk("PLTE", {0, 0, 0, 255, 128, 0})
                                     .build({{0, 1}})},
                 {"grey_alpha.png", testing::PngBuilder(2, 1, 8, 4).build({{10, 0, 20, 255}})},
                 {"grey.jpg", jpeg(1, false)},
                 {"colour.jpg", jpeg(3, false)},
                 {"progressive.jpg", jpeg(3, true)},
                 {"exif.jpg", jpeg_with_exif()}};
  for (const Seed& s : pnm_seeds()) image.seeds.push_back(s);
  // Issue 14's reproducers: replayed under ASan+UBSan on every fuzzer run.
  image.seeds.push_back({"stb_huffman_counts_past_256.jpg", testing::jpeg_huffman_counts_past_256()});
  image.seeds.push_back({"stb_undefined_huffman_table.jpg", testing::jpeg_scan_with_undefined_huffman_table()});
  image.seeds.push_back({"stb_palette_index_beyond_palette.png", testing::png_palette_index_beyond_palette()});
  image.seeds.push_back({"claims_16384x16384.png", testing::png_claiming(16384, 16384, 0)});
  image.seeds.push_back({"claims_65000x65000.jpg", testing::jpeg_claiming(65000, 65000)});
  image.seeds.push_back({"claims_16384x16384.ppm", testing::ppm_claiming(16384, 16384)});

  Corpus pnm{"pnm_decode", pnm_seeds()};

  Corpus exif{"exif_orientation", {}};
  for (int o : {1, 6, 8}) {
    exif.seeds.push_back({"le_" + std::to_string(o) + ".jpg", testing::jpeg_header_with_orientation(o, true)});
    exif.seeds.push_back({"be_" + std::to_string(o) + ".jpg", testing::jpeg_header_with_orientation(o, false)});
  }

  Corpus lines{"jsonl_parser", {}};
  lines.seeds = {{"plain.jsonl", jsonl(seed_frame(false, false), false)},
                 {"reference.jsonl", jsonl(seed_frame(true, false), true)},
                 {"reference_none.jsonl", jsonl(seed_frame(false, false), true)},
                 {"confidence.jsonl", jsonl(seed_frame(true, true), true)}};

  Corpus frames{"binary_decoder", {}};
  Bytes two = binary(seed_frame(false, false));
  const Bytes second = binary(seed_frame(true, true));
  two.insert(two.end(), second.begin(), second.end());
  frames.seeds = {{"plain.bin", binary(seed_frame(false, false))},
                  {"reference_confidence.bin", second},
                  {"two_frames.bin", two}};

  Corpus raw{"frame_converter", {}};
  raw.seeds = {raw_frame("grey_40x30.raw", 0, 40, 30, 40 * 30),
               raw_frame("yuyv_40x30.raw", 1, 40, 30, 40 * 30 * 2),
               raw_frame("uyvy_padded_40x30.raw", 0x82, 40, 30, 50 * 30),
               raw_frame("nv12_40x30.raw", 3, 40, 30, 40 * 30 * 3 / 2)};

  Corpus uris{"source_uri", {}};
  for (const char* u : {"images:/data/tum", "raw:-:640x480:YUYV", "raw:/tmp/a:b.raw:320x240:nv12",
                        "v4l2:/dev/video0:640x480@30", "v4l2:/dev/v4l/by-id/usb-cam", "libcamera:1",
                        "tcp://127.0.0.1:9000", "tcp://[::1]:0", "file:///tmp/out.jsonl", "-", "GREY"})
    uris.seeds.push_back({"uri_" + std::to_string(uris.seeds.size()), text(u)});

  return {image, pnm, exif, lines, frames, raw, uris};
}

}  // namespace xfeat::fuzz
