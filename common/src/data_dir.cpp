#include "pronk/common/data_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#ifndef PRONK_SOURCE_ROOT
#error "PRONK_SOURCE_ROOT must be defined (common/CMakeLists.txt)"
#endif

namespace pronk {
namespace {
bool isDir(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

std::string executableDir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  const std::string p(buf);
  return p.substr(0, p.find_last_of('/'));
}

const std::string& dataRoot() {
  static const std::string root = [] {
    if (const char* env = std::getenv("PRONK_DATA_DIR"); env != nullptr && *env != '\0') {
      return std::string(env);
    }
    const std::string installed = executableDir() + "/../share/pronk";
    // The marker tells an install tree from a stray share/ folder next to a build tree.
    struct stat st {};
    if (isDir(installed) && stat((installed + "/sim/models").c_str(), &st) == 0) return installed;
    return std::string(PRONK_SOURCE_ROOT);
  }();
  return root;
}

std::string dataPath(const std::string& relative) { return dataRoot() + "/" + relative; }

}  // namespace pronk
