// `xfeat` as a background process for the CLI tests that talk to it while it runs (TCP clients,
// signals): spawning with chosen stdin/stdout, waiting with a deadline, loopback sockets. Every
// wait is for an event (a line on stderr, a connection, the child's exit) with a deadline, never a
// fixed sleep, so a loaded machine or an emulator only makes the tests slower.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/run_command.h"

extern char** environ;

namespace xfeat::testing {

using Clock = std::chrono::steady_clock;

// A port the kernel had free a moment ago (the caller retries if someone takes it meanwhile).
inline int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = {};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t size = sizeof a;
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

// The command in the background with stderr into a file; stdin and stdout are the given
// descriptors (the child's ends of pipes, say), or /dev/null when -1.
inline pid_t spawn(const std::vector<std::string>& argv, const std::string& stderr_path, int stdin_fd = -1,
                   int stdout_fd = -1) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_fd >= 0)
    posix_spawn_file_actions_adddup2(&actions, stdin_fd, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  if (stdout_fd >= 0)
    posix_spawn_file_actions_adddup2(&actions, stdout_fd, 1);
  else
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::vector<std::string> command = with_emulator(argv);  // qemu in a cross build
  std::vector<char*> args;
  for (const std::string& a : command) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// Exit code of the child, or -1 if a signal ended it; kills it once `deadline` passes
// (*killed = true). Never waits past the deadline plus the kill.
inline int wait_child(pid_t pid, Clock::time_point deadline, bool* killed) {
  *killed = false;
  for (;;) {
    int status = 0;
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (done < 0) return -1;
    if (Clock::now() > deadline) {
      *killed = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Polls `ready` until it holds (true) or `deadline` passes (false).
inline bool wait_until(const std::function<bool()>& ready, Clock::time_point deadline) {
  while (!ready()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Connects to 127.0.0.1:port; receive_buffer > 0 shrinks the socket's buffer first (a stalled
// client then backs up sooner). Receives time out after a second, so a reader can check its own
// deadline: a timeout is no error, the stream may just be slow (see receive_until_closed).
inline int connect_loopback(int port, int receive_buffer) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (receive_buffer > 0) ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
  const timeval timeout = {1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  sockaddr_in a = {};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

inline int local_port(int fd) {
  sockaddr_in a = {};
  socklen_t size = sizeof a;
  return ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size) == 0 ? ntohs(a.sin_port) : -1;
}

// Hands everything read from fd (a socket or a pipe) to on_bytes until the peer closes, an
// error, or `deadline`. Quiet stretches (receive timeouts: the sender is slow, e.g. under
// emulation) are waited out.
inline void receive_until_closed(int fd, Clock::time_point deadline,
                                 const std::function<void(const char*, size_t)>& on_bytes) {
  char buf[1 << 16];
  while (Clock::now() < deadline) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      on_bytes(buf, static_cast<size_t>(n));
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      continue;
    } else {
      return;
    }
  }
}

}  // namespace xfeat::testing
