// What the view's streams carry: JPEG frames (decoded back), MJPEG parts, SSE events, responses.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <jpeglib.h>

#include "platform/view/http_response.h"
#include "platform/view/jpeg_encoder.h"
#include "platform/view/mjpeg_stream.h"
#include "platform/view/sse_stream.h"
#include "platform/view/view_server.h"

namespace xfeat::view {
namespace {

std::vector<uint8_t> decode_grey(const uint8_t* data, size_t size, int* width, int* height) {
  jpeg_decompress_struct d;
  jpeg_error_mgr err;
  d.err = jpeg_std_error(&err);
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, data, static_cast<unsigned long>(size));
  jpeg_read_header(&d, TRUE);
  jpeg_start_decompress(&d);
  *width = static_cast<int>(d.output_width);
  *height = static_cast<int>(d.output_height);
  std::vector<uint8_t> out(static_cast<size_t>(*width) * *height * d.output_components);
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = out.data() + static_cast<size_t>(d.output_scanline) * *width * d.output_components;
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  jpeg_destroy_decompress(&d);
  return out;
}

TEST(JpegEncoder, EncodesAGreyFrameThatDecodesBack) {
  constexpr int w = 100, h = 60, stride = 128;  // a strided view, as cameras give
  std::vector<uint8_t> pixels(stride * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) pixels[y * stride + x] = static_cast<uint8_t>(2 * x + y);
  JpegEncoder encoder(480, 360, 90);
  ASSERT_TRUE(encoder.encode(image::GrayView{pixels.data(), w, h, stride}).is_ok());
  ASSERT_GT(encoder.size(), 100u);
  int dw = 0, dh = 0;
  const std::vector<uint8_t> back = decode_grey(encoder.data(), encoder.size(), &dw, &dh);
  ASSERT_EQ(dw, w);
  ASSERT_EQ(dh, h);
  int worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) worst = std::max(worst, std::abs(back[y * w + x] - pixels[y * stride + x]));
  EXPECT_LE(worst, 8) << "quality 90 on a smooth gradient";
  EXPECT_FALSE(encoder.encode(image::GrayView{pixels.data(), 481, 1, 481}).is_ok());
}

TEST(JpegEncoder, NoiseAtFullQualityFitsTheBuffer) {
  constexpr int w = 480, h = 360;
  std::vector<uint8_t> pixels(w * h);
  uint32_t s = 1;
  for (auto& p : pixels) p = static_cast<uint8_t>((s = s * 1664525u + 1013904223u) >> 24);
  JpegEncoder encoder(w, h, 100);
  ASSERT_TRUE(encoder.encode(image::GrayView{pixels.data(), w, h, w}).is_ok());
  EXPECT_LE(encoder.size(), encoder.capacity());
}

TEST(MjpegStream, APartIsBoundaryHeadersJpegCrlf) {
  const uint8_t jpeg[] = {0xff, 0xd8, 0xff, 0xd9};
  uint8_t out[256];
  const size_t n = format_mjpeg_part(jpeg, sizeof jpeg, out, sizeof out);
  const std::string part(reinterpret_cast<char*>(out), n);
  EXPECT_EQ(part.substr(0, part.size() - 6),
            "--xfeatframe\r\nContent-Type: image/jpeg\r\nContent-Length: 4\r\n\r\n");
  EXPECT_EQ(part.substr(part.size() - 2), "\r\n");
  EXPECT_EQ(format_mjpeg_part(jpeg, sizeof jpeg, out, 20), 0u);
}

TEST(SseStream, EventsAreNamedSingleLines) {
  uint8_t out[128];
  size_t size = 0;
  ASSERT_TRUE(append_sse_event("tracks", "{\"frame\":1}\n", 12, out, sizeof out, &size));
  ASSERT_TRUE(append_sse_event("stats", "{}", 2, out, sizeof out, &size));
  EXPECT_EQ(std::string(reinterpret_cast<char*>(out), size),
            "event: tracks\ndata: {\"frame\":1}\n\nevent: stats\ndata: {}\n\n");
  EXPECT_FALSE(append_sse_event("x", "a\nb", 3, out, sizeof out, &size));
  EXPECT_FALSE(append_sse_event("x", "abc", 3, out, size + 5, &size));
}

TEST(HttpResponse, ErrorsHaveATextBodyAndClose) {
  char buf[512];
  const size_t n = format_response(404, nullptr, 0, buf, sizeof buf);
  const std::string r(buf, n);
  EXPECT_EQ(r.substr(0, r.find("\r\n")), "HTTP/1.1 404 Not Found");
  EXPECT_NE(r.find("Connection: close\r\n"), std::string::npos);
  EXPECT_EQ(r.substr(r.size() - 14), "404 Not Found\n");
}

TEST(ViewAddress, HostPortWithLocalhostByDefault) {
  ViewOptions o;
  ASSERT_TRUE(parse_view_address("0.0.0.0:8081", &o).is_ok());
  EXPECT_EQ(o.host, "0.0.0.0");
  EXPECT_EQ(o.port, 8081);
  ASSERT_TRUE(parse_view_address("9000", &o).is_ok());
  EXPECT_EQ(o.host, "127.0.0.1");
  ASSERT_TRUE(parse_view_address("[::1]:80", &o).is_ok());
  EXPECT_EQ(o.host, "::1");
  EXPECT_FALSE(parse_view_address("host:", &o).is_ok());
  EXPECT_FALSE(parse_view_address("host:99999", &o).is_ok());
  EXPECT_FALSE(parse_view_address("[::1:80", &o).is_ok());
}

}  // namespace
}  // namespace xfeat::view
