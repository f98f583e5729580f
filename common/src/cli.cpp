#include "pronk/common/cli.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace pronk::cli {
namespace {

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Parses the whole string as a finite double; nullopt on trailing characters, NaN or inf.
std::optional<double> finiteNumber(const std::string& v) {
  if (v.empty()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (*end != '\0' || !std::isfinite(x)) return std::nullopt;
  return x;
}

// The innermost subcommand that argv selected (`app` itself when none).
const CLI::App* selected(const CLI::App& app) {
  const CLI::App* at = &app;
  for (;;) {
    const auto subs = at->get_subcommands();
    if (subs.empty()) return at;
    at = subs.front();
  }
}

// Whether `app` or one of its parents takes the flag `name` ("--rate", "-r").
bool takes(const CLI::App* app, const std::string& name) {
  for (; app != nullptr; app = app->get_parent())
    if (app->get_option_no_throw(name) != nullptr) return true;
  return false;
}

// For CLI11's "The following arguments were not expected": the first flag of argv that the
// selected (sub)command does not take, named with the subcommands that do take it, e.g.
// "--rate: not a flag of `pronk topic echo` (a flag of: pub)". "" when no flag is to blame.
std::string misplacedFlag(const CLI::App& app, int argc, char** argv) {
  const CLI::App* at = selected(app);
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-' || std::isdigit(static_cast<unsigned char>(arg[1])) ||
        arg[1] == '.')
      continue;  // a value or a negative number
    const std::string name = arg.substr(0, arg.find('='));
    if (takes(at, name)) continue;
    std::string path = at->get_name();
    for (const CLI::App* p = at->get_parent(); p != nullptr; p = p->get_parent())
      path = p->get_name() + " " + path;
    std::string owners;
    if (at->get_parent() != nullptr) {
      for (const CLI::App* sib : at->get_parent()->get_subcommands({})) {
        if (sib != at && sib->get_option_no_throw(name) != nullptr)
          owners += (owners.empty() ? "" : ", ") + sib->get_name();
      }
    }
    return name + ": not a flag of `" + path + "`" +
           (owners.empty() ? std::string(" (see --help)") : " (a flag of: " + owners + ")");
  }
  return {};
}

}  // namespace

CLI::Validator inRange(double lo, double hi) {
  const std::string range = "[" + number(lo) + ", " + number(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) -> std::string {
        const auto x = finiteNumber(v);
        if (!x || *x < lo || *x > hi) return "expected a number in " + range + ", got '" + v + "'";
        return {};
      },
      "in " + range);
}

CLI::Validator positiveUpTo(double hi) {
  const std::string range = "(0, " + number(hi) + "]";
  return CLI::Validator(
      [hi, range](std::string& v) -> std::string {
        const auto x = finiteNumber(v);
        if (!x || !(*x > 0.0) || *x > hi)
          return "expected a number in " + range + ", got '" + v + "'";
        return {};
      },
      "in " + range);
}

CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        const auto x = finiteNumber(v);
        if (!x || !(*x > 0.0)) return "expected a finite number > 0, got '" + v + "'";
        return {};
      },
      "> 0");
}

CLI::Validator intRange(long lo, long hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long x = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || errno == ERANGE || x < lo || x > hi)
          return "expected an integer in " + range + ", got '" + v + "'";
        return {};
      },
      "integer in " + range);
}

int report(const CLI::App& app, const std::string& what) {
  std::fprintf(stderr, "%s: error: %s\nRun with --help for the flags.\n", app.get_name().c_str(),
               what.c_str());
  return kUsageExit;
}

std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    // "tool nope": CLI11 says "A subcommand is required"; name the word and the choices instead.
    const auto subs = app.get_subcommands({});
    if (!subs.empty() && app.get_subcommands().empty() && argc >= 2 && argv[1][0] != '-') {
      std::string names;
      for (const CLI::App* s : subs) names += (names.empty() ? "" : ", ") + s->get_name();
      return report(app, "unknown subcommand '" + std::string(argv[1]) + "' (" + names + ")");
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      const std::string flag = misplacedFlag(app, argc, argv);
      if (!flag.empty()) return report(app, flag);
    }
    return report(app, e.what());
  }
  return std::nullopt;
}

CLI::Option* addSetOption(CLI::App& app, std::vector<std::string>& sets, const std::string& what) {
  return app
      .add_option("--set", sets,
                  "override one key of " + what +
                      " (repeatable; a.b.c=value, list[i]=value or list=[1, 2]; checked like "
                      "the file)")
      ->allow_extra_args(false)
      ->type_name("KEY.PATH=VALUE");
}

void reparse(CLI::App& app, int argc, char** argv) { app.parse(argc, argv); }

CLI::Option* addPrintConfigFlag(CLI::App& app, bool& flag, const std::string& what,
                                const std::string& sources) {
  return app.add_flag(
      "--print-config", flag,
      "print the resolved " + what + " (" + sources + ") as YAML that loads again, and exit");
}

}  // namespace pronk::cli
