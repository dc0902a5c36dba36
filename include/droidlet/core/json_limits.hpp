#pragma once
/// @file Reading JSON that comes from outside the process (requests, messages, scenario and
/// config files, datasets) with bounded nesting and size, so that one hostile document cannot
/// overflow the stack of the recursive code that later walks, copies or prints it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace droidlet {

/// Arrays and objects nested deeper than this are refused by default: droidlet's deepest
/// logical forms nest about 20 levels, and 64 keeps every recursive walk far from the stack's end.
inline constexpr std::size_t kMaxJsonDepth = 64;
/// Texts longer than this (bytes) are refused by default before parsing.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{64} << 20;

/// Longest chat (bytes) the controller parses; longer ones get a polite refusal.
inline constexpr std::size_t kMaxChatBytes = 2000;

/// Bounds for one read of untrusted JSON.
struct JsonLimits {
  std::size_t max_depth = kMaxJsonDepth;  ///< deepest nesting of arrays and objects accepted
  std::size_t max_bytes = kMaxJsonBytes;  ///< longest text accepted
  bool reject_subnormal = true;           ///< refuse numbers like 1e-310 (no real value is that small)
};

/// Parses `text` within `limits`. Throws ParseError "`what`: reason" naming the JSON path or
/// byte where reading stopped: invalid JSON or UTF-8, nesting too deep, text too long, a number
/// outside double's range (1e400) or subnormal.
nlohmann::json parse_json(std::string_view text, const std::string& what, const JsonLimits& limits = {});

/// Like parse_json, but answers std::nullopt and sets `error` instead of throwing.
std::optional<nlohmann::json> try_parse_json(std::string_view text, std::string& error, const JsonLimits& limits = {});

/// Reads and parses a whole file; throws ConfigError (path "") naming the file and the reason.
nlohmann::json read_json_file(const std::filesystem::path& file, const JsonLimits& limits = {});

/// The JSON path ("a.b[3]") of the first array or object nested deeper than `max_depth` inside an
/// already parsed value, or std::nullopt; walks iteratively, so any depth is safe to check.
std::optional<std::string> find_too_deep(const nlohmann::json& value, std::size_t max_depth = kMaxJsonDepth);

/// Throws ParseError naming `path` + the inner path when `value` nests deeper than `max_depth`;
/// for values built in memory (Python, DDS) that did not pass through parse_json.
void check_json_depth(const nlohmann::json& value, const std::string& path, std::size_t max_depth = kMaxJsonDepth);

/// An integer in [lo, hi] read from `v` (an integer, or a float with no fraction); ConfigError
/// naming `path` otherwise, so 2^31 never wraps into an int.
std::int64_t json_int_in(const nlohmann::json& v, const std::string& path, std::int64_t lo, std::int64_t hi);

/// A finite number in [lo, hi] read from `v`; ConfigError naming `path` otherwise.
double json_number_in(const nlohmann::json& v, const std::string& path, double lo, double hi);

/// `text` with every invalid UTF-8 sequence replaced by U+FFFD, so it can be dumped as JSON.
std::string repair_utf8(std::string_view text);

/// True when `text` is valid UTF-8.
bool is_valid_utf8(std::string_view text);

/// The first line of an error message, cut at `max_chars` bytes (on a UTF-8 boundary): what a
/// user hears in chat, while the whole text (a Python traceback, say) goes to the log.
std::string spoken_reason(std::string_view message, std::size_t max_chars = 160);

}  // namespace droidlet
