// Where pronk's data (models, configs, plot scripts, launch files, interface definitions) lives,
// for programs in the build tree and installed ones alike (docs/tools.md, "Install").
//
// Lookup, first hit wins:
//   1. $PRONK_DATA_DIR (a folder laid out like the source tree: sim/models, planner/config, ...)
//   2. <folder of the running executable>/../share/pronk   (cmake --install layout)
//   3. the source tree the build came from (compile-time path; build-tree programs)
// A program finds its data relative to itself once installed, with the source tree gone.
#pragma once

#include <string>

namespace pronk {

/// The data root (no trailing slash). Never empty: falls back to the source tree path.
const std::string& dataRoot();

/// dataRoot() + "/" + relative, e.g. dataPath("sim/models/ego.urdf").
std::string dataPath(const std::string& relative);

/// Folder of the running executable (/proc/self/exe), "." if unknown.
std::string executableDir();

}  // namespace pronk
