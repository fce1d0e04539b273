// A listening TCP socket on HOST:PORT, shared by the match stream's TCP sink and the live view's
// HTTP server: non-blocking, close-on-exec, SO_REUSEADDR (a restart must not wait for the last
// run's TIME_WAIT connections).
#pragma once

#include <sys/socket.h>

#include <cstddef>
#include <string>

#include "xfeat/status.h"

namespace xfeat::stream {

struct ListenSocket {
  int fd = -1;
  int port = 0;     // the bound port, also when 0 (kernel's choice) was asked for
  std::string url;  // "SCHEME://HOST:PORT" with the bound port, IPv6 hosts in brackets
};

// Binds HOST (a numeric address or a name such as "localhost": the first address that binds
// wins) and listens with `backlog`. `what` and `scheme` only shape messages and the url, e.g.
// "match sink 'tcp://...'" and "tcp".
Status listen_on(const std::string& host, int port, int backlog, const char* what, const char* scheme,
                 ListenSocket* out);

// "ADDRESS:PORT" ("[ADDRESS]:PORT" for IPv6) of a peer, for logs; "unknown" for other families.
void format_socket_address(const sockaddr_storage& address, char* out, size_t cap);

}  // namespace xfeat::stream
