#pragma once
/// @file Captures log records while alive, so tests can assert on what was logged.

#include <mutex>
#include <string>
#include <vector>

#include "droidlet/core/logging.hpp"

namespace droidlet::testing {

/// Installs itself as the process log sink on construction and restores the previous sink on
/// destruction.
class CapturingLogSink {
 public:
  /// Starts capturing; also lowers every logger to `level` so debug lines are seen.
  explicit CapturingLogSink(LogLevel level = LogLevel::kTrace);
  ~CapturingLogSink();
  CapturingLogSink(const CapturingLogSink&) = delete;
  CapturingLogSink& operator=(const CapturingLogSink&) = delete;

  /// Every record captured so far.
  std::vector<LogRecord> records() const;
  /// True when some captured message contains `text`.
  bool contains(const std::string& text) const;
  /// Forgets what was captured.
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<LogRecord> records_;
  LogSink previous_;
};

}  // namespace droidlet::testing
