#pragma once
/// @file The dashboard's embedded HTTP + WebSocket server (Boost.Beast behind a pimpl): static
/// assets compiled into the library, JSON routes, and one WebSocket per browser carrying
/// incremental agent events. IO runs on its own thread; everything that touches the agent or its
/// memory is queued and run on the agent thread inside pump().

#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
namespace dialogue {
class DialogueManager;
}
}

namespace droidlet::dashboard {

/// One HTTP request as handlers see it (path without the query, query without the '?').
struct HttpRequest {
  std::string method;  ///< "GET", "POST", ...
  std::string path;    ///< percent-decoded path, e.g. "/api/memory"
  std::string query;   ///< raw query string ("a=1&b=2"), may be ""
  std::string body;    ///< request body
  std::map<std::string, std::string> headers;  ///< header names in lower case
};

/// A handler's answer.
struct HttpResponse {
  int status = 200;                                ///< HTTP status
  std::string content_type = "application/json";  ///< Content-Type header
  std::string body;                                ///< body bytes
};

/// Answers one request.
using RouteHandler = std::function<HttpResponse(const HttpRequest&)>;

/// Where and how the server listens.
struct DashboardConfig {
  std::string host = "127.0.0.1";  ///< bind address; anything but loopback needs a token
  int port = 8000;                 ///< 0 = any free port (see DashboardServer::port())
  std::string token;               ///< when set, every request must carry it
  std::size_t max_message_bytes = 1 << 20;  ///< largest WebSocket message / request body
  std::string annotation_db = ":memory:";   ///< SQLite file of the annotation tools
  /// Host names (besides the bound address, and localhost on loopback) a request's Host header
  /// may carry; any other name is refused, so a DNS-rebound page cannot reach the server.
  std::vector<std::string> allowed_hosts;
  /// Origins ("http://host:port") besides the dashboard's own that may open the WebSocket or
  /// send state-changing requests; a page from any other origin is refused.
  std::vector<std::string> allowed_origins;
};

/// Why a request from a browser is refused before any handler sees it (empty = allowed): a Host
/// that is not this server's (DNS rebinding), a foreign Origin on a WebSocket upgrade or a
/// state-changing request, or a POST/PUT whose Content-Type a cross-origin form could send
/// without a CORS preflight (text/plain, form encodings, none). `status` gets 403 or 415.
std::string browser_guard(const DashboardConfig& config, const HttpRequest& request, bool websocket_upgrade,
                          int& status);

/// True for addresses only this machine can reach ("127.x.x.x", "::1", "localhost").
bool is_loopback_host(const std::string& host);

/// The value of `key` in a query string ("a=1&token=x"), percent-decoded; "" when absent.
std::string query_param(const std::string& query, const std::string& key);

/// A JSON response with `status`.
HttpResponse json_response(const nlohmann::json& body, int status = 200);

/// The dashboard server. Thread-safety: add_* before start(); pump() on the agent thread;
/// broadcast() and latest_frame_png()/set_frame_png() from any thread.
class DashboardServer {
 public:
  /// A server for `agent`; throws ConfigError when the host is not loopback and the token is
  /// empty, or the port is out of range.
  DashboardServer(Agent& agent, DashboardConfig config);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  /// Binds and starts the IO thread; throws ConfigError when the address cannot be bound.
  void start();
  /// Closes every connection and joins the IO thread (also done by the destructor).
  void stop();
  /// The bound port (the chosen one when the config asked for 0); 0 before start().
  int port() const;
  /// The configuration.
  const DashboardConfig& config() const;
  /// The agent this server shows.
  Agent& agent();

  /// Routes whose handler runs on the IO thread (must be thread-safe, must not touch agent/memory).
  void add_route(std::string method, std::string path_prefix, RouteHandler handler);
  /// Routes whose handler runs on the agent thread inside pump() (may use agent/memory).
  void add_agent_route(std::string method, std::string path_prefix, RouteHandler handler);
  /// A WebSocket message type handled on the agent thread; the returned json is the reply
  /// (null: no reply; an object without "type" gets "<type>_reply"; the request's "id" is echoed).
  void add_message_handler(std::string type, std::function<nlohmann::json(const nlohmann::json&)> handler);
  /// A WebSocket message type handled right away on the IO thread (must be thread-safe and must
  /// not touch agent/memory); "ping" is built in and answers "pong" with the same fields.
  void add_io_message_handler(std::string type, std::function<nlohmann::json(const nlohmann::json&)> handler);
  /// Builds the `hello` message's snapshot for a new browser (runs on the agent thread).
  void set_snapshot(std::function<nlohmann::json()> snapshot);
  /// Runs `hook` at the end of pump() (event collectors flush here), at most once every
  /// `min_interval_ms` of wall time: bulk updates (memory rows, blocks, frames) coalesce, since a
  /// loop stepping flat out would otherwise send a message per step and starve on the browser.
  void add_pump_hook(std::function<void()> hook, double min_interval_ms = 0);

  /// Sends `message` to every connected browser that has had its hello; thread-safe. The message
  /// is serialised on the IO thread, not the caller's; nothing is copied when nobody listens.
  void broadcast(const nlohmann::json& message);
  /// As above, without a copy.
  void broadcast(nlohmann::json&& message);
  /// Number of WebSocket connections that have had their hello; thread-safe.
  std::size_t client_count() const;

  /// Latest camera frame as PNG bytes (empty when the agent has no camera); thread-safe.
  std::string latest_frame_png() const;
  /// Replaces the latest camera frame (PNG bytes); thread-safe.
  void set_frame_png(std::string png);

  /// Call on the agent thread once per step: runs queued agent-thread work, flushes events.
  void pump();

 private:
  friend class WsSession;
  friend class HttpSession;
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

/// Extension hook called by the dashboard's startup code after the built-in panes are installed
/// (the annotation tools hang their routes here), so extensions need no edit of the startup code.
/// With the agent's `dialogue` manager, its misparses fill the annotation store's queue and a
/// label saved there teaches it.
void install_extensions(DashboardServer& server, const DashboardConfig& config,
                        dialogue::DialogueManager* dialogue = nullptr);

/// Embedded web assets: path below web/ ("index.html", "panes/chat.js") → bytes.
const std::map<std::string, std::string>& web_assets();

}  // namespace droidlet::dashboard
