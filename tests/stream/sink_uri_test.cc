// URI forms and the errors for bad ones: each message names the URI the user typed.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "xfeat/open_sink.h"
#include "platform/stream/sink_uri.h"

namespace xfeat::stream {
namespace {

TEST(SinkUri, RecognisesEachForm) {
  SinkUri u;
  ASSERT_TRUE(parse_sink_uri("-", &u).is_ok());
  EXPECT_EQ(u.kind, SinkKind::kStdout);
  ASSERT_TRUE(parse_sink_uri("out/matches.jsonl", &u).is_ok());
  EXPECT_EQ(u.kind, SinkKind::kFile);
  EXPECT_EQ(u.path, "out/matches.jsonl");
  ASSERT_TRUE(parse_sink_uri("file:///tmp/a b.bin", &u).is_ok());
  EXPECT_EQ(u.kind, SinkKind::kFile);
  EXPECT_EQ(u.path, "/tmp/a b.bin");
  ASSERT_TRUE(parse_sink_uri("tcp://0.0.0.0:5555", &u).is_ok());
  EXPECT_EQ(u.kind, SinkKind::kTcp);
  EXPECT_EQ(u.host, "0.0.0.0");
  EXPECT_EQ(u.port, 5555);
  ASSERT_TRUE(parse_sink_uri("tcp://[::1]:0", &u).is_ok());
  EXPECT_EQ(u.host, "::1");
  EXPECT_EQ(u.port, 0);
}

TEST(SinkUri, BadUrisAreErrorsNamingTheUri) {
  const char* bad[] = {
      "",
      "udp://127.0.0.1:5000",     // unknown scheme
      "tpc://127.0.0.1:5000",     // typo
      "tcp://127.0.0.1",          // no port
      "tcp://127.0.0.1:",         // empty port
      "tcp://127.0.0.1:99999",    // out of range
      "tcp://127.0.0.1:12ab",     // not a number
      "tcp://127.0.0.1:-1",
      "tcp://:5000",              // no host
      "tcp://[::1:5000",          // unclosed bracket
      "file://",                  // no path
  };
  for (const char* uri : bad) {
    SinkUri u;
    const Status s = parse_sink_uri(uri, &u);
    EXPECT_FALSE(s.is_ok()) << uri;
    EXPECT_NE(std::string(s.message()).find(std::string("'") + uri + "'"), std::string::npos)
        << s.message();
    std::unique_ptr<MatchSink> sink;
    EXPECT_FALSE(open_sink(uri, SinkOptions{}, &sink).is_ok()) << uri;
    EXPECT_EQ(sink, nullptr);
  }
}

TEST(SinkUri, AddressesThatCannotBeBoundAreErrorsNamingTheUri) {
  // 192.0.2.1 is TEST-NET-1: never an address of this machine, so bind fails at once.
  std::unique_ptr<MatchSink> sink;
  Status s = open_sink("tcp://192.0.2.1:5000", SinkOptions{}, &sink);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("tcp://192.0.2.1:5000"), std::string::npos)
      << s.message();
  EXPECT_NE(std::string(s.message()).find("bind"), std::string::npos) << s.message();

  // A port already taken.
  std::unique_ptr<MatchSink> first;
  ASSERT_TRUE(open_sink("tcp://127.0.0.1:0", SinkOptions{}, &first).is_ok());
  const std::string taken = first->uri();
  EXPECT_EQ(taken.find("tcp://127.0.0.1:"), 0u);
  EXPECT_NE(taken, "tcp://127.0.0.1:0") << "the bound port is reported";
  s = open_sink(taken.c_str(), SinkOptions{}, &sink);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find(taken), std::string::npos) << s.message();
  EXPECT_NE(std::string(s.message()).find("in use"), std::string::npos) << s.message();

  // Options that cannot work are refused up front.
  SinkOptions options;
  options.max_clients = 0;
  EXPECT_FALSE(open_sink("tcp://127.0.0.1:0", options, &sink).is_ok());
}

}  // namespace
}  // namespace xfeat::stream
