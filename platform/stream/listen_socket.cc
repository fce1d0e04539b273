#include "platform/stream/listen_socket.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace xfeat::stream {

Status listen_on(const std::string& host, int port, int backlog, const char* what, const char* scheme,
                 ListenSocket* out) {
  if (port < 0 || port > 65535) return Status::error("%s: port %d is outside 0..65535", what, port);
  addrinfo hints = {};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  char port_text[8];
  std::snprintf(port_text, sizeof port_text, "%d", port);
  addrinfo* addresses = nullptr;
  const int gai = getaddrinfo(host.c_str(), port_text, &hints, &addresses);
  if (gai != 0) return Status::error("%s: cannot resolve host '%s': %s", what, host.c_str(), gai_strerror(gai));

  // The first address that binds wins ("localhost" may give ::1 and 127.0.0.1).
  int fd = -1;
  int error = 0;
  const char* failed_call = "socket";
  for (addrinfo* a = addresses; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) {
      error = errno, failed_call = "socket";
      continue;
    }
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0) {
      error = errno, failed_call = "bind";
    } else if (::listen(fd, backlog) != 0) {
      error = errno, failed_call = "listen";
    } else {
      break;
    }
    ::close(fd);
    fd = -1;
  }
  freeaddrinfo(addresses);
  if (fd < 0)
    return Status::error("%s: cannot listen on %s:%d (%s: %s)", what, host.c_str(), port, failed_call,
                         std::strerror(error));

  sockaddr_storage bound = {};
  socklen_t bound_size = sizeof bound;
  if (getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &bound_size) != 0) {
    const int e = errno;
    ::close(fd);
    return Status::error("%s: getsockname failed: %s", what, std::strerror(e));
  }
  out->fd = fd;
  out->port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<const sockaddr_in6&>(bound).sin6_port
                                                : reinterpret_cast<const sockaddr_in&>(bound).sin_port);
  const bool ipv6_literal = host.find(':') != std::string::npos;
  out->url = std::string(scheme) + "://" + (ipv6_literal ? "[" + host + "]" : host) + ":" + std::to_string(out->port);
  return Status::ok();
}

void format_socket_address(const sockaddr_storage& addr, char* out, size_t cap) {
  char host[INET6_ADDRSTRLEN] = "?";
  if (addr.ss_family == AF_INET) {
    const auto& a = reinterpret_cast<const sockaddr_in&>(addr);
    inet_ntop(AF_INET, &a.sin_addr, host, sizeof host);
    std::snprintf(out, cap, "%s:%d", host, ntohs(a.sin_port));
  } else if (addr.ss_family == AF_INET6) {
    const auto& a = reinterpret_cast<const sockaddr_in6&>(addr);
    inet_ntop(AF_INET6, &a.sin6_addr, host, sizeof host);
    std::snprintf(out, cap, "[%s]:%d", host, ntohs(a.sin6_port));
  } else {
    std::snprintf(out, cap, "unknown");
  }
}

}  // namespace xfeat::stream
