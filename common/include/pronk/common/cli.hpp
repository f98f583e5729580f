// Flags of every pronk executable, on CLI11: one --help layout, one error format
// ("<program>: error: <what>", exit 2), unknown flags rejected, and range checks whose message
// shows the range the flag really accepts.
//
//   CLI::App app{"Runs one episode of the sim.", "pronk-sim"};
//   double duration_s = 2.0;
//   app.add_option("--duration", duration_s, "episode length [s]")->check(cli::positiveUpTo(3600));
//   if (auto rc = cli::parse(app, argc, argv)) return *rc;
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pronk/common/archive.hpp"

namespace pronk::cli {

/// Exit status of a bad command line (the convention of every pronk executable).
inline constexpr int kUsageExit = 2;

/// A finite number in [lo, hi].
CLI::Validator inRange(double lo, double hi);
/// A finite number in (0, hi].
CLI::Validator positiveUpTo(double hi);
/// A finite number > 0.
CLI::Validator positive();
/// An integer in [lo, hi] (also rejects "1.5", "1e3").
CLI::Validator intRange(long lo, long hi);

/// The repeatable `--set KEY.PATH=VALUE` option: config overrides read through the config's
/// field list (pronk/common/archive_yaml.hpp; bad keys and values are exit 2 naming the key).
CLI::Option* addSetOption(CLI::App& app, std::vector<std::string>& sets,
                          const std::string& what = "the config");

/// The `--print-config` flag of a node: print the resolved `what` (read from `sources`) and exit
/// 0 before any DDS work (print it with pronk::cfg::printResolved, archive_yaml.hpp).
CLI::Option* addPrintConfigFlag(CLI::App& app, bool& flag, const std::string& what,
                                const std::string& sources = "file + parameters + --set");

/// Parses argv into `app`. Returns the exit status to return from main() right away (0 after
/// --help, kUsageExit after a bad command line, with the message on stderr), or nullopt to go on.
std::optional<int> parse(CLI::App& app, int argc, char** argv);

/// Parses argv into `app` once more, after parse() returned nullopt and values were set from
/// elsewhere (a node's parameters file): the flags given then win over those values.
void reparse(CLI::App& app, int argc, char** argv);

/// The check of a flag bound to field `key` of `obj`'s field list: that field's range (an
/// integer range for integer fields), so the flag and the parameters file share one range.
template <class T>
CLI::Validator fieldRange(T obj, const std::string& key) {
  for (const pronk::cfg::Leaf& l : pronk::cfg::keyList(obj)) {
    if (l.path != key) continue;
    if (l.kind == pronk::cfg::Leaf::Kind::kInteger)
      return intRange(static_cast<long>(l.spec.range.lo), static_cast<long>(l.spec.range.hi));
    return inRange(l.spec.range.lo, l.spec.range.hi);
  }
  throw std::logic_error("fieldRange: no field '" + key + "'");
}

/// For checks CLI11 cannot express (flags that exclude each other, a value checked against a
/// file): throw this from after parse() and catch it with report().
struct UsageError : CLI::ValidationError {
  explicit UsageError(const std::string& what) : CLI::ValidationError(what) {}
};
/// Prints "<program>: error: <what>" and the --help hint; returns kUsageExit.
int report(const CLI::App& app, const std::string& what);

}  // namespace pronk::cli
