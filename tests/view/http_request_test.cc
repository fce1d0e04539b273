// The live view's request parser and routes: what they accept, and the status for everything else.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "platform/view/http_request.h"
#include "platform/view/view_routes.h"

namespace xfeat::view {
namespace {

HttpRequest parse(const std::string& s) { return parse_http_request(s.data(), s.size()); }

TEST(HttpRequest, ParsesAGetWithHeaders) {
  const std::string text = "GET /stream.mjpg?t=5 HTTP/1.1\r\nHost: board:8080\r\nAccept: */*\r\n\r\n";
  const HttpRequest r = parse(text);
  ASSERT_EQ(r.state, ParseState::kComplete);
  EXPECT_EQ(std::string(r.method, r.method_size), "GET");
  EXPECT_EQ(std::string(r.path, r.path_size), "/stream.mjpg");  // the query is not part of the path
  EXPECT_EQ(r.header_count, 2);
  EXPECT_EQ(r.length, text.size());
}

TEST(HttpRequest, TakesBareLineFeedsAndHttp10) {
  const std::string text = "HEAD / HTTP/1.0\nHost: x\n\n";
  const HttpRequest r = parse(text);
  ASSERT_EQ(r.state, ParseState::kComplete);
  EXPECT_EQ(std::string(r.path, r.path_size), "/");
}

TEST(HttpRequest, EveryPrefixOfAValidRequestIsIncomplete) {
  const std::string text = "GET /tracks HTTP/1.1\r\nHost: a\r\nUser-Agent: test\r\n\r\n";
  for (size_t n = 0; n < text.size(); ++n)
    EXPECT_EQ(parse(text.substr(0, n)).state, ParseState::kIncomplete) << "prefix of " << n << " bytes";
  EXPECT_EQ(parse(text).state, ParseState::kComplete);
}

TEST(HttpRequest, RefusesNonHttpBytesBeforeALineEnd) {
  EXPECT_EQ(parse(std::string("\x16\x03\x01\x02\x00", 5)).status, 400);  // a TLS ClientHello
  EXPECT_EQ(parse("SSH-2.0-OpenSSH_9.2").status, 400);
  EXPECT_EQ(parse("GET http://x/ HTTP/1.1").status, 400);  // absolute form: no proxying
  EXPECT_EQ(parse("GET / FTP/1.1").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1 extra\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET / HTTP/2.0\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET /a\x01 HTTP/1.1\r\n\r\n").status, 400);
  EXPECT_EQ(parse(std::string(kMaxMethodBytes + 1, 'A')).status, 400);
  EXPECT_EQ(parse("\r\n\r\n").status, 400);
}

TEST(HttpRequest, RefusesMalformedHeaders) {
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nno colon\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1\r\n folded: x\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nX: a\x7f\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nX: a\rb\r\n\r\n").status, 400);
}

TEST(HttpRequest, RefusesABody) {
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1\r\ntransfer-encoding: chunked\r\n\r\n").status, 400);
  EXPECT_EQ(parse("GET / HTTP/1.1\r\nContent-Length: 0\r\n\r\n").state, ParseState::kComplete);
}

TEST(HttpRequest, ALongTargetIs414AsSoonAsItPassesTheLimit) {
  const std::string line = "GET /" + std::string(kMaxRequestLineBytes, 'a');
  EXPECT_EQ(parse(line).status, 414);  // no line end yet
  EXPECT_EQ(parse(line + " HTTP/1.1\r\n\r\n").status, 414);
  EXPECT_EQ(parse("GET /" + std::string(kMaxRequestLineBytes - 10, 'a')).state, ParseState::kIncomplete);
}

TEST(HttpRequest, TooManyOrTooLargeHeadersAre431) {
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i <= kMaxHeaderCount; ++i) many += "X-A: b\r\n";
  EXPECT_EQ(parse(many).status, 431);          // before the headers end
  EXPECT_EQ(parse(many + "\r\n").status, 431);
  const std::string big = "GET / HTTP/1.1\r\nX: " + std::string(kMaxRequestBytes, 'v');
  EXPECT_EQ(parse_http_request(big.data(), kMaxRequestBytes).status, 431);  // the buffer is full
}

TEST(ViewRoutes, FixedPathsGetAndHeadOnly) {
  auto route = [](const char* method, const char* path) {
    return find_route(method, std::strlen(method), path, std::strlen(path));
  };
  EXPECT_EQ(route("GET", "/").status, 0);
  EXPECT_EQ(route("GET", "/stream.mjpg").route, Route::kMjpegStream);
  EXPECT_EQ(route("GET", "/tracks").route, Route::kTrackEvents);
  EXPECT_EQ(route("GET", "/stats").route, Route::kStats);
  EXPECT_TRUE(route("HEAD", "/").head_only);
  EXPECT_EQ(route("GET", "/../etc/passwd").status, 404);
  EXPECT_EQ(route("GET", "/stats/").status, 404);
  EXPECT_EQ(route("GET", "/index.htm").status, 404);
  EXPECT_EQ(route("POST", "/stats").status, 405);
  EXPECT_EQ(route("DELETE", "/").status, 405);
  EXPECT_EQ(route("POST", "/nothing").status, 404);
}

}  // namespace
}  // namespace xfeat::view
