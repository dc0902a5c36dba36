#pragma once
/// @file Strict reading of JSON configuration: unknown keys and wrong types are errors that name
/// the JSON path (`perception[1].config.threshold`), as the design asks of every config.

#include <nlohmann/json.hpp>

#include <limits>
#include <set>
#include <string>
#include <vector>

#include "droidlet/core/error.hpp"

namespace droidlet {

/// `base.key`, or `key` when base is empty: how JSON paths are spelled in errors.
std::string json_path(const std::string& base, const std::string& key);
/// `base[index]`.
std::string json_path(const std::string& base, std::size_t index);
/// The JSON type name of a value ("object", "number", ...), for messages.
std::string json_type_name(const nlohmann::json& value);

namespace detail {
/// Throws ConfigError naming `path` unless `v` is a whole number in [min, max] (integers, or
/// floats with no fraction such as 3.0); out of range names the range instead of wrapping.
void check_json_integer(const nlohmann::json& v, const std::string& path, long long min, unsigned long long max);
/// The JSON type a C++ type is read from, for "expected X" messages; throws on mismatch.
template <class T>
void check_json_type(const nlohmann::json& v, const std::string& path);
}  // namespace detail

/// Reads one JSON object field by field and then rejects keys nobody asked for. In describe
/// mode it reads nothing and records each field's default instead, so one `load` function per
/// Config struct gives both parsing and the default config shown by `registry.describe()`.
class ConfigReader {
 public:
  /// Reads `object` (null counts as {}) found at JSON path `path`; throws ConfigError if it is
  /// not an object.
  ConfigReader(const nlohmann::json& object, std::string path);
  /// A reader that records defaults instead of reading (see describe_config()).
  static ConfigReader describing();

  /// Reads optional `key` into `out` (left unchanged when absent); wrong type → ConfigError.
  template <class T>
  ConfigReader& get(const std::string& key, T& out) {
    if (describe_) {
      described_[key] = nlohmann::json(out);
      return *this;
    }
    if (const nlohmann::json* v = take(key)) out = convert<T>(*v, json_path(path_, key));
    return *this;
  }
  /// Reads required `key`; a missing key → ConfigError naming it.
  template <class T>
  ConfigReader& require(const std::string& key, T& out) {
    if (describe_) return get(key, out);
    const nlohmann::json* v = take(key);
    if (!v) throw ConfigError(json_path(path_, key), "required key is missing");
    out = convert<T>(*v, json_path(path_, key));
    return *this;
  }
  /// The raw value of optional `key` (nullptr when absent), marked as read.
  const nlohmann::json* raw(const std::string& key);
  /// True when `key` is present (does not mark it as read).
  bool has(const std::string& key) const;
  /// Throws ConfigError for the first key that was never read, listing the known keys.
  void finish() const;
  /// The JSON path of this object.
  const std::string& path() const noexcept { return path_; }
  /// In describe mode: the defaults recorded so far.
  const nlohmann::json& described() const noexcept { return described_; }

  /// Converts `v` to T, naming `path` and the expected type on mismatch.
  template <class T>
  static T convert(const nlohmann::json& v, const std::string& path) {
    detail::check_json_type<T>(v, path);
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(path, std::string("invalid value: ") + e.what());
    }
  }

 private:
  ConfigReader() = default;
  const nlohmann::json* take(const std::string& key);

  const nlohmann::json* object_ = nullptr;
  std::string path_;
  std::set<std::string> read_;
  bool describe_ = false;
  nlohmann::json described_ = nlohmann::json::object();
};

/// Parses a Config struct that has `void load(ConfigReader&)`, rejecting unknown keys.
template <class C>
C load_config(const nlohmann::json& object, const std::string& path) {
  C c;
  ConfigReader r(object, path);
  c.load(r);
  r.finish();
  return c;
}

/// The default values of a Config struct as JSON (what `load` would read).
template <class C>
nlohmann::json describe_config() {
  C c;
  ConfigReader r = ConfigReader::describing();
  c.load(r);
  return r.described();
}

namespace detail {
template <class T>
void check_json_type(const nlohmann::json& v, const std::string& path) {
  const char* expected = nullptr;
  bool ok = true;
  if constexpr (std::is_same_v<T, bool>) {
    expected = "boolean";
    ok = v.is_boolean();
  } else if constexpr (std::is_integral_v<T>) {
    expected = "integer";
    // A value outside T would wrap silently (2^31 in an int field becomes a negative number).
    check_json_integer(v, path, static_cast<long long>(std::numeric_limits<T>::min()),
                       static_cast<unsigned long long>(std::numeric_limits<T>::max()));
  } else if constexpr (std::is_floating_point_v<T>) {
    expected = "number";
    ok = v.is_number();
  } else if constexpr (std::is_same_v<T, std::string>) {
    expected = "string";
    ok = v.is_string();
  } else if constexpr (std::is_same_v<T, nlohmann::json>) {
    ok = true;
  } else if constexpr (requires { typename T::value_type; typename T::allocator_type; }) {
    expected = "array";
    ok = v.is_array();
    if (ok) {
      std::size_t i = 0;
      for (const auto& e : v) check_json_type<typename T::value_type>(e, json_path(path, i++));
    }
  }
  if (!ok) throw ConfigError(path, std::string("expected ") + expected + ", got " + json_type_name(v));
}
}  // namespace detail

}  // namespace droidlet
