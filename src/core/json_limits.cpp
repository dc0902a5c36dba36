// Bounded JSON reading: a SAX front end over nlohmann's DOM builder that counts nesting, keeps
// the path of the value being read (only ever max_depth entries) and refuses numbers no real
// document holds, so the trees handed on are safe for every recursive walk after them.
#include "droidlet/core/json_limits.hpp"

#include <cfloat>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "core/utf8.hpp"

namespace droidlet {

using nlohmann::json;

namespace {

// "[i]" (built by appending: GCC 12 warns falsely about "[" + std::to_string(i) + "]").
std::string index_segment(std::size_t i) {
  std::string seg(1, '[');
  seg += std::to_string(i);
  seg += ']';
  return seg;
}

// Joins path segments ("key" or "[i]"); a path through dozens of levels keeps its first four and
// last two segments, so an error about nesting stays one readable line.
std::string join_path(const std::vector<std::string>& segments) {
  auto add = [](std::string& p, const std::string& seg) {
    if (seg.empty() || seg[0] == '[') p += seg;
    else p = p.empty() ? seg : p + "." + seg;
  };
  std::string p;
  const std::size_t n = segments.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (n > 8 && i == 4) {
      p += " ... (";
      p += std::to_string(n - 6);
      p += " more levels) ... ";
      i = n - 3;
      continue;
    }
    if (n > 8 && i == n - 2 && segments[i][0] != '[') {
      p += segments[i];  // right after the elision: no leading dot
      continue;
    }
    add(p, segments[i]);
  }
  return p;
}

class BoundedSax {
 public:
  BoundedSax(json& out, const JsonLimits& limits) : dom_(out, false), limits_(limits) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(json::number_float_t v, const json::string_t& text) {
    if (!value()) return false;
    if (!std::isfinite(v)) return fail("number " + text + " is outside the range of a double");
    if (limits_.reject_subnormal && v != 0 && std::fabs(v) < DBL_MIN)
      return fail("number " + text + " is too close to zero (subnormal)");
    return dom_.number_float(v, text);
  }
  bool string(json::string_t& v) { return value() && dom_.string(v); }
  bool binary(json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool key(json::string_t& k) {
    frames_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() {
    frames_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_array() {
    frames_.pop_back();
    return dom_.end_array();
  }
  template <class Exception>
  bool parse_error(std::size_t byte, const std::string&, const Exception& e) {
    if (error_.empty()) {
      std::string what = e.what();
      // nlohmann's text is "[json.exception.parse_error.101] parse error at line 1, column 3: ..."
      if (auto close = what.find("] "); what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
        what = what.substr(close + 2);
      error_ = "at byte " + std::to_string(byte) + ": " + what;
      if (const std::string at = where(); !at.empty()) error_ += " (in " + at + ")";
    }
    return false;
  }

  const std::string& error() const { return error_; }

 private:
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().count;
    return true;
  }
  bool open(bool array) {
    value();
    if (frames_.size() >= limits_.max_depth)
      return fail("nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    frames_.push_back({array, 0, {}});
    return true;
  }
  bool fail(const std::string& message) {
    const std::string at = where();
    error_ = (at.empty() ? std::string() : at + ": ") + message;
    return false;
  }
  std::string where() const {
    std::vector<std::string> segments;
    for (const auto& f : frames_) {
      if (f.array) {
        if (f.count > 0) segments.push_back(index_segment(f.count - 1));
      } else if (!f.key.empty()) {
        segments.push_back(f.key);
      }
    }
    return join_path(segments);
  }

  struct Frame {
    bool array;
    std::size_t count;
    std::string key;
  };
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  const JsonLimits& limits_;
  std::vector<Frame> frames_;
  std::string error_;
};

}  // namespace

std::optional<json> try_parse_json(std::string_view text, std::string& error, const JsonLimits& limits) {
  error.clear();
  if (text.size() > limits.max_bytes) {
    error = std::to_string(text.size()) + " bytes; at most " + std::to_string(limits.max_bytes) + " are read";
    return std::nullopt;
  }
  json out;
  BoundedSax sax(out, limits);
  bool ok = false;
  try {
    ok = json::sax_parse(text.begin(), text.end(), &sax);
  } catch (const json::exception& e) {  // nothing in nlohmann throws here with a SAX, but be sure
    error = e.what();
    return std::nullopt;
  }
  if (!ok) {
    error = sax.error().empty() ? "invalid JSON" : sax.error();
    return std::nullopt;
  }
  return out;
}

json parse_json(std::string_view text, const std::string& what, const JsonLimits& limits) {
  std::string error;
  auto j = try_parse_json(text, error, limits);
  if (!j) throw ParseError((what.empty() ? std::string() : what + ": ") + error);
  return std::move(*j);
}

json read_json_file(const std::filesystem::path& file, const JsonLimits& limits) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError("", "cannot read " + file.string());
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > limits.max_bytes)
    throw ConfigError("", file.filename().string() + ": " + std::to_string(size) + " bytes; at most " +
                              std::to_string(limits.max_bytes) + " are read");
  std::ostringstream text;
  text << in.rdbuf();
  std::string error;
  auto j = try_parse_json(text.str(), error, limits);
  if (!j) throw ConfigError("", "invalid JSON in " + file.filename().string() + ": " + error);
  return std::move(*j);
}

std::optional<std::string> find_too_deep(const json& value, std::size_t max_depth) {
  // Depth-first with an explicit stack of (container, next child); the stack never grows past
  // max_depth + 1 entries because the walk stops at the first container that is too deep.
  struct Item {
    const json* node;
    std::size_t next;
    json::const_iterator it;
  };
  if (!value.is_structured()) return std::nullopt;
  if (max_depth == 0) return std::string();
  std::vector<Item> stack{{&value, 0, value.cbegin()}};
  auto path = [&] {
    std::vector<std::string> segments;
    for (std::size_t d = 0; d + 1 < stack.size(); ++d) {
      const Item& parent = stack[d];
      if (parent.node->is_array())
        segments.push_back(index_segment(parent.next - 1));
      else
        segments.push_back(std::prev(parent.it).key());
    }
    return join_path(segments);
  };
  while (!stack.empty()) {
    Item& top = stack.back();
    if (top.it == top.node->cend()) {
      stack.pop_back();
      continue;
    }
    const json& child = *top.it;
    ++top.it;
    ++top.next;
    if (!child.is_structured()) continue;
    stack.push_back({&child, 0, child.cbegin()});
    if (stack.size() > max_depth) return path();
  }
  return std::nullopt;
}

void check_json_depth(const json& value, const std::string& path, std::size_t max_depth) {
  if (auto at = find_too_deep(value, max_depth)) {
    std::string p = path;
    if (!at->empty()) p = p.empty() ? *at : ((*at)[0] == '[' ? p + *at : p + "." + *at);
    throw ParseError((p.empty() ? std::string() : p + ": ") + "nested deeper than " + std::to_string(max_depth) +
                     " levels");
  }
}

std::int64_t json_int_in(const json& v, const std::string& path, std::int64_t lo, std::int64_t hi) {
  const std::string range = " (" + std::to_string(lo) + " ... " + std::to_string(hi) + ")";
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (hi < 0 || u > static_cast<std::uint64_t>(hi))
      throw ConfigError(path, "integer " + std::to_string(u) + " is out of range" + range);
    return static_cast<std::int64_t>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if (i < lo || i > hi) throw ConfigError(path, "integer " + std::to_string(i) + " is out of range" + range);
    return i;
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::floor(d) != d) throw ConfigError(path, "expected integer, got " + v.dump());
    if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
      throw ConfigError(path, "integer " + v.dump() + " is out of range" + range);
    return static_cast<std::int64_t>(d);
  }
  throw ConfigError(path, "expected integer, got " + json_type_name(v));
}

double json_number_in(const json& v, const std::string& path, double lo, double hi) {
  if (!v.is_number()) throw ConfigError(path, "expected a number, got " + json_type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d) || d < lo || d > hi)
    throw ConfigError(path, "number " + v.dump() + " is out of range (" + json(lo).dump() + " ... " + json(hi).dump() + ")");
  return d;
}

namespace {
// Length of the valid UTF-8 sequence at `i`, or 0.
std::size_t utf8_len(std::string_view s, std::size_t i) {
  const droidlet::detail::Utf8Char c = droidlet::detail::decode_utf8(s, i);
  return c.cp == droidlet::detail::kInvalidCodePoint ? 0 : c.len;
}
}  // namespace

bool is_valid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_len(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string repair_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_len(text, i);
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

std::string spoken_reason(std::string_view message, std::size_t max_chars) {
  std::string_view first = message.substr(0, message.find('\n'));
  while (!first.empty() && (first.back() == ' ' || first.back() == '\r')) first.remove_suffix(1);
  if (first.size() <= max_chars) return repair_utf8(first);
  std::size_t cut = max_chars;
  while (cut > 0 && (static_cast<unsigned char>(first[cut]) & 0xC0) == 0x80) --cut;
  return repair_utf8(first.substr(0, cut)) + "...";
}

}  // namespace droidlet
