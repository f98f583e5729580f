#include "pronk/services/log.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <mutex>
#include <stdexcept>

namespace pronk::services {
namespace {
std::atomic<int>& levelStore() {
  static std::atomic<int> level = [] {
    const char* env = std::getenv("PRONK_LOG_LEVEL");
    if (env == nullptr || *env == '\0') return static_cast<int>(LogLevel::kInfo);
    try {
      return static_cast<int>(parseLogLevel(env));
    } catch (const std::exception&) {
      std::fprintf(stderr,
                   "warning: PRONK_LOG_LEVEL='%s' is not debug|info|warn|error, using info\n", env);
      return static_cast<int>(LogLevel::kInfo);
    }
  }();
  return level;
}
const char* levelName(LogLevel l) {
  switch (l) {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    default:
      return "ERROR";
  }
}
}  // namespace

LogLevel parseLogLevel(const std::string& s) {
  if (s == "debug") return LogLevel::kDebug;
  if (s == "info") return LogLevel::kInfo;
  if (s == "warn" || s == "warning") return LogLevel::kWarn;
  if (s == "error") return LogLevel::kError;
  throw std::invalid_argument("log level '" + s + "' is not one of debug, info, warn, error");
}
void setLogLevel(LogLevel level) { levelStore() = static_cast<int>(level); }
LogLevel logLevel() { return static_cast<LogLevel>(levelStore().load()); }

std::string formatLogLine(LogLevel level, const std::string& logger, const std::string& message) {
  const auto now = std::chrono::system_clock::now();
  const auto us =
      std::chrono::duration_cast<std::chrono::microseconds>(now.time_since_epoch()).count();
  const std::time_t secs = static_cast<std::time_t>(us / 1000000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%06lldZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
                static_cast<long long>(us % 1000000));
  std::string line = "[";
  line += buf;
  line += "] [";
  line += levelName(level);
  line += "] [" + logger + "] ";
  for (char c : message) line += (c == '\n') ? ' ' : c;
  return line;
}

void Logger::log(LogLevel level, const std::string& message) const {
  if (static_cast<int>(level) < levelStore().load()) return;
  static std::mutex mutex;
  const std::string line = formatLogLine(level, name_, message) + "\n";
  std::lock_guard<std::mutex> lock(mutex);
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
}

}  // namespace pronk::services
