// BridgeConnection: a non-blocking TCP line client (POSIX sockets).
#include "droidlet/minetest/bridge.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "droidlet/core/logging.hpp"

namespace droidlet::minetest {
namespace {
using Clock = std::chrono::steady_clock;
int remaining_ms(Clock::time_point deadline) {
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return ms < 0 ? 0 : static_cast<int>(ms);
}
Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::microseconds(static_cast<long long>(seconds * 1e6));
}
}  // namespace

BridgeConnection::~BridgeConnection() { close(); }

void BridgeConnection::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  in_.clear();
  out_.clear();
}

bool BridgeConnection::connect(const std::string& host, int port, double timeout) {
  close();
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) {
    error_ = "'" + host + "' is not a numeric IPv4 address";
    return false;
  }
  if ((ntohl(addr.sin_addr.s_addr) >> 24) != 127) {
    error_ = "the bridge listens on loopback only; " + host + " is not a loopback address";
    return false;
  }
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error_ = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 && errno != EINPROGRESS) {
    error_ = "connect " + host + ":" + std::to_string(port) + ": " + std::strerror(errno);
    close();
    return false;
  }
  pollfd p{fd_, POLLOUT, 0};
  if (::poll(&p, 1, static_cast<int>(timeout * 1000)) <= 0) {
    error_ = "connect " + host + ":" + std::to_string(port) + ": no answer within " + std::to_string(timeout) + " s";
    close();
    return false;
  }
  int err = 0;
  socklen_t len = sizeof err;
  ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) {
    error_ = "connect " + host + ":" + std::to_string(port) + ": " + std::strerror(err);
    close();
    return false;
  }
  return true;
}

bool BridgeConnection::flush(double timeout) {
  auto deadline = after(timeout);
  while (fd_ >= 0 && !out_.empty()) {
    ssize_t n = ::send(fd_, out_.data(), out_.size(), MSG_NOSIGNAL);
    if (n > 0) {
      sent_ += static_cast<std::uint64_t>(n);
      out_.erase(0, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, remaining_ms(deadline)) <= 0) return true;  // rest goes out later
      continue;
    }
    error_ = std::string("send: ") + std::strerror(errno);
    close();
    return false;
  }
  return fd_ >= 0;
}

bool BridgeConnection::send(const nlohmann::json& value) {
  if (fd_ < 0) {
    error_ = "not connected";
    return false;
  }
  out_ += value.dump();
  out_ += '\n';
  return flush(0.05);
}

std::optional<nlohmann::json> BridgeConnection::receive(double timeout) {
  auto deadline = after(timeout);
  static Logger log("minetest");
  for (;;) {
    if (fd_ < 0) return std::nullopt;
    if (!out_.empty() && !flush(0)) return std::nullopt;
    std::size_t nl = in_.find('\n');
    if (nl != std::string::npos) {
      std::string line = in_.substr(0, nl);
      in_.erase(0, nl + 1);
      try {
        return nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception& e) {
        log.warn("skipped a reply line that is not JSON ({} bytes): {}", line.size(), e.what());
        continue;
      }
    }
    char buf[65536];
    ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n > 0) {
      received_ += static_cast<std::uint64_t>(n);
      in_.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {
      error_ = "the server closed the connection";
      close();
      return std::nullopt;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      error_ = std::string("recv: ") + std::strerror(errno);
      close();
      return std::nullopt;
    }
    int wait = remaining_ms(deadline);
    if (wait <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, wait);
  }
}

}  // namespace droidlet::minetest
