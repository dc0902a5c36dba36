// The logging facade: one process-wide sink, levels per logger-name prefix.
#include "droidlet/core/logging.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <utility>
#include <vector>

#include "droidlet/core/error.hpp"

namespace droidlet {
namespace {

struct LogState {
  std::mutex mutex;
  LogSink sink;
  // (prefix, level), longest prefix wins; "" is the default.
  std::vector<std::pair<std::string, LogLevel>> levels;
  bool env_read = false;
};

std::atomic<unsigned> g_generation{1};

LogState& state() {
  static LogState s;
  return s;
}

void default_sink(const LogRecord& r) {
  std::fprintf(stderr, "[%s] %s: %s\n", to_string(r.level), r.logger.c_str(), r.message.c_str());
}

void read_env_locked(LogState& s) {
  if (s.env_read) return;
  s.env_read = true;
  const char* env = std::getenv("DROIDLET_LOG");
  if (!env) return;
  std::string spec(env);
  std::size_t start = 0;
  while (start <= spec.size()) {
    auto end = spec.find(',', start);
    if (end == std::string::npos) end = spec.size();
    std::string item = spec.substr(start, end - start);
    if (!item.empty()) {
      auto eq = item.find('=');
      try {
        if (eq == std::string::npos)
          s.levels.emplace_back("", parse_log_level(item));
        else
          s.levels.emplace_back(item.substr(0, eq), parse_log_level(item.substr(eq + 1)));
      } catch (const Error&) {
        std::fprintf(stderr, "DROIDLET_LOG: ignoring '%s'\n", item.c_str());
      }
    }
    start = end + 1;
  }
}

LogLevel level_for_locked(LogState& s, const std::string& name) {
  read_env_locked(s);
  LogLevel level = LogLevel::kWarn;
  std::size_t best = 0;
  bool found = false;
  for (const auto& [prefix, lv] : s.levels) {
    if (name.compare(0, prefix.size(), prefix) == 0 && (!found || prefix.size() >= best)) {
      best = prefix.size();
      level = lv;
      found = true;
    }
  }
  return level;
}

}  // namespace

LogLevel parse_log_level(const std::string& t) {
  if (t == "trace") return LogLevel::kTrace;
  if (t == "debug") return LogLevel::kDebug;
  if (t == "info") return LogLevel::kInfo;
  if (t == "warn" || t == "warning") return LogLevel::kWarn;
  if (t == "error") return LogLevel::kError;
  if (t == "off") return LogLevel::kOff;
  throw ConfigError("", "unknown log level '" + t + "' (trace, debug, info, warn, error, off)");
}

const char* to_string(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::kTrace: return "trace";
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
    case LogLevel::kOff: return "off";
  }
  return "info";
}

LogSink set_log_sink(LogSink sink) {
  auto& s = state();
  std::lock_guard lock(s.mutex);
  return std::exchange(s.sink, std::move(sink));
}

void set_log_level(const std::string& prefix, LogLevel level) {
  auto& s = state();
  std::lock_guard lock(s.mutex);
  read_env_locked(s);
  std::erase_if(s.levels, [&](const auto& p) { return p.first == prefix; });
  s.levels.emplace_back(prefix, level);
  g_generation.fetch_add(1, std::memory_order_relaxed);
}

Logger::Logger(std::string name) : name_(std::move(name)) {}

bool Logger::enabled(LogLevel level) const {
  if (level == LogLevel::kOff) return false;
  unsigned g = g_generation.load(std::memory_order_relaxed);
  if (generation_ != g) {
    auto& s = state();
    std::lock_guard lock(s.mutex);
    level_ = level_for_locked(s, name_);
    generation_ = g;
  }
  return level >= level_;
}

void Logger::log(LogLevel level, const std::string& message) const {
  LogRecord r{level, name_, message};
  LogSink sink;
  {
    auto& s = state();
    std::lock_guard lock(s.mutex);
    sink = s.sink;
  }
  if (sink)
    sink(r);
  else
    default_sink(r);
}

}  // namespace droidlet
