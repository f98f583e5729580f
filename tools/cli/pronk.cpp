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

void usage(FILE* f, const std::string& dir) {
  std::fprintf(f, "usage: pronk <subcommand> [args...]\n\nsubcommands (pronk-<name> in %s):\n",
               dir.c_str());
  for (const auto& s : subcommands(dir)) std::fprintf(f, "  %s\n", s.c_str());
  std::fprintf(f, "\n`pronk <subcommand> --help` shows the options of a subcommand.\n");
}
}  // namespace

int main(int argc, char** argv) {
  const std::string dir = selfDir();
  if (argc < 2) {
    usage(stderr, dir);
    return 2;
  }
  const std::string sub = argv[1];
  if (sub == "--help" || sub == "-h" || sub == "help") {
    usage(stdout, dir);
    return 0;
  }
  const auto subs = subcommands(dir);
  if (sub.empty() || sub[0] == '-' || sub.find('/') != std::string::npos ||
      std::find(subs.begin(), subs.end(), sub) == subs.end()) {
    std::fprintf(stderr, "pronk: unknown subcommand '%s' (run `pronk --help` for the list)\n",
                 sub.c_str());
    return 2;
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
