// nlu/llm: droidlet's logical form from a local OpenAI-compatible server, checked by the typed DSL
// reader, nlu/default where the server fails. The HTTP client is a plain blocking socket with a
// deadline: the servers it talks to are local, the request is one POST, and the component then
// needs no HTTP library.
#include "droidlet/nlu/llm_parser.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/logging.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dsl/logical_form.hpp"

namespace droidlet::nlu {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

struct Url {
  std::string host, port, path;
};

// Throws std::invalid_argument with what is wrong; callers add the config path.
Url parse_url(const std::string& url) {
  const std::string scheme = "http://";
  if (url.rfind(scheme, 0) != 0)
    throw std::invalid_argument("'" + url +
                                "': expected http://HOST[:PORT][/PATH] (https is not supported)");
  std::string rest = url.substr(scheme.size());
  auto slash = rest.find('/');
  std::string hostport = rest.substr(0, slash);
  Url u;
  u.path = slash == std::string::npos ? "" : rest.substr(slash);
  if (hostport.empty()) throw std::invalid_argument("'" + url + "': no host");
  if (hostport[0] == '[') {  // [::1]:8080
    auto close = hostport.find(']');
    if (close == std::string::npos) throw std::invalid_argument("'" + url + "': unclosed [");
    u.host = hostport.substr(1, close - 1);
    u.port = close + 1 < hostport.size() && hostport[close + 1] == ':' ? hostport.substr(close + 2)
                                                                       : "80";
  } else {
    auto colon = hostport.rfind(':');
    u.host = hostport.substr(0, colon);
    u.port = colon == std::string::npos ? "80" : hostport.substr(colon + 1);
  }
  if (u.port.empty() || u.port.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("'" + url + "': bad port '" + u.port + "'");
  return u;
}

// The completions endpoint below a base address.
std::string endpoint(const std::string& base) {
  std::string b = base;
  while (!b.empty() && b.back() == '/') b.pop_back();
  if (b.size() >= 3 && b.compare(b.size() - 3, 3, "/v1") == 0) return b + "/chat/completions";
  return b + "/v1/chat/completions";
}

int remaining_ms(Clock::time_point deadline) {
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return ms <= 0 ? 0 : static_cast<int>(std::min<long long>(ms, 1 << 30));
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void timeout(double s, const char* what) {
  std::ostringstream m;
  m << "timeout after " << s << " s " << what;
  throw Error(m.str());
}

// Connects within the deadline to the first address that answers.
int connect_to(const Url& u, Clock::time_point deadline, double timeout_s) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (int rc = ::getaddrinfo(u.host.c_str(), u.port.c_str(), &hints, &res); rc != 0)
    throw Error("cannot resolve '" + u.host + "': " + gai_strerror(rc));
  std::string why = "no address";
  for (addrinfo* a = res; a; a = a->ai_next) {
    int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    int rc = ::connect(fd, a->ai_addr, a->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, remaining_ms(deadline));
      if (rc == 0) {
        ::close(fd);
        ::freeaddrinfo(res);
        timeout(timeout_s, "connecting");
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      rc = err == 0 ? 0 : -1;
      errno = err;
    }
    if (rc == 0) {
      ::freeaddrinfo(res);
      return fd;
    }
    why = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(res);
  throw Error("cannot connect to " + u.host + ":" + u.port + ": " + why);
}

// Decodes a chunked body; throws on a malformed one.
std::string dechunk(const std::string& in) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    auto eol = in.find("\r\n", pos);
    if (eol == std::string::npos) throw Error("malformed chunked answer");
    std::size_t n = 0;
    try {
      n = std::stoul(in.substr(pos, eol - pos), nullptr, 16);
    } catch (const std::exception&) {
      throw Error("malformed chunk size in the answer");
    }
    pos = eol + 2;
    if (n == 0) return out;
    if (pos + n > in.size()) throw Error("truncated chunked answer");
    out.append(in, pos, n);
    pos += n + 2;
  }
}

// The text of the first choice, without a Markdown fence some servers wrap JSON in.
std::string content_of(const std::string& body) {
  json j = json::parse(body, nullptr, false);
  if (j.is_discarded())
    throw Error("the server's answer is not JSON: '" + body.substr(0, 120) + "'");
  if (!j.is_object() || !j.contains("choices") || !j["choices"].is_array() || j["choices"].empty())
    throw Error("the server's answer has no choices[0]");
  const json& c = j["choices"][0];
  if (!c.is_object() || !c.contains("message") || !c["message"].is_object() ||
      !c["message"].contains("content") || !c["message"]["content"].is_string())
    throw Error("the server's answer has no choices[0].message.content string");
  std::string s = c["message"]["content"].get<std::string>();
  auto first = s.find('{');
  auto last = s.rfind('}');
  if (first == std::string::npos || last == std::string::npos || last < first)
    throw Error("choices[0].message.content holds no JSON object: '" + s.substr(0, 120) + "'");
  return s.substr(first, last - first + 1);
}

const char* kSystemPrompt =
    "You translate one chat said to an agent (a robot or a voxel-world assistant) into droidlet's "
    "logical form, a JSON object. dialogue_type is HUMAN_GIVE_COMMAND for a command (with an "
    "action_sequence of actions such as MOVE, BUILD, DESTROY, DIG, FILL, SPAWN, DANCE, GET, SCOUT, "
    "DROP, "
    "STOP, RESUME, UNDO), GET_MEMORY for a question about the world or the agent, PUT_MEMORY for a "
    "statement that names or tags something, GET_CAPABILITIES for a question about what the agent "
    "can "
    "do, and NOOP for anything else. Leaves that quote the chat hold the chat's own words as "
    "strings "
    "(\"obj_text\": \"red cube\"); fixed values are bare strings (\"SPEAKER_LOOK\"). Answer with "
    "the JSON "
    "object only.";

}  // namespace

std::pair<int, std::string> http_post_json(const std::string& url, const std::string& body,
                                           double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  Url u;
  try {
    u = parse_url(url);
  } catch (const std::invalid_argument& e) {
    throw Error(std::string("url ") + e.what());
  }
  Fd sock{connect_to(u, deadline, timeout_s)};
  std::string host = u.host.find(':') != std::string::npos ? "[" + u.host + "]" : u.host;
  std::string req =
      "POST " + (u.path.empty() ? std::string("/") : u.path) + " HTTP/1.1\r\nHost: " + host + ":" +
      u.port +
      "\r\nContent-Type: application/json\r\nAccept: application/json\r\nConnection: close\r\n"
      "Content-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  std::size_t sent = 0;
  while (sent < req.size()) {
    pollfd p{sock.fd, POLLOUT, 0};
    if (::poll(&p, 1, remaining_ms(deadline)) <= 0) timeout(timeout_s, "sending the request");
    ssize_t n = ::send(sock.fd, req.data() + sent, req.size() - sent, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw Error(std::string("sending the request failed: ") + std::strerror(errno));
    }
    sent += static_cast<std::size_t>(n);
  }
  // Read until the server closes (Connection: close) or the declared length has arrived.
  constexpr std::size_t kMaxAnswer = 4u << 20;
  std::string in;
  std::size_t header_end = std::string::npos, want = std::string::npos;
  char buf[8192];
  while (true) {
    if (header_end != std::string::npos && want != std::string::npos &&
        in.size() >= header_end + want)
      break;
    pollfd p{sock.fd, POLLIN, 0};
    int rc = ::poll(&p, 1, remaining_ms(deadline));
    if (rc == 0) timeout(timeout_s, "waiting for the answer");
    if (rc < 0) {
      if (errno == EINTR) continue;
      throw Error(std::string("waiting for the answer failed: ") + std::strerror(errno));
    }
    ssize_t n = ::recv(sock.fd, buf, sizeof buf, 0);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      throw Error(std::string("reading the answer failed: ") + std::strerror(errno));
    }
    if (n == 0) break;
    in.append(buf, static_cast<std::size_t>(n));
    if (in.size() > kMaxAnswer) throw Error("the answer is larger than 4 MB");
    if (header_end == std::string::npos) {
      auto e = in.find("\r\n\r\n");
      if (e != std::string::npos) {
        header_end = e + 4;
        std::string head = in.substr(0, e);
        std::string lower;
        for (char c : head)
          lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
        auto cl = lower.find("\r\ncontent-length:");
        if (cl != std::string::npos) want = std::strtoul(lower.c_str() + cl + 17, nullptr, 10);
      }
    }
  }
  if (header_end == std::string::npos)
    throw Error("the server closed the connection without an HTTP answer");
  std::string head = in.substr(0, header_end);
  if (head.rfind("HTTP/1.", 0) != 0 || head.size() < 12)
    throw Error("not an HTTP answer: '" + head.substr(0, 40) + "'");
  int status = std::atoi(head.c_str() + 9);
  std::string payload = in.substr(header_end);
  std::string lower;
  for (char c : head)
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (lower.find("transfer-encoding: chunked") != std::string::npos)
    payload = dechunk(payload);
  else if (want != std::string::npos && payload.size() < want)
    throw Error("the answer was cut short");
  else if (want != std::string::npos)
    payload.resize(want);
  return {status, payload};
}

json compact_dsl_schema() {
  // The top of droidlet's grammar: which dialogue types and action types exist and which keys an
  // action has; the parts below (filters, locations) are left open for the server to fill.
  static const json kSchema = json::parse(R"({
    "type": "object",
    "required": ["dialogue_type"],
    "properties": {
      "dialogue_type": {"enum": ["HUMAN_GIVE_COMMAND", "GET_MEMORY", "PUT_MEMORY", "GET_CAPABILITIES", "NOOP"]},
      "action_sequence": {
        "type": "array", "minItems": 1,
        "items": {
          "type": "object", "required": ["action_type"],
          "properties": {
            "action_type": {"enum": ["MOVE", "BUILD", "DESTROY", "DIG", "FILL", "SPAWN", "DANCE", "GET", "SCOUT",
                                     "DROP", "STOP", "RESUME", "UNDO", "FREEBUILD", "OTHERACTION"]},
            "reference_object": {"type": "object"}, "location": {"type": "object"},
            "schematic": {"type": "object"}, "receiver": {"type": "object"},
            "stop_condition": {"type": "object"}, "remove_condition": {"type": "object"},
            "repeat": {"type": "object"}, "dance_type": {"type": "object"},
            "target_action_type": {"type": "string"}, "replace": {"type": "boolean"}
          }
        }
      },
      "filters": {"type": "object"},
      "upsert": {"type": "object"},
      "action_type": {"type": "string"}
    }
  })");
  return kSchema;
}

json bundle_dsl_schema(const std::string& dir) {
  // File → prefix of its definitions in the bundle; the root keeps its own names.
  const std::vector<std::pair<std::string, std::string>> files = {
      {"grammar_spec.schema.json", ""},
      {"action_dict_components.schema.json", "components."},
      {"filters.schema.json", "filters."},
      {"other_dialogue.schema.json", "other."},
      {"string_span.schema.json", "span."}};
  auto prefix_of = [&](const std::string& file) -> std::string {
    std::string f =
        file == "span.schema.json" ? "string_span.schema.json" : file;  // the span files' shared id
    for (const auto& [name, p] : files)
      if (name == f) return p;
    throw ParseError("bundle_dsl_schema: a reference to '" + file +
                     "', which is not one of droidlet's schema files");
  };
  std::function<void(json&, const std::string&)> rewrite = [&](json& v, const std::string& own) {
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (it.key() == "$ref" && it.value().is_string()) {
          std::string ref = it.value().get<std::string>();
          auto hash = ref.find('#');
          std::string file = hash == std::string::npos ? ref : ref.substr(0, hash);
          std::string pointer = hash == std::string::npos ? "" : ref.substr(hash + 1);
          std::string p = file.empty() ? own : prefix_of(file);
          const std::string defs = "/definitions/";
          if (pointer.rfind(defs, 0) == 0)
            it.value() = "#/definitions/" + p + pointer.substr(defs.size());
          else if (pointer.empty() || pointer == "/")
            it.value() = p.empty() ? "#" : "#/definitions/" + p + "_root";
        } else {
          rewrite(it.value(), own);
        }
      }
    } else if (v.is_array()) {
      for (auto& x : v) rewrite(x, own);
    }
  };
  json root;
  json definitions = json::object();
  for (const auto& [name, p] : files) {
    std::filesystem::path path = std::filesystem::path(dir) / name;
    std::ifstream in(path);
    if (!in)
      throw NotFoundError("DSL schema file '" + path.string() +
                          "' cannot be opened (set DROIDLET_DSL_SCHEMA_DIR)");
    json j = json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw ParseError(path.string() + ": invalid JSON");
    rewrite(j, p);
    json defs = j.contains("definitions") ? j["definitions"] : json::object();
    j.erase("definitions");
    j.erase("$id");
    j.erase("$schema");
    for (auto it = defs.begin(); it != defs.end(); ++it) definitions[p + it.key()] = it.value();
    if (p.empty())
      root = j;
    else if (j.contains("type") || j.contains("oneOf") || j.contains("anyOf") ||
             j.contains("properties"))
      definitions[p + "_root"] = j;
  }
  // droidlet's files refer locally to a few definitions that live in another file (components'
  // value_extractor is in filters, other_dialogue's replace in grammar_spec): point those at the
  // file that has them, in the order of `files`.
  std::function<void(json&)> relink = [&](json& v) {
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (it.key() == "$ref" && it.value().is_string()) {
          const std::string ref = it.value().get<std::string>();
          const std::string head = "#/definitions/";
          if (ref.rfind(head, 0) != 0 || definitions.contains(ref.substr(head.size()))) continue;
          std::string name = ref.substr(head.size());
          for (const auto& [file, p] : files)
            if (!p.empty() && name.rfind(p, 0) == 0) name = name.substr(p.size());
          for (const auto& [file, p] : files)
            if (definitions.contains(p + name)) {
              it.value() = head + p + name;
              break;
            }
        } else {
          relink(it.value());
        }
      }
    } else if (v.is_array()) {
      for (auto& x : v) relink(x);
    }
  };
  relink(root);
  relink(definitions);
  root["definitions"] = definitions;
  return root;
}

void LlmParser::Config::load(ConfigReader& r) {
  r.get("url", url)
      .get("model", model)
      .get("timeout_s", timeout_s)
      .get("schema", schema)
      .get("temperature", temperature);
  try {
    (void)parse_url(url);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(json_path(r.path(), "url"), e.what());
  }
  if (!(timeout_s > 0)) throw ConfigError(json_path(r.path(), "timeout_s"), "must be positive");
  if (schema != "auto" && schema != "droidlet" && schema != "compact")
    throw ConfigError(json_path(r.path(), "schema"),
                      "'" + schema + "': expected auto, droidlet or compact");
}

namespace {
json pick_schema(const std::string& which) {
  const char* dir = std::getenv("DROIDLET_DSL_SCHEMA_DIR");
  if (which == "compact") return compact_dsl_schema();
  if (which == "droidlet") {
    if (!dir || !*dir)
      throw ConfigError("schema",
                        "'droidlet' needs DROIDLET_DSL_SCHEMA_DIR (droidlet's schema files)");
    return bundle_dsl_schema(dir);
  }
  return dir && *dir ? bundle_dsl_schema(dir) : compact_dsl_schema();
}
}  // namespace

LlmParser::LlmParser(Config config, std::unique_ptr<SemanticParser> fallback)
    : config_(std::move(config)),
      fallback_(fallback ? std::move(fallback) : make_default_parser()),
      schema_(pick_schema(config_.schema)) {
  try {
    (void)parse_url(config_.url);  // a bad address is an error before the first chat
  } catch (const std::invalid_argument& e) {
    throw ConfigError("url", e.what());
  }
}

LlmParser::LlmParser(const ComponentArgs&, Config config) : LlmParser(std::move(config), nullptr) {}

LlmParser::~LlmParser() = default;

LlmParser::Stats LlmParser::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

json LlmParser::ask(const ParseRequest& request) {
  json messages = json::array();
  messages.push_back({{"role", "system"}, {"content", kSystemPrompt}});
  for (const auto& h : request.history) messages.push_back({{"role", "user"}, {"content", h}});
  messages.push_back({{"role", "user"}, {"content", request.text}});
  json body = {{"model", config_.model},
               {"messages", messages},
               {"temperature", config_.temperature},
               {"stream", false},
               {"response_format",
                {{"type", "json_schema"},
                 {"json_schema",
                  {{"name", "droidlet_logical_form"}, {"strict", false}, {"schema", schema_}}}}}};
  auto [status, answer] = http_post_json(endpoint(config_.url), body.dump(), config_.timeout_s);
  if (status != 200)
    throw Error("the server answered HTTP " + std::to_string(status) + ": '" +
                answer.substr(0, 120) + "'");
  json lf = json::parse(content_of(answer), nullptr, false);
  if (lf.is_discarded() || !lf.is_object())
    throw Error("the server's logical form is not a JSON object");
  if (auto bad = check_logical_form(lf); !bad.empty())
    throw Error("the server's logical form was rejected: " + bad);
  try {
    (void)dsl::parse_logical_form(lf);
  } catch (const Error& e) {
    throw Error(std::string("the typed reader rejected the server's logical form: ") + e.what());
  }
  if (lf.value("dialogue_type", "") == "NOOP") throw Error("the server gave NOOP");
  return lf;
}

json LlmParser::on_parse(const ParseRequest& request) {
  try {
    json lf = ask(request);
    std::lock_guard lock(mutex_);
    ++stats_.answered;
    return lf;
  } catch (const std::exception& e) {
    {
      std::lock_guard lock(mutex_);
      ++stats_.fell_back;
      stats_.last_error = e.what();
    }
    Logger("nlu.llm").info("falling back to nlu/default: {}", e.what());
    return fallback_->parse(request);
  }
}

std::optional<Reading> LlmParser::on_best_reading(const ParseRequest& request) {
  return fallback_->best_reading(request);
}

void register_llm_components(ComponentRegistry& registry) {
  registry.of<SemanticParser>("semantic parser")
      .add<LlmParser>("nlu/llm",
                      "a local OpenAI-compatible server asked for the logical form with the DSL's "
                      "JSON schema, checked by "
                      "the typed reader; nlu/default on error or timeout",
                      {"learned"});
}

}  // namespace droidlet::nlu
