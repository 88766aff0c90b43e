// A TCP connection to a test's server from a chosen loopback address (127.0.0.N stands for
// another machine of the lab), byte by byte: what cpp-httplib's client cannot be made to do
// (send half a request, hold a connection idle, come from another address).
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <string>

namespace rig::web::testing {

class RawConnection {
 public:
  RawConnection(int port, const std::string& from = "127.0.0.1")
      : fd_(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in source{};
    source.sin_family = AF_INET;
    inet_pton(AF_INET, from.c_str(), &source.sin_addr);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = fd_ >= 0 && bind(fd_, reinterpret_cast<sockaddr*>(&source), sizeof source) == 0 &&
                 connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  }
  ~RawConnection() {
    if (fd_ >= 0) close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool connected() const { return connected_; }
  bool send_text(const std::string& text) {
    return send(fd_, text.data(), text.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(text.size());
  }
  // A GET of `path` on this connection (kept alive unless the server closes it).
  bool send_get(const std::string& path, int port) {
    return send_text("GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                     "\r\n\r\n");
  }
  // The next response, whole (headers and a Content-Length body), or nullopt when the
  // connection closed or nothing came within `timeout`.
  std::optional<std::string> response(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    std::string text = std::move(pending_);
    pending_.clear();
    for (;;) {
      const auto end = text.find("\r\n\r\n");
      if (end != std::string::npos) {
        std::size_t length = 0;
        const auto at = text.find("Content-Length: ");
        if (at != std::string::npos && at < end) length = std::stoul(text.substr(at + 16));
        if (text.size() >= end + 4 + length) {
          pending_ = text.substr(end + 4 + length);
          return text.substr(0, end + 4 + length);
        }
      }
      if (!read_some(text, until)) return std::nullopt;
    }
  }
  // True when the server closed the connection within `timeout` (what it sent before is
  // discarded).
  bool closed_within(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    std::string ignored;
    while (read_some(ignored, until)) {
    }
    return closed_;
  }
  // Whether the server has closed it, without waiting.
  bool closed_now() { return closed_within(std::chrono::milliseconds(0)); }

 private:
  // Appends what arrives before `until`; false at the end of the stream or the time.
  bool read_some(std::string& text, std::chrono::steady_clock::time_point until) {
    if (closed_) return false;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(std::max<int64_t>(0, left.count()))) <= 0) return false;
    char buffer[4096];
    const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
    if (n <= 0) {
      closed_ = true;
      return false;
    }
    text.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  int fd_;
  bool connected_ = false;
  bool closed_ = false;
  std::string pending_;
};

}  // namespace rig::web::testing
