// stdout and file sinks: what is written is what the parsers read back; write errors and
// unwritable paths are Status errors naming the URI.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "platform/stream/binary_decoder.h"
#include "platform/stream/frame_encoder.h"
#include "platform/stream/jsonl_parser.h"
#include "xfeat/open_sink.h"
#include "tests/stream/random_frames.h"

namespace xfeat::stream {
namespace {

using testing::fill_random_frame;

constexpr int kCapacity = 300;
constexpr int kFrames = 40;

std::string temp_path(const char* name) {
  return ::testing::TempDir() + "xfeat_stream_" + name + "_" + std::to_string(getpid());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int track_count(uint32_t i) { return static_cast<int>((i * 37) % kCapacity); }

// Writes kFrames deterministic frames through `sink`; every write must succeed.
void write_frames(MatchSink* sink, StreamFormat format) {
  FrameEncoder encoder(format, kCapacity);
  TrackFrame f(kCapacity);
  for (uint32_t i = 0; i < kFrames; ++i) {
    fill_random_frame(i, track_count(i), i % 3 == 0, &f);
    ASSERT_TRUE(encoder.encode(f).is_ok());
    const Status s = sink->write(encoder.data(), encoder.size());
    ASSERT_TRUE(s.is_ok()) << s.message();
  }
}

void expect_jsonl_frames(const std::string& text) {
  TrackFrame f(kCapacity);
  size_t start = 0;
  uint32_t i = 0;
  for (; start < text.size(); ++i) {
    const size_t end = text.find('\n', start);
    ASSERT_NE(end, std::string::npos) << "last line is not terminated";
    const Status s = parse_jsonl(text.data() + start, end - start, &f);
    ASSERT_TRUE(s.is_ok()) << s.message();
    EXPECT_EQ(f.frame, i);
    EXPECT_EQ(f.count, track_count(i));
    EXPECT_EQ(f.has_homography, i % 3 == 0);
    start = end + 1;
  }
  EXPECT_EQ(i, static_cast<uint32_t>(kFrames));
}

void expect_binary_frames(const std::string& bytes) {
  TrackFrame f(kCapacity), expected(kCapacity);
  size_t offset = 0;
  uint32_t i = 0;
  for (; offset < bytes.size(); ++i) {
    size_t size = 0;
    const Status s = decode_binary(reinterpret_cast<const uint8_t*>(bytes.data()) + offset,
                                   bytes.size() - offset, &f, &size);
    ASSERT_TRUE(s.is_ok()) << s.message();
    fill_random_frame(i, track_count(i), i % 3 == 0, &expected);
    ASSERT_EQ(f.frame, i);
    ASSERT_EQ(f.count, expected.count);
    for (int k = 0; k < f.count; ++k) ASSERT_EQ(f.points[k].x, expected.points[k].x);
    offset += size;
  }
  EXPECT_EQ(i, static_cast<uint32_t>(kFrames));
}

TEST(FileSink, JsonlFileReadsBack) {
  const std::string path = temp_path("jsonl");
  std::unique_ptr<MatchSink> sink;
  const Status s = open_sink(path.c_str(), SinkOptions{}, &sink);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(std::string(sink->uri()), path);
  write_frames(sink.get(), StreamFormat::kJsonl);
  const SinkStats stats = sink->stats();
  EXPECT_EQ(stats.frames_written, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(stats.frames_sent, static_cast<uint64_t>(kFrames));
  EXPECT_EQ(stats.frames_dropped, 0u);
  ASSERT_EQ(stats.client_count, 1);
  EXPECT_EQ(stats.clients[0].frames_sent, static_cast<uint64_t>(kFrames));
  ASSERT_TRUE(sink->close().is_ok());
  EXPECT_TRUE(sink->close().is_ok()) << "close is idempotent";
  EXPECT_FALSE(sink->write(reinterpret_cast<const uint8_t*>("x"), 1).is_ok());
  expect_jsonl_frames(read_file(path));
  std::remove(path.c_str());
}

TEST(FileSink, BinaryFileReadsBackThroughFileUri) {
  const std::string path = temp_path("bin");
  const std::string uri = "file://" + path;
  std::unique_ptr<MatchSink> sink;
  ASSERT_TRUE(open_sink(uri.c_str(), SinkOptions{}, &sink).is_ok());
  write_frames(sink.get(), StreamFormat::kBinary);
  ASSERT_TRUE(sink->close().is_ok());
  expect_binary_frames(read_file(path));
  std::remove(path.c_str());
}

TEST(FileSink, StdoutCarriesTheFrames) {
  const std::string path = temp_path("stdout");
  // Point fd 1 at a file for the duration of the test, then put the real stdout back.
  std::fflush(stdout);
  const int saved = dup(STDOUT_FILENO);
  const int file = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(file, 0);
  ASSERT_GE(dup2(file, STDOUT_FILENO), 0);
  ::close(file);
  std::unique_ptr<MatchSink> sink;
  const Status opened = open_sink("-", SinkOptions{}, &sink);
  if (opened.is_ok()) write_frames(sink.get(), StreamFormat::kJsonl);
  if (sink) sink->close();
  dup2(saved, STDOUT_FILENO);
  ::close(saved);
  ASSERT_TRUE(opened.is_ok()) << opened.message();
  EXPECT_EQ(std::string(sink->uri()), "-");
  expect_jsonl_frames(read_file(path));
  std::remove(path.c_str());
}

TEST(FileSink, WriteErrorIsAStatusNamingTheUri) {
  std::unique_ptr<MatchSink> sink;
  ASSERT_TRUE(open_sink("/dev/full", SinkOptions{}, &sink).is_ok());
  const uint8_t bytes[64] = {};
  const Status s = sink->write(bytes, sizeof bytes);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("/dev/full"), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find("No space"), std::string::npos) << s.message();
  EXPECT_EQ(sink->stats().frames_dropped, 1u);
}

TEST(FileSink, UnwritablePathIsAnErrorNamingTheUri) {
  std::unique_ptr<MatchSink> sink;
  const char* uri = "/nonexistent-xfeat-dir/matches.jsonl";
  const Status s = open_sink(uri, SinkOptions{}, &sink);
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(sink, nullptr);
  EXPECT_NE(std::string(s.message()).find(uri), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find("No such file"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace xfeat::stream
