#pragma once
/// @file The client side of the droidlet_bridge mod's socket: one TCP connection to 127.0.0.1,
/// newline-delimited JSON, never blocking the agent unless asked to wait with a deadline.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace droidlet::minetest {

/// A non-blocking line connection to the mod.
class BridgeConnection {
 public:
  BridgeConnection() = default;
  ~BridgeConnection();
  BridgeConnection(const BridgeConnection&) = delete;
  BridgeConnection& operator=(const BridgeConnection&) = delete;

  /// Connects to host:port, waiting at most `timeout` seconds; false (with last_error()) when the
  /// server is not there. Only numeric loopback addresses are accepted (the mod binds 127.0.0.1).
  bool connect(const std::string& host, int port, double timeout);
  /// True while the socket is open.
  bool connected() const noexcept { return fd_ >= 0; }
  /// Closes the socket.
  void close();
  /// Sends one JSON value as a line (buffered; flushed without blocking). False when the
  /// connection broke.
  bool send(const nlohmann::json& value);
  /// The next complete reply line as JSON, waiting at most `timeout` seconds (0 = only what has
  /// arrived). nullopt on timeout; a broken connection closes the socket. A line that is not
  /// JSON is skipped with a log line.
  std::optional<nlohmann::json> receive(double timeout);
  /// Why the last connect/send/receive failed.
  const std::string& last_error() const noexcept { return error_; }
  /// Bytes sent and received so far (for the benchmark).
  std::uint64_t bytes_sent() const noexcept { return sent_; }
  /// Bytes received so far.
  std::uint64_t bytes_received() const noexcept { return received_; }

 private:
  bool flush(double timeout);
  int fd_ = -1;
  std::string in_, out_, error_;
  std::uint64_t sent_ = 0, received_ = 0;
};

}  // namespace droidlet::minetest
