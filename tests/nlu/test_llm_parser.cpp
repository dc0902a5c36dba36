// nlu/llm against a stand-in OpenAI-compatible server that this test starts on loopback: good
// answers are used, and every failure (malformed reply, rejected form, HTTP error, timeout, no
// server) falls back to nlu/default.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/nlu/llm_parser.hpp"

using namespace droidlet;
using namespace droidlet::nlu;
using nlohmann::json;

namespace {

// One-connection-at-a-time HTTP server on 127.0.0.1 with a scripted answer per request; records
// the request bodies. `reply` returns the whole HTTP answer, or "" to say nothing (a hang).
class StandInServer {
 public:
  explicit StandInServer(std::function<std::string(const std::string& body)> reply)
      : reply_(std::move(reply)) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    REQUIRE(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(fd_, 8) == 0);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~StandInServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  std::vector<std::string> bodies() {
    std::lock_guard lock(mutex_);
    return bodies_;
  }

 private:
  void serve() {
    // Bounded: polls with a short timeout so the destructor's stop ends the loop.
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) continue;
      std::string in;
      char buf[4096];
      std::size_t want = std::string::npos, head = std::string::npos;
      while (!stop_) {
        pollfd q{c, POLLIN, 0};
        if (::poll(&q, 1, 20) <= 0) continue;
        ssize_t n = ::recv(c, buf, sizeof buf, 0);
        if (n <= 0) break;
        in.append(buf, static_cast<std::size_t>(n));
        if (head == std::string::npos && (head = in.find("\r\n\r\n")) != std::string::npos) {
          auto cl = in.find("Content-Length: ");
          want = cl == std::string::npos ? 0 : std::stoul(in.substr(cl + 16));
          head += 4;
        }
        if (head != std::string::npos && in.size() >= head + want) break;
      }
      std::string body = head == std::string::npos ? "" : in.substr(head);
      {
        std::lock_guard lock(mutex_);
        bodies_.push_back(body);
      }
      std::string answer = reply_(body);
      if (answer.empty()) {  // hang until the client gives up (or the test ends)
        while (!stop_) {
          pollfd q{c, POLLIN, 0};
          if (::poll(&q, 1, 20) > 0 && ::recv(c, buf, sizeof buf, 0) <= 0) break;
        }
      } else {
        ::send(c, answer.data(), answer.size(), MSG_NOSIGNAL);
      }
      ::close(c);
    }
  }
  std::function<std::string(const std::string&)> reply_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> bodies_;
};

std::string http(int status, const std::string& body, bool chunked = false) {
  std::string h = "HTTP/1.1 " + std::to_string(status) +
                  " X\r\nContent-Type: application/json\r\nConnection: close\r\n";
  if (!chunked) return h + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  char size[32];
  std::snprintf(size, sizeof size, "%zx", body.size());
  return h + "Transfer-Encoding: chunked\r\n\r\n" + size + "\r\n" + body + "\r\n0\r\n\r\n";
}

std::string completion(const json& content) {
  json c = content.is_string() ? content : json(content.dump());
  return json{{"id", "x"},
              {"object", "chat.completion"},
              {"choices", {{{"index", 0}, {"message", {{"role", "assistant"}, {"content", c}}}}}}}
      .dump();
}

const json kDestroy = {
    {"dialogue_type", "HUMAN_GIVE_COMMAND"},
    {"action_sequence",
     {{{"action_type", "DESTROY"},
       {"reference_object",
        {{"filters", {{"triples", {{{"pred_text", "has_name"}, {"obj_text", "wall"}}}}}}}}}}}};

LlmParser::Config config_for(const StandInServer& s, double timeout = 2.0) {
  LlmParser::Config c;
  c.url = s.url();
  c.model = "stand-in";
  c.timeout_s = timeout;
  c.schema = "compact";
  return c;
}

// A chat that nlu/default answers with a command, so a fallback is visible in the form.
const char* kKnown = "move forward";

}  // namespace

TEST_CASE("nlu/llm uses the server's form and asks with the schema as response format",
          "[nlu][llm]") {
  StandInServer server([](const std::string&) { return http(200, completion(kDestroy)); });
  LlmParser p(config_for(server));
  json lf = p.parse("flatten that wall for me");
  REQUIRE(lf == kDestroy);
  REQUIRE(p.stats().answered == 1);
  REQUIRE(p.stats().fell_back == 0);
  auto bodies = server.bodies();
  REQUIRE(bodies.size() == 1);
  json req = json::parse(bodies[0]);
  REQUIRE(req["model"] == "stand-in");
  REQUIRE(req["response_format"]["type"] == "json_schema");
  REQUIRE(req["response_format"]["json_schema"]["schema"] == compact_dsl_schema());
  REQUIRE(req["messages"].back()["content"] == "flatten that wall for me");
  REQUIRE(req["messages"].front()["role"] == "system");
}

TEST_CASE("nlu/llm reads a chunked answer and a fenced JSON content", "[nlu][llm]") {
  StandInServer server([](const std::string&) {
    return http(200, completion(std::string("```json\n") + kDestroy.dump() + "\n```"), true);
  });
  LlmParser p(config_for(server));
  REQUIRE(p.parse("flatten that wall") == kDestroy);
}

TEST_CASE("nlu/llm falls back to nlu/default on every kind of bad answer", "[nlu][llm]") {
  const json fallback = make_default_parser()->parse(kKnown);
  REQUIRE(fallback.value("dialogue_type", "") == "HUMAN_GIVE_COMMAND");
  struct Case {
    const char* name;
    std::string answer;
    const char* error;
  };
  const std::vector<Case> cases = {
      {"HTTP error", http(500, "{\"error\": \"model not loaded\"}"), "HTTP 500"},
      {"body is not JSON", http(200, "<html>oops</html>"), "not JSON"},
      {"no choices", http(200, "{\"choices\": []}"), "choices[0]"},
      {"content without JSON", http(200, completion(std::string("I cannot help with that"))),
       "no JSON object"},
      {"content is truncated JSON",
       http(200, completion(std::string("{\"dialogue_type\": \"HUMAN_GIVE"))), "no JSON object"},
      {"unknown dialogue type", http(200, completion(json{{"dialogue_type", "DO_STUFF"}})),
       "rejected"},
      {"action the typed reader refuses",
       http(200, completion(json{{"dialogue_type", "HUMAN_GIVE_COMMAND"},
                                 {"action_sequence",
                                  {{{"action_type", "MOVE"}, {"location", {{"bogus", 1}}}}}}})),
       "rejected"},
      {"NOOP", http(200, completion(json{{"dialogue_type", "NOOP"}})), "NOOP"},
      {"not HTTP", "garbage\r\n\r\n", "not an HTTP answer"},
      {"cut short", "HTTP/1.1 200 OK\r\nContent-Length: 500\r\n\r\n{\"choices\"", "cut short"},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.name) {
      StandInServer server([&](const std::string&) { return c.answer; });
      LlmParser p(config_for(server));
      REQUIRE(p.parse(kKnown) == fallback);
      REQUIRE(p.stats().fell_back == 1);
      REQUIRE(p.stats().answered == 0);
      REQUIRE_THAT(p.stats().last_error, Catch::Contains(c.error));
    }
  }
}

TEST_CASE("nlu/llm gives up after its timeout and answers with nlu/default", "[nlu][llm]") {
  StandInServer server([](const std::string&) { return std::string(); });  // never answers
  LlmParser p(config_for(server, 0.3));
  auto t0 = std::chrono::steady_clock::now();
  json lf = p.parse(kKnown);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(lf == make_default_parser()->parse(kKnown));
  REQUIRE_THAT(p.stats().last_error, Catch::Contains("timeout after 0.3 s"));
  REQUIRE(s < 5.0);  // bounded: the deadline ended the wait, not the server
}

TEST_CASE("nlu/llm without a server falls back at once", "[nlu][llm]") {
  int port = 0;
  {
    StandInServer server([](const std::string&) { return std::string("x"); });
    port = std::stoi(server.url().substr(server.url().rfind(':') + 1));
  }  // closed: nothing listens on the port now
  LlmParser::Config c;
  c.url = "http://127.0.0.1:" + std::to_string(port);
  c.schema = "compact";
  c.timeout_s = 2;
  LlmParser p(c);
  REQUIRE(p.parse(kKnown) == make_default_parser()->parse(kKnown));
  REQUIRE_THAT(p.stats().last_error, Catch::Contains("cannot connect"));
}

TEST_CASE("nlu/llm config errors name the key", "[nlu][llm]") {
  auto load = [](const json& j) { return load_config<LlmParser::Config>(j, "parser.config"); };
  REQUIRE_THROWS_WITH(load({{"url", "https://x"}}),
                      Catch::Contains("parser.config.url") && Catch::Contains("https"));
  REQUIRE_THROWS_WITH(load({{"timeout_s", 0}}), Catch::Contains("parser.config.timeout_s"));
  REQUIRE_THROWS_WITH(load({{"schema", "big"}}), Catch::Contains("parser.config.schema"));
  REQUIRE_THROWS_WITH(load({{"modle", "x"}}), Catch::Contains("modle"));
}

TEST_CASE("droidlet's schema files bundle into one self-contained schema", "[nlu][llm]") {
  const char* dir = std::getenv("DROIDLET_DSL_SCHEMA_DIR");
  if (!dir || !*dir)
    FAIL(
        "DROIDLET_DSL_SCHEMA_DIR is not set: point it at droidlet's dsl-schema directory "
        "(./droidlet test sets it)");
  json s = bundle_dsl_schema(dir);
  REQUIRE(s.contains("definitions"));
  // Every reference points into the bundle's own definitions.
  std::function<void(const json&)> check = [&](const json& v) {
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (it.key() == "$ref") {
          std::string ref = it.value();
          INFO(ref);
          REQUIRE(ref.rfind("#/definitions/", 0) == 0);
          REQUIRE(s["definitions"].contains(ref.substr(14)));
        } else {
          check(it.value());
        }
      }
    } else if (v.is_array()) {
      for (const auto& x : v) check(x);
    }
  };
  check(s);
  REQUIRE(s["definitions"].contains("filters.filters"));
  REQUIRE_THROWS_WITH(bundle_dsl_schema("no/such/dir"),
                      Catch::Contains("grammar_spec.schema.json"));
}
