#pragma once
/// @file nlu/llm (optional component droidlet::llm, off by default): a semantic parser that asks
/// a local OpenAI-compatible server (llama.cpp server, vLLM, Ollama) for droidlet's logical form,
/// with the DSL's JSON schema as the response format; checks the answer with the typed DSL reader
/// and falls back to nlu/default on any error, timeout or rejected form.

#include <cstdint>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "droidlet/nlu/semantic_parser.hpp"

namespace droidlet {
class ConfigReader;
}

namespace droidlet::nlu {

/// The LLM parser ("nlu/llm").
class LlmParser final : public SemanticParser {
 public:
  /// Options.
  struct Config {
    /// The server's base address (http only; "/v1/chat/completions" is appended, or
    /// "/chat/completions" when it already ends in "/v1").
    std::string url = "http://127.0.0.1:8080";
    std::string model = "default";  ///< the "model" field of the request
    double timeout_s = 10;          ///< connect + answer, after which nlu/default answers
    /// "auto": droidlet's schema from $DROIDLET_DSL_SCHEMA_DIR when set, else the compact one in
    /// the library; "droidlet" (the directory must be set) or "compact".
    std::string schema = "auto";
    double temperature = 0;  ///< sampling temperature asked for (0: the most likely form)
    /// Reads the fields above; ConfigError naming the path for a bad url, timeout or schema.
    void load(ConfigReader& r);
  };

  /// What the parser did so far (for tests, logs and `droidlet parse`).
  struct Stats {
    std::uint64_t answered = 0;   ///< chats the server's form was used for
    std::uint64_t fell_back = 0;  ///< chats nlu/default answered instead
    std::string last_error;       ///< why the last fallback happened ("timeout after 2 s", ...)
  };

  /// A parser over the server in `config`, falling back to `fallback` (nlu/default when null).
  explicit LlmParser(Config config, std::unique_ptr<SemanticParser> fallback = nullptr);
  /// Registry constructor (the fallback is nlu/default).
  LlmParser(const ComponentArgs& args, Config config);
  ~LlmParser() override;

  /// Counters and the last error, copied under the parser's lock.
  Stats stats() const;
  /// The JSON schema sent as the response format.
  const nlohmann::json& schema() const noexcept { return schema_; }

 protected:
  nlohmann::json on_parse(const ParseRequest& request) override;
  std::optional<Reading> on_best_reading(const ParseRequest& request) override;

 private:
  nlohmann::json ask(const ParseRequest& request);  // throws on any failure, with the reason
  Config config_;
  std::unique_ptr<SemanticParser> fallback_;
  nlohmann::json schema_;
  mutable std::mutex mutex_;
  Stats stats_;
};

/// droidlet's DSL schema files in `dir` (grammar_spec.schema.json and the files it refers to,
/// with string_span for the leaves) bundled into one self-contained schema whose cross-file
/// references point into its own definitions, as OpenAI-compatible servers need.
/// NotFoundError / ParseError naming the file.
nlohmann::json bundle_dsl_schema(const std::string& dir);

/// A compact schema of the logical form's top (dialogue types, action types, the common keys)
/// kept in the library for when droidlet's schema files are not at hand.
nlohmann::json compact_dsl_schema();

/// One HTTP/1.1 POST of a JSON body to `url` (http://host:port/path) over a plain socket, within
/// `timeout_s`; returns {status, body}. Throws droidlet::Error naming what failed (connection,
/// timeout, malformed answer). Exposed for the parser's tests.
std::pair<int, std::string> http_post_json(const std::string& url, const std::string& body,
                                           double timeout_s);

/// Registers "nlu/llm".
void register_llm_components(ComponentRegistry& registry);

}  // namespace droidlet::nlu
