#pragma once
/// @file A small logging facade: named loggers, one replaceable sink, levels from DROIDLET_LOG.
/// Agent events (chats, tasks) go to observers, not into log text.

#include <fmt/format.h>

#include <functional>
#include <memory>
#include <string>

namespace droidlet {

/// Severity of a log record, lowest first.
enum class LogLevel { kTrace, kDebug, kInfo, kWarn, kError, kOff };

/// Parses "trace", "debug", "info", "warn", "error", "off"; throws ConfigError otherwise.
LogLevel parse_log_level(const std::string& text);
/// Lower-case name of a level.
const char* to_string(LogLevel level) noexcept;

/// One log line as handed to the sink.
struct LogRecord {
  LogLevel level = LogLevel::kInfo;  ///< severity
  std::string logger;                ///< name of the logger that wrote it ("memory", "task.move")
  std::string message;               ///< formatted text
};

/// Receives every record that passes its logger's level; must be thread-safe if several
/// threads log (the default stderr sink is).
using LogSink = std::function<void(const LogRecord&)>;

/// Replaces the process-wide sink and returns the previous one; an empty function restores the
/// default (stderr).
LogSink set_log_sink(LogSink sink);

/// Sets the level of loggers whose name starts with `prefix` ("" = all), overriding DROIDLET_LOG.
void set_log_level(const std::string& prefix, LogLevel level);

/// A named logger; cheap to copy. Levels come from DROIDLET_LOG ("memory=debug,task=warn" or
/// just "debug"), default warn, so tests and reports stay quiet.
class Logger {
 public:
  /// A logger called `name` (dots separate levels: "perception.detector").
  explicit Logger(std::string name = "droidlet");
  /// The logger's name.
  const std::string& name() const noexcept { return name_; }
  /// A child logger "name.child".
  Logger child(const std::string& child) const { return Logger(name_ + "." + child); }
  /// True when a record at `level` would be written.
  bool enabled(LogLevel level) const;
  /// Writes an already formatted message.
  void log(LogLevel level, const std::string& message) const;

  /// Formats and writes at trace level.
  template <class... A>
  void trace(fmt::format_string<A...> f, A&&... a) const { write(LogLevel::kTrace, f, std::forward<A>(a)...); }
  /// Formats and writes at debug level.
  template <class... A>
  void debug(fmt::format_string<A...> f, A&&... a) const { write(LogLevel::kDebug, f, std::forward<A>(a)...); }
  /// Formats and writes at info level.
  template <class... A>
  void info(fmt::format_string<A...> f, A&&... a) const { write(LogLevel::kInfo, f, std::forward<A>(a)...); }
  /// Formats and writes at warn level.
  template <class... A>
  void warn(fmt::format_string<A...> f, A&&... a) const { write(LogLevel::kWarn, f, std::forward<A>(a)...); }
  /// Formats and writes at error level.
  template <class... A>
  void error(fmt::format_string<A...> f, A&&... a) const { write(LogLevel::kError, f, std::forward<A>(a)...); }

 private:
  template <class... A>
  void write(LogLevel level, fmt::format_string<A...> f, A&&... a) const {
    if (enabled(level)) log(level, fmt::format(f, std::forward<A>(a)...));
  }
  std::string name_;
  mutable unsigned generation_ = 0;  // level cache, refreshed when levels change
  mutable LogLevel level_ = LogLevel::kWarn;
};

}  // namespace droidlet
