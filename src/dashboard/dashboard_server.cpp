// The dashboard server on Boost.Beast: one IO thread runs every socket; work that needs the agent
// is queued and run by pump() on the agent thread, whose results are posted back to the IO thread.
#include "droidlet/dashboard/dashboard_server.hpp"

#include <pthread.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <chrono>
#include <deque>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/core/logging.hpp"

namespace droidlet::dashboard {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using json = nlohmann::json;

namespace {

// A browser that falls this many messages behind is dropped rather than buffering without bound.
constexpr std::size_t kMaxQueuedMessages = 4096;

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Percent-decodes `s` ('+' as space only in queries); malformed escapes stay as they are.
std::string percent_decode(std::string_view s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      int hi = hex_value(s[i + 1]), lo = hex_value(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out.push_back(static_cast<char>(hi * 16 + lo));
        i += 2;
        continue;
      }
    }
    out.push_back(plus_is_space && s[i] == '+' ? ' ' : s[i]);
  }
  return out;
}

// True when a decoded path could step outside the asset root or is not a plain path.
bool unsafe_path(const std::string& path) {
  if (path.empty() || path[0] != '/') return true;
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos) return true;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    std::string_view seg(path.data() + start, end - start);
    if (seg == ".." || seg == ".") return true;
    start = end + 1;
  }
  return false;
}

bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;  // no early exit: the time taken does not tell how much matched
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string mime_type(const std::string& path) {
  auto ends = [&](const char* ext) {
    std::string e(ext);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js") || ends(".mjs")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".json")) return "application/json";
  if (ends(".png")) return "image/png";
  if (ends(".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

json error_message(const std::string& text) { return {{"type", "error"}, {"error", text}}; }

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

// The host part of a Host header value ("name:port", "[::1]:port", "name"), lower case.
std::string host_of(std::string_view value) {
  std::string v = lower(trim(value));
  if (!v.empty() && v[0] == '[') return v.substr(0, v.find(']') == std::string::npos ? v.size() : v.find(']') + 1);
  const auto colon = v.find(':');
  if (colon != std::string::npos && v.find(':', colon + 1) == std::string::npos) return v.substr(0, colon);
  return v;
}

bool unspecified_address(const std::string& host) {
  boost::system::error_code ec;
  auto addr = asio::ip::make_address(host, ec);
  return !ec && addr.is_unspecified();
}

// The names a Host header may carry for a server bound to `config.host`.
std::set<std::string> host_names(const DashboardConfig& config) {
  std::set<std::string> names;
  std::string bound = lower(config.host);
  names.insert(bound.find(':') != std::string::npos && bound[0] != '[' ? "[" + bound + "]" : bound);
  if (is_loopback_host(config.host)) names.insert({"localhost", "127.0.0.1", "[::1]"});
  for (const auto& h : config.allowed_hosts) names.insert(host_of(h));
  return names;
}

const std::string* header(const HttpRequest& r, const std::string& name) {
  auto it = r.headers.find(name);
  return it == r.headers.end() ? nullptr : &it->second;
}

}  // namespace

std::string browser_guard(const DashboardConfig& config, const HttpRequest& req, bool upgrade, int& status) {
  status = 403;
  const std::string* host = header(req, "host");
  // A server bound to every address (with a token) cannot know its names; elsewhere the Host
  // must be one of them: a page on evil.example whose name was re-bound to 127.0.0.1 sends its own.
  if (!unspecified_address(config.host)) {
    if (!host) return "a Host header is required";
    const auto names = host_names(config);
    const std::string h = host_of(*host);
    if (!names.count(h)) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      return "Host '" + h + "' is not an address of this dashboard (known: " + known +
             "); a request through another name is refused (DNS rebinding)";
    }
  }
  const bool changes = upgrade || req.method == "POST" || req.method == "PUT" || req.method == "DELETE" ||
                       req.method == "PATCH";
  if (!changes) return {};
  // Browsers send Origin on every WebSocket upgrade and on cross-origin (and same-origin) POSTs;
  // other clients (curl, tests, bots) send none and are judged by the token and Content-Type alone.
  if (const std::string* origin = header(req, "origin")) {
    const std::string o = lower(trim(*origin));
    bool ok = host && (o == "http://" + lower(trim(*host)) || o == "https://" + lower(trim(*host)));
    for (const auto& a : config.allowed_origins) ok = ok || o == lower(trim(a));
    if (!ok)
      return "Origin '" + *origin + "' may not " + (upgrade ? std::string("open the WebSocket") : "send " + req.method + " requests") +
             " (only the dashboard's own page may; see allowed_origins)";
  }
  if (!upgrade && (req.method == "POST" || req.method == "PUT")) {
    const std::string* ct = header(req, "content-type");
    std::string type = ct ? lower(trim(std::string_view(*ct).substr(0, ct->find(';')))) : "";
    status = 415;
    if (type.empty()) return "a " + req.method + " needs a Content-Type (application/json for a JSON body)";
    // The types a cross-site form or a no-cors fetch may send without a CORS preflight.
    if (type == "text/plain" || type == "application/x-www-form-urlencoded" || type == "multipart/form-data")
      return "Content-Type " + type + " is refused for " + req.method +
             " (a page of another site could send it); use application/json";
  }
  return {};
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  boost::system::error_code ec;
  auto addr = asio::ip::make_address(host, ec);
  return !ec && addr.is_loopback();
}

std::string query_param(const std::string& query, const std::string& key) {
  std::size_t start = 0;
  while (start <= query.size()) {
    std::size_t end = query.find('&', start);
    if (end == std::string::npos) end = query.size();
    std::string_view part(query.data() + start, end - start);
    std::size_t eq = part.find('=');
    std::string k = percent_decode(part.substr(0, eq), true);
    if (k == key) return eq == std::string_view::npos ? std::string() : percent_decode(part.substr(eq + 1), true);
    start = end + 1;
  }
  return {};
}

HttpResponse json_response(const json& body, int status) {
  // Replace, never throw: an answer may quote a request's bytes that are not UTF-8.
  return HttpResponse{status, "application/json", body.dump(-1, ' ', false, json::error_handler_t::replace)};
}

// ---------------------------------------------------------------------------------------------

class WsSession;
class HttpSession;

struct DashboardServer::Impl {
  Agent& agent;
  DashboardConfig config;
  struct Route {
    std::string method, prefix;
    RouteHandler handler;
    bool agent_thread = false;
  };
  using MessageHandler = std::function<json(const json&)>;
  std::vector<Route> routes;
  std::map<std::string, MessageHandler> handlers;     // agent thread
  std::map<std::string, MessageHandler> io_handlers;  // IO thread
  std::function<json()> snapshot;
  struct PumpHook {
    std::function<void()> run;
    std::chrono::steady_clock::duration min_interval{};
    std::chrono::steady_clock::time_point last{};
  };
  std::vector<PumpHook> pump_hooks;

  std::mutex jobs_mutex;
  std::vector<std::function<void()>> jobs;
  mutable std::mutex frame_mutex;
  std::string frame_png;
  std::atomic<int> bound_port{0};
  std::atomic<std::size_t> clients{0};
  std::atomic<std::size_t> open_sessions{0};  // accepted WebSockets, greeted or not
  std::atomic<bool> running{false};

  std::set<std::shared_ptr<WsSession>> sessions;  // IO thread only
  // Declared after the sessions: destroyed first, so the handlers it holds go before the set.
  asio::io_context ioc{1};
  std::optional<tcp::acceptor> acceptor;
  std::thread thread;

  Impl(Agent& a, DashboardConfig c) : agent(a), config(std::move(c)) {}

  void queue_job(std::function<void()> job) {
    std::lock_guard lock(jobs_mutex);
    jobs.push_back(std::move(job));
  }

  bool authorised(const HttpRequest& req) const {
    if (config.token.empty()) return true;
    auto it = req.headers.find("authorization");
    // The scheme is case-insensitive (RFC 9110): "bearer T" and "BEARER T" work too.
    if (it != req.headers.end() && it->second.size() > 7 && lower(std::string_view(it->second).substr(0, 7)) == "bearer " &&
        same_token(trim(std::string_view(it->second).substr(7)), config.token))
      return true;
    return same_token(query_param(req.query, "token"), config.token);
  }

  const Route* find_route(const HttpRequest& req) const {
    const Route* best = nullptr;
    for (const auto& r : routes) {
      if (r.method != req.method || req.path.rfind(r.prefix, 0) != 0) continue;
      if (!best || r.prefix.size() > best->prefix.size()) best = &r;
    }
    return best;
  }

  void do_accept();
  void send_to_all(std::shared_ptr<const std::string> text);
};

namespace {

HttpResponse call_route(const RouteHandler& handler, const HttpRequest& req) {
  try {
    return handler(req);
  } catch (const ParseError& e) {
    return json_response({{"error", e.what()}}, 400);
  } catch (const ConfigError& e) {
    return json_response({{"error", e.what()}}, 400);
  } catch (const NotFoundError& e) {
    return json_response({{"error", e.what()}}, 404);
  } catch (const std::exception& e) {
    return json_response({{"error", e.what()}}, 500);
  }
}

}  // namespace

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket socket, DashboardServer::Impl& impl) : ws_(std::move(socket)), impl_(impl) {}

  void accept(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(impl_.config.max_message_bytes);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  // Queues `text` for sending; on the IO thread only.
  void send(std::shared_ptr<const std::string> text) {
    if (closed_) return;
    if (queue_.size() >= kMaxQueuedMessages) {
      close();
      return;
    }
    queue_.push_back(std::move(text));
    if (!writing_) do_write();
  }

  void send_json(const json& j) { send(std::make_shared<const std::string>(j.dump(-1, ' ', false, json::error_handler_t::replace))); }

  bool greeted() const { return greeted_; }

  void close() {
    if (closed_) return;
    closed_ = true;
    if (greeted_) --impl_.clients;
    if (accepted_) --impl_.open_sessions;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
    impl_.sessions.erase(shared_from_this());
  }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    accepted_ = true;
    ++impl_.open_sessions;
    impl_.sessions.insert(shared_from_this());
    std::weak_ptr<WsSession> weak = shared_from_this();
    auto* impl = &impl_;
    // The snapshot reads the agent: built on the agent thread, delivered before any event that
    // pump() broadcasts after it, since both are posted to the IO thread in order.
    impl_.queue_job([weak, impl] {
      json hello;
      try {
        hello = impl->snapshot ? impl->snapshot() : json::object();
      } catch (const std::exception& e) {
        hello = {{"snapshot_error", e.what()}};
      }
      if (!hello.is_object()) hello = {{"snapshot", hello}};
      hello["type"] = "hello";
      auto text = std::make_shared<const std::string>(hello.dump(-1, ' ', false, json::error_handler_t::replace));
      asio::post(impl->ioc, [weak, impl, text] {
        auto s = weak.lock();
        if (!s || s->closed_) return;
        s->greeted_ = true;
        ++impl->clients;
        s->send(text);
      });
    });
    do_read();
  }

  void do_read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec) {
      // Oversized messages fail the connection with close code 1009 (Beast sends it); any
      // other error means the browser went away.
      close();
      return;
    }
    std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    handle(text);
    do_read();
  }

  void handle(const std::string& text) {
    std::string bad;
    auto parsed = try_parse_json(text, bad);  // bounded depth: the handlers copy and print it
    if (!parsed) return send_json(error_message("bad JSON: " + bad));
    json msg = std::move(*parsed);
    if (!msg.is_object()) return send_json(error_message("a message must be a JSON object"));
    auto t = msg.find("type");
    if (t == msg.end() || !t->is_string()) return send_json(error_message("a message needs a string 'type'"));
    const std::string type = t->get<std::string>();
    json id = msg.contains("id") ? msg["id"] : json();
    if (auto io = impl_.io_handlers.find(type); io != impl_.io_handlers.end()) {
      json reply = run_handler(io->second, msg, type);
      if (!reply.is_null()) send_json(finish_reply(std::move(reply), type, id));
      return;
    }
    auto h = impl_.handlers.find(type);
    if (h == impl_.handlers.end()) {
      std::string known;
      for (const auto& [k, _] : impl_.handlers) known += (known.empty() ? "" : ", ") + k;
      return send_json(error_message("unknown message type '" + type + "' (known: " + known + ")"));
    }
    std::weak_ptr<WsSession> weak = shared_from_this();
    auto* impl = &impl_;
    const MessageHandler* handler = &h->second;
    impl_.queue_job([weak, impl, handler, msg = std::move(msg), type, id] {
      json reply = run_handler(*handler, msg, type);
      if (reply.is_null()) return;
      auto text = std::make_shared<const std::string>(
          finish_reply(std::move(reply), type, id).dump(-1, ' ', false, json::error_handler_t::replace));
      asio::post(impl->ioc, [weak, text] {
        if (auto s = weak.lock()) s->send(text);
      });
    });
  }

  using MessageHandler = DashboardServer::Impl::MessageHandler;

  static json run_handler(const MessageHandler& h, const json& msg, const std::string& type) {
    try {
      return h(msg);
    } catch (const std::exception& e) {
      return error_message(type + ": " + e.what());
    }
  }

  static json finish_reply(json reply, const std::string& type, const json& id) {
    if (reply.is_object()) {
      if (!reply.contains("type")) reply["type"] = type + "_reply";
      if (!id.is_null()) reply["id"] = id;
    }
    return reply;
  }

  void do_write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(asio::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->queue_.pop_front();
      if (self->queue_.empty())
        self->writing_ = false;
      else
        self->do_write();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  DashboardServer::Impl& impl_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool writing_ = false;
  bool accepted_ = false;
  bool greeted_ = false;
  bool closed_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, DashboardServer::Impl& impl) : stream_(std::move(socket)), impl_(impl) {}

  void run() { do_read(); }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(impl_.config.max_message_bytes);
    parser_->header_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) return do_close();
    if (ec == http::error::body_limit) return send({413, "application/json", R"({"error":"request body too large"})"}, false);
    if (ec) return do_close();
    auto req = parser_->release();
    HttpRequest hr;
    hr.method = std::string(req.method_string());
    std::string target(req.target());
    std::size_t q = target.find('?');
    hr.query = q == std::string::npos ? "" : target.substr(q + 1);
    std::string raw_path = target.substr(0, q);
    hr.path = percent_decode(raw_path, false);
    for (const auto& f : req) {
      std::string name(f.name_string());
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      hr.headers[name] = std::string(f.value());
    }
    hr.body = std::move(req.body());
    keep_alive_ = req.keep_alive();
    if (!is_valid_utf8(hr.path))
      return send({400, "application/json", R"({"error":"bad path: not UTF-8 after percent-decoding"})"});
    const bool upgrade = websocket::is_upgrade(req);
    int refused = 0;
    if (std::string why = browser_guard(impl_.config, hr, upgrade, refused); !why.empty())
      return send(json_response({{"error", why}}, refused));
    if (!impl_.authorised(hr))
      return send({401, "application/json", R"x({"error":"missing or wrong token (Authorization: Bearer T or ?token=T)"})x"});
    if (unsafe_path(hr.path) || unsafe_path(raw_path))
      return send({400, "application/json", R"({"error":"bad path"})"});
    if (upgrade) {
      if (hr.path != "/ws") return send({404, "application/json", R"({"error":"WebSocket is at /ws"})"});
      auto ws = std::make_shared<WsSession>(stream_.release_socket(), impl_);
      ws->accept(std::move(req));
      return;
    }
    if (const auto* route = impl_.find_route(hr)) {
      if (!route->agent_thread) return send(call_route(route->handler, hr));
      // The job keeps the session alive: no socket operation is pending while it waits.
      auto self = shared_from_this();
      auto* impl = &impl_;
      RouteHandler handler = route->handler;
      impl_.queue_job([self, impl, handler, hr = std::move(hr)] {
        auto res = std::make_shared<HttpResponse>(call_route(handler, hr));
        asio::post(impl->ioc, [self, res] { self->send(std::move(*res)); });
      });
      return;
    }
    send(static_asset(hr));
  }

  HttpResponse static_asset(const HttpRequest& hr) const {
    if (hr.method != "GET" && hr.method != "HEAD") return {405, "application/json", R"({"error":"method not allowed"})"};
    std::string name = hr.path == "/" ? "index.html" : hr.path.substr(1);
    const auto& assets = web_assets();
    auto it = assets.find(name);
    if (it == assets.end()) return json_response({{"error", "not found: " + hr.path}}, 404);
    return {200, mime_type(name), it->second};
  }

  void send(HttpResponse r, bool keep_alive = true) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(r.status), 11);
    res->set(http::field::server, "droidlet-dashboard");
    res->set(http::field::content_type, r.content_type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->body() = std::move(r.body);
    res->keep_alive(keep_alive && keep_alive_);
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) return self->do_close();
      self->do_read();
    });
  }

  void do_close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
  }

  beast::tcp_stream stream_;
  DashboardServer::Impl& impl_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  bool keep_alive_ = true;
};

void DashboardServer::Impl::do_accept() {
  acceptor->async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec == asio::error::operation_aborted || !acceptor->is_open()) return;
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this)->run();
    }
    do_accept();
  });
}

void DashboardServer::Impl::send_to_all(std::shared_ptr<const std::string> text) {
  // Copy: send() may close a session, which erases it from the set.
  std::vector<std::shared_ptr<WsSession>> all(sessions.begin(), sessions.end());
  for (auto& s : all)
    if (s->greeted()) s->send(text);
}

// ---------------------------------------------------------------------------------------------

DashboardServer::DashboardServer(Agent& agent, DashboardConfig config)
    : impl_(std::make_shared<Impl>(agent, std::move(config))) {
  const auto& c = impl_->config;
  if (c.port < 0 || c.port > 65535)
    throw ConfigError("dashboard.port", "must be 0..65535, got " + std::to_string(c.port));
  if (!is_loopback_host(c.host) && c.token.empty())
    throw ConfigError("dashboard.host", "binding " + c.host +
                                            " (not loopback) needs a token (--token T or DROIDLET_TOKEN)");
  if (c.max_message_bytes < 1024)
    throw ConfigError("dashboard.max_message_bytes", "must be at least 1024");
  // The page imports every embedded pane module it is told about here.
  impl_->routes.push_back({"GET", "/api/panes", [](const HttpRequest&) {
                             json names = json::array();
                             for (const auto& [path, _] : web_assets())
                               if (path.rfind("panes/", 0) == 0 && path.size() > 9 && path.substr(path.size() - 3) == ".js")
                                 names.push_back(path);
                             return json_response({{"panes", names}});
                           },
                           false});
  impl_->io_handlers["ping"] = [](const json& m) {
    json r = m;
    r["type"] = "pong";
    return r;
  };
}

DashboardServer::~DashboardServer() { stop(); }

void DashboardServer::start() {
  auto& I = *impl_;
  if (I.running) throw LogicError("DashboardServer::start: already running");
  boost::system::error_code ec;
  std::string host = I.config.host == "localhost" ? "127.0.0.1" : I.config.host;
  auto addr = asio::ip::make_address(host, ec);
  if (ec) throw ConfigError("dashboard.host", "not an IP address: " + I.config.host);
  tcp::endpoint ep(addr, static_cast<unsigned short>(I.config.port));
  I.acceptor.emplace(I.ioc);
  I.acceptor->open(ep.protocol(), ec);
  if (!ec) I.acceptor->set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) I.acceptor->bind(ep, ec);
  if (!ec) I.acceptor->listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    I.acceptor.reset();
    throw ConfigError("dashboard", "cannot listen on " + I.config.host + ":" + std::to_string(I.config.port) + ": " +
                                       ec.message());
  }
  I.bound_port = I.acceptor->local_endpoint().port();
  I.running = true;
  I.do_accept();
  I.thread = std::thread([impl = impl_] {
    pthread_setname_np(pthread_self(), "dashboard-io");  // so profilers and `bench dashboard` can tell it apart
    for (;;) {
      try {
        impl->ioc.run();
        break;
      } catch (const std::exception& e) {
        // A handler threw: log and keep serving the other connections.
        Logger("dashboard").warn("IO thread: {}", e.what());
      }
    }
  });
}

void DashboardServer::stop() {
  auto& I = *impl_;
  if (!I.running.exchange(false)) return;
  asio::post(I.ioc, [impl = impl_.get()] {
    beast::error_code ec;
    if (impl->acceptor) impl->acceptor->close(ec);
    std::vector<std::shared_ptr<WsSession>> all(impl->sessions.begin(), impl->sessions.end());
    for (auto& s : all) s->close();
    impl->ioc.stop();
  });
  if (I.thread.joinable()) I.thread.join();
  std::lock_guard lock(I.jobs_mutex);
  I.jobs.clear();
}

int DashboardServer::port() const { return impl_->bound_port; }
const DashboardConfig& DashboardServer::config() const { return impl_->config; }
Agent& DashboardServer::agent() { return impl_->agent; }

void DashboardServer::add_route(std::string method, std::string path_prefix, RouteHandler handler) {
  impl_->routes.push_back({std::move(method), std::move(path_prefix), std::move(handler), false});
}

void DashboardServer::add_agent_route(std::string method, std::string path_prefix, RouteHandler handler) {
  impl_->routes.push_back({std::move(method), std::move(path_prefix), std::move(handler), true});
}

void DashboardServer::add_message_handler(std::string type, std::function<json(const json&)> handler) {
  impl_->handlers[std::move(type)] = std::move(handler);
}

void DashboardServer::add_io_message_handler(std::string type, std::function<json(const json&)> handler) {
  impl_->io_handlers[std::move(type)] = std::move(handler);
}

void DashboardServer::set_snapshot(std::function<json()> snapshot) { impl_->snapshot = std::move(snapshot); }

void DashboardServer::add_pump_hook(std::function<void()> hook, double min_interval_ms) {
  auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double, std::milli>(std::max(0.0, min_interval_ms)));
  impl_->pump_hooks.push_back({std::move(hook), interval, {}});
}

void DashboardServer::broadcast(const json& message) {
  if (impl_->running && impl_->open_sessions > 0) broadcast(json(message));
}

void DashboardServer::broadcast(json&& message) {
  auto& I = *impl_;
  if (!I.running || I.open_sessions == 0) return;  // nobody listens: skip the serialisation
  // Serialised on the IO thread: the agent thread only hands the value over.
  asio::post(I.ioc, [impl = impl_.get(), message = std::move(message)] {
    impl->send_to_all(std::make_shared<const std::string>(message.dump(-1, ' ', false, json::error_handler_t::replace)));
  });
}

std::size_t DashboardServer::client_count() const { return impl_->clients; }

std::string DashboardServer::latest_frame_png() const {
  std::lock_guard lock(impl_->frame_mutex);
  return impl_->frame_png;
}

void DashboardServer::set_frame_png(std::string png) {
  std::lock_guard lock(impl_->frame_mutex);
  impl_->frame_png = std::move(png);
}

void DashboardServer::pump() {
  auto& I = *impl_;
  std::vector<std::function<void()>> jobs;
  {
    std::lock_guard lock(I.jobs_mutex);
    jobs.swap(I.jobs);
  }
  for (auto& job : jobs) job();
  const auto now = std::chrono::steady_clock::now();
  for (auto& hook : I.pump_hooks) {
    if (hook.min_interval.count() > 0 && now - hook.last < hook.min_interval) continue;
    hook.last = now;
    hook.run();
  }
}

}  // namespace droidlet::dashboard
