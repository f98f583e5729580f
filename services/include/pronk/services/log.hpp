// Structured log lines on stderr: "[2026-12-13T16:30:00.123456Z] [INFO] [sim] message".
// Threshold from PRONK_LOG_LEVEL (debug|info|warn|error, default info).
#pragma once

#include <sstream>
#include <string>

namespace pronk::services {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3 };

/// Parses "debug", "info", "warn", "error"; throws std::invalid_argument otherwise.
LogLevel parseLogLevel(const std::string& s);
void setLogLevel(LogLevel level);
LogLevel logLevel();

/// One formatted line (without trailing newline); exposed for tests.
std::string formatLogLine(LogLevel level, const std::string& logger, const std::string& message);

class Logger {
 public:
  explicit Logger(std::string name) : name_(std::move(name)) {}
  void log(LogLevel level, const std::string& message) const;
  void debug(const std::string& m) const { log(LogLevel::kDebug, m); }
  void info(const std::string& m) const { log(LogLevel::kInfo, m); }
  void warn(const std::string& m) const { log(LogLevel::kWarn, m); }
  void error(const std::string& m) const { log(LogLevel::kError, m); }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

}  // namespace pronk::services
