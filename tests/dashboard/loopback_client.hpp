#pragma once
// A small Beast client for the dashboard tests: HTTP requests and one WebSocket, on 127.0.0.1,
// every wait bounded (async operations run for at most kWait), and a thread that plays the
// agent thread by pumping the server.
#include <utility>  // Boost 1.74 Asio uses std::exchange without including it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <thread>

namespace dashboard_test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

inline constexpr std::chrono::seconds kWait{10};

/// Status and body of one HTTP exchange (status 0: no answer within kWait).
struct Reply {
  int status = 0;
  std::string content_type;
  std::string body;
};

/// Sends one request with a raw target (so "/../x" reaches the server unnormalised) and the
/// given headers (Host defaults to 127.0.0.1; an empty value removes a header).
inline Reply http_request_with(int port, const std::string& method, const std::string& target, const std::string& body,
                               const std::map<std::string, std::string>& headers) {
  asio::io_context ioc;
  beast::tcp_stream stream(ioc);
  Reply out;
  http::request<http::string_body> req(http::string_to_verb(method), target, 11);
  req.set(http::field::host, "127.0.0.1");
  for (const auto& [k, v] : headers) {
    if (v.empty())
      req.erase(k);
    else
      req.set(k, v);
  }
  req.body() = body;
  req.prepare_payload();
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  stream.async_connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)),
                       [&](beast::error_code ec) {
                         if (ec) return;
                         http::async_write(stream, req, [&](beast::error_code ec2, std::size_t) {
                           if (ec2) return;
                           http::async_read(stream, buffer, res, [&](beast::error_code ec3, std::size_t) {
                             if (ec3) return;
                             out.status = static_cast<int>(res.result_int());
                             out.content_type = std::string(res[http::field::content_type]);
                             out.body = res.body();
                           });
                         });
                       });
  ioc.run_for(kWait);
  return out;
}

/// Sends one request; a body goes as application/json (what the dashboard's page sends).
inline Reply http_request(int port, const std::string& method, const std::string& target, const std::string& body = "",
                          const std::string& authorization = "") {
  std::map<std::string, std::string> headers;
  if (!authorization.empty()) headers["Authorization"] = authorization;
  if (!body.empty()) headers["Content-Type"] = "application/json";
  return http_request_with(port, method, target, body, headers);
}

/// One WebSocket connection to /ws.
class WsClient {
 public:
  /// Connects; `ok()` tells whether the handshake succeeded, `handshake_status()` the HTTP
  /// status the server answered a refused upgrade with.
  /// `origin` (when given) is sent as a browser would; `host` is the Host header.
  WsClient(int port, const std::string& target = "/ws", const std::string& origin = "",
           const std::string& host = "127.0.0.1") {
    tcp::endpoint ep(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port));
    if (!origin.empty())
      ws_.set_option(websocket::stream_base::decorator(
          [origin](websocket::request_type& r) { r.set(http::field::origin, origin); }));
    ws_.next_layer().async_connect(ep, [&](beast::error_code ec) {  // run() below keeps host and target alive
      if (ec) return;
      ws_.async_handshake(response_, host, target, [&](beast::error_code ec2) { ok_ = !ec2; });
    });
    run();
  }

  bool ok() const { return ok_; }
  int handshake_status() const { return static_cast<int>(response_.result_int()); }

  /// Sends a text message; false when it could not be sent.
  bool send(const std::string& text) {
    bool sent = false;
    ws_.text(true);
    ws_.async_write(asio::buffer(text), [&](beast::error_code ec, std::size_t) { sent = !ec; });
    run();
    return sent;
  }
  /// Sends a JSON message.
  bool send(const nlohmann::json& j) { return send(j.dump()); }

  /// The next message, or nullopt when the connection closed or nothing came within kWait.
  std::optional<std::string> read() {
    std::optional<std::string> out;
    buffer_.consume(buffer_.size());
    ws_.async_read(buffer_, [&](beast::error_code ec, std::size_t) {
      if (!ec) out = beast::buffers_to_string(buffer_.data());
      else last_error_ = ec;
    });
    run();
    return out;
  }

  /// The next message parsed (null when none came).
  nlohmann::json read_json() {
    auto s = read();
    return s ? nlohmann::json::parse(*s) : nlohmann::json();
  }

  /// Reads until a message of `type` arrives (at most `max_messages`); null when none did.
  nlohmann::json read_until(const std::string& type, int max_messages = 10000,
                            const std::function<bool(const nlohmann::json&)>& also = {}) {
    for (int i = 0; i < max_messages; ++i) {
      auto j = read_json();
      if (j.is_null()) return j;
      if (j.value("type", "") == type && (!also || also(j))) return j;
    }
    return nullptr;
  }

  /// The close code the server sent (0 when none).
  int close_code() const { return static_cast<int>(ws_.reason().code); }
  /// The error of the last failed read.
  beast::error_code last_error() const { return last_error_; }

 private:
  void run() {
    ioc_.restart();
    ioc_.run_for(kWait);
  }
  asio::io_context ioc_;
  websocket::stream<beast::tcp_stream> ws_{ioc_};
  websocket::response_type response_;
  beast::flat_buffer buffer_;
  beast::error_code last_error_;
  bool ok_ = false;
};

/// Plays the agent thread: calls `step` (e.g. server.pump()) until destroyed.
class AgentThread {
 public:
  explicit AgentThread(std::function<void()> step)
      : thread_([this, step = std::move(step)] {
          while (!stop_) {
            step();
            std::this_thread::yield();
          }
        }) {}
  ~AgentThread() {
    stop_ = true;
    thread_.join();
  }
  /// The thread's id (handlers on the agent thread run here).
  std::thread::id id() const { return thread_.get_id(); }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace dashboard_test
