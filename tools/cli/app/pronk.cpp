// `pronk <sub> [args...]` execs `pronk-<sub>` from the directory of this executable.
// `pronk --help` lists the subcommands found there. Unknown subcommand -> exit 2.
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "pronk/common/cli.hpp"

namespace {
std::string selfDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string p(buf);
  return p.substr(0, p.find_last_of('/'));
}

std::vector<std::string> subcommands(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.rfind("pronk-", 0) != 0 || n.size() <= 6) continue;
      const std::string path = dir + "/" + n;
      struct stat st {};
      if (stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0) {
        out.push_back(n.substr(6));
      }
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string listing(const std::string& dir) {
  std::string out = "Subcommands (pronk-<name> in " + dir + "):\n";
  for (const auto& s : subcommands(dir)) out += "  " + s + "\n";
  return out + "\n`pronk <subcommand> --help` shows the options of a subcommand.\n";
}
}  // namespace

int main(int argc, char** argv) {
  namespace cli = pronk::cli;
  const std::string dir = selfDir();
  CLI::App app{"Runs pronk-<subcommand> from the directory of this executable.", "pronk"};
  app.footer(listing(dir));
  std::string sub;
  app.add_option("SUBCOMMAND", sub, "e.g. topic, launch, lifecycle")->required();
  if (argc >= 2 && std::string(argv[1]) == "help") {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  }
  // Only the first word is ours: everything after it (also --help) belongs to the subcommand.
  if (auto rc = cli::parse(app, argc < 2 ? argc : 2, argv)) return *rc;
  const auto subs = subcommands(dir);
  if (sub.empty() || sub[0] == '-' || sub.find('/') != std::string::npos ||
      std::find(subs.begin(), subs.end(), sub) == subs.end()) {
    return cli::report(app, "unknown subcommand '" + sub + "'");
  }
  const std::string path = dir + "/pronk-" + sub;
  std::vector<char*> args;
  std::string arg0 = "pronk-" + sub;
  args.push_back(arg0.data());
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(path.c_str(), args.data());
  std::fprintf(stderr, "pronk: cannot run %s: %s\n", path.c_str(), std::strerror(errno));
  return 2;
}
