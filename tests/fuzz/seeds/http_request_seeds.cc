#include "tests/fuzz/seeds/http_request_seeds.h"

#include <string>

namespace xfeat::fuzz {
namespace {

Seed text_seed(const std::string& name, const std::string& text) {
  return {name, std::vector<uint8_t>(text.begin(), text.end())};
}

}  // namespace

Corpus http_request_corpus() {
  Corpus c{"http_request", {}};
  c.seeds.push_back(text_seed("page.http", "GET / HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nAccept: text/html\r\n\r\n"));
  c.seeds.push_back(text_seed("stream.http", "GET /stream.mjpg?t=1 HTTP/1.1\r\nHost: board\r\nConnection: keep-alive\r\n\r\n"));
  c.seeds.push_back(text_seed("events.http", "GET /tracks HTTP/1.0\nAccept: text/event-stream\nCache-Control: no-cache\n\n"));
  c.seeds.push_back(text_seed("head.http", "HEAD /stats HTTP/1.1\r\nContent-Length: 0\r\n\r\n"));
  c.seeds.push_back(text_seed("post.http", "POST /stats HTTP/1.1\r\nContent-Length: 4\r\n\r\nstop"));
  c.seeds.push_back(text_seed("chunked.http", "GET / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"));
  c.seeds.push_back(text_seed("folded.http", "GET / HTTP/1.1\r\nX: a\r\n b\r\n\r\n"));
  c.seeds.push_back(text_seed("long_target.http", "GET /" + std::string(2100, 'a') + " HTTP/1.1\r\n\r\n"));
  std::string headers = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 40; ++i) headers += "X-" + std::to_string(i) + ": v\r\n";
  c.seeds.push_back(text_seed("many_headers.http", headers + "\r\n"));
  c.seeds.push_back(text_seed("tls_hello.bin", std::string("\x16\x03\x01\x00\xa5\x01\x00\x00\xa1\x03\x03", 11)));
  return c;
}

}  // namespace xfeat::fuzz
