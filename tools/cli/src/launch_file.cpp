// Size (~680 lines): the parsers of both launch formats (ROS 2 YAML launch subset, the older
// processes: schema) share substitutions, includes and process entries here; their repeated
// entry handling is a known follow-up of #14, a split per format would first need it merged.
#include "pronk/cli/launch_file.hpp"

#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <set>

#include "pronk/common/data_dir.hpp"

namespace pronk::cli::launch {
namespace {

std::string dirOf(const std::string& p) {
  const auto i = p.find_last_of('/');
  return i == std::string::npos ? "." : (i == 0 ? "/" : p.substr(0, i));
}

bool isExecutable(const std::string& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0;
}

std::string absolute(const std::string& base_dir, const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  std::string b = base_dir;
  if (b.empty() || b[0] != '/') {
    char cwd[4096];
    if (getcwd(cwd, sizeof(cwd)) != nullptr) b = std::string(cwd) + (b == "." ? "" : "/" + b);
  }
  return b + "/" + p;
}

std::string resolveExecutable(const std::string& exe, const std::string& base_dir,
                              const std::string& exe_dir, const std::string& key) {
  if (exe.find('/') != std::string::npos) {
    const std::string p = absolute(base_dir, exe);
    if (isExecutable(p)) return p;
    throw LaunchError(key + ": '" + exe + "' is not an executable file (" + p + ")");
  }
  const std::string local = exe_dir + "/" + exe;
  if (isExecutable(local)) return local;
  if (const char* path = std::getenv("PATH")) {
    std::string s = path;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string dir =
          s.substr(start, end == std::string::npos ? std::string::npos : end - start);
      if (!dir.empty() && isExecutable(dir + "/" + exe)) return dir + "/" + exe;
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  throw LaunchError(key + ": executable '" + exe + "' not found next to pronk-launch (" + exe_dir +
                    ") nor in PATH");
}

std::string scalarString(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) throw LaunchError(key + ": expected a string");
  return n.as<std::string>();
}

void checkKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::string& prefix) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw LaunchError(prefix + k + ": unknown key (allowed: " + list + ")");
    }
  }
}

bool validName(const std::string& n) {
  return !n.empty() &&
         n.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
             std::string::npos;
}

// ------------------------------------------------------------------ old `processes:` schema

LaunchSpec parseProcesses(const YAML::Node& root, const std::string& path,
                          const std::string& exe_dir) {
  checkKeys(root, {"processes", "grace_period_s"}, "");
  LaunchSpec spec;
  const std::string dir = dirOf(path);
  if (root["grace_period_s"]) {
    try {
      spec.grace_period_s = root["grace_period_s"].as<double>();
    } catch (const YAML::Exception&) {
      throw LaunchError("grace_period_s: expected a number");
    }
    if (!(spec.grace_period_s > 0.0 && spec.grace_period_s <= 60.0)) {
      throw LaunchError("grace_period_s: must be in (0, 60]");
    }
  }
  const YAML::Node procs = root["processes"];
  if (!procs) throw LaunchError("processes: missing required key");
  if (!procs.IsSequence() || procs.size() == 0)
    throw LaunchError("processes: expected a non-empty list");
  std::set<std::string> names;
  for (std::size_t i = 0; i < procs.size(); ++i) {
    const std::string pre = "processes[" + std::to_string(i) + "].";
    const YAML::Node p = procs[i];
    if (!p.IsMap()) throw LaunchError("processes[" + std::to_string(i) + "]: expected a mapping");
    checkKeys(p, {"name", "executable", "args", "env", "parameters", "required"}, pre);
    ProcessSpec ps;
    if (!p["name"]) throw LaunchError(pre + "name: missing required key");
    ps.name = scalarString(p["name"], pre + "name");
    if (!validName(ps.name))
      throw LaunchError(pre + "name: '" + ps.name + "' must be non-empty [A-Za-z0-9_-]");
    if (!names.insert(ps.name).second)
      throw LaunchError(pre + "name: duplicate name '" + ps.name + "'");
    if (!p["executable"]) throw LaunchError(pre + "executable: missing required key");
    const std::string exe = scalarString(p["executable"], pre + "executable");
    if (exe.empty()) throw LaunchError(pre + "executable: empty");
    ps.executable = resolveExecutable(exe, dir, exe_dir, pre + "executable");
    if (p["args"]) {
      if (!p["args"].IsSequence()) throw LaunchError(pre + "args: expected a list of strings");
      for (std::size_t j = 0; j < p["args"].size(); ++j) {
        ps.args.push_back(scalarString(p["args"][j], pre + "args[" + std::to_string(j) + "]"));
      }
    }
    if (p["env"]) {
      if (!p["env"].IsMap()) throw LaunchError(pre + "env: expected a mapping of strings");
      for (const auto& kv : p["env"]) {
        const std::string k = kv.first.as<std::string>();
        if (k.empty() || k.find('=') != std::string::npos)
          throw LaunchError(pre + "env." + k + ": invalid name");
        ps.env.emplace_back(k, scalarString(kv.second, pre + "env." + k));
      }
    }
    if (p["parameters"]) {
      const std::string f = absolute(dir, scalarString(p["parameters"], pre + "parameters"));
      if (access(f.c_str(), R_OK) != 0)
        throw LaunchError(pre + "parameters: cannot read '" + f + "'");
      ps.parameters = f;
    }
    if (p["required"]) {
      try {
        ps.required = p["required"].as<bool>();
      } catch (const YAML::Exception&) {
        throw LaunchError(pre + "required: expected true or false");
      }
    }
    spec.processes.push_back(std::move(ps));
  }
  return spec;
}

// ------------------------------------------------------------------ ROS 2 YAML format

/// Finds the ')' matching the '$(' whose '(' is at `open`; npos if none.
std::size_t matchingParen(const std::string& s, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < s.size(); ++i) {
    if (s[i] == '(') ++depth;
    if (s[i] == ')' && --depth == 0) return i;
  }
  return std::string::npos;
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  bool in = false;
  char quote = 0;
  for (char c : s) {
    if (quote != 0) {
      if (c == quote)
        quote = 0;
      else
        cur += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in = true;
    } else if (c == ' ' || c == '\t') {
      if (in) out.push_back(cur);
      cur.clear();
      in = false;
    } else {
      cur += c;
      in = true;
    }
  }
  if (in) out.push_back(cur);
  return out;
}

YAML::Node loadLaunchYaml(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw LaunchError(path + ": cannot read file");
  } catch (const YAML::Exception& e) {
    throw LaunchError(path + ": invalid YAML: " + e.what());
  }
}

struct Scope {
  std::map<std::string, std::string> vars;
  std::vector<std::pair<std::string, std::string>> env;  // set_env
  std::string file, dirname;
};

class Ros2Parser {
 public:
  Ros2Parser(LaunchSpec& spec, std::string temp_dir, std::string exe_dir, bool args_only)
      : spec_(spec),
        temp_dir_(std::move(temp_dir)),
        exe_dir_(std::move(exe_dir)),
        args_only_(args_only) {}

  void file(const std::string& path, Scope scope, const std::map<std::string, std::string>& given,
            int depth) {
    if (depth > 16) throw LaunchError(path + ": include depth > 16 (recursive include?)");
    document(loadLaunchYaml(path), path, std::move(scope), given, depth);
  }
  /// A loaded launch file (the top file is read once, by parseLaunchFile).
  void document(const YAML::Node& root, const std::string& path, Scope scope,
                const std::map<std::string, std::string>& given, int depth) {
    if (!root.IsMap()) throw LaunchError(path + ": top level must be a mapping with key 'launch'");
    checkKeys(root, {"launch"}, path + ": ");
    scope.file = path;
    scope.dirname = dirOf(absolute(".", path));
    given_ = &given;
    used_args_.clear();
    entities(root["launch"], scope, path + ": launch", depth);
    for (const auto& [k, v] : given) {
      (void)v;
      if (!used_args_.count(k))
        throw LaunchError(path + ": argument '" + k + "' given but not declared by an `arg`");
    }
  }

 private:
  void entities(const YAML::Node& list, Scope& scope, const std::string& where, int depth) {
    if (!list || !list.IsSequence()) throw LaunchError(where + ": expected a list of entities");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string pre = where + "[" + std::to_string(i) + "]";
      const YAML::Node e = list[i];
      if (!e.IsMap() || e.size() != 1)
        throw LaunchError(pre +
                          ": expected one of arg, let, set_env, node, executable, include, "
                          "group (a mapping with one key)");
      const std::string kind = e.begin()->first.as<std::string>();
      const YAML::Node body = e.begin()->second;
      const std::string at = pre + "." + kind;
      if (!body.IsMap()) throw LaunchError(at + ": expected a mapping");
      if (!condition(body, scope, at)) continue;
      if (kind == "arg") {
        arg(body, scope, at);
      } else if (kind == "let") {
        checkKeys(body, {"name", "value", "if", "unless"}, at + ".");
        scope.vars[required(body, "name", scope, at)] = required(body, "value", scope, at);
      } else if (kind == "set_env") {
        checkKeys(body, {"name", "value", "if", "unless"}, at + ".");
        scope.env.emplace_back(required(body, "name", scope, at),
                               required(body, "value", scope, at));
      } else if (kind == "node" || kind == "executable") {
        process(kind, body, scope, at);
      } else if (kind == "include") {
        include(body, scope, at, depth);
      } else if (kind == "group") {
        checkKeys(body, {"scoped", "children", "if", "unless"}, at + ".");
        bool scoped = true;
        if (body["scoped"])
          scoped = boolValue(str(body["scoped"], scope, at + ".scoped"), at + ".scoped");
        if (scoped) {
          Scope inner = scope;
          entities(body["children"], inner, at + ".children", depth);
        } else {
          entities(body["children"], scope, at + ".children", depth);
        }
      } else {
        throw LaunchError(pre + ": unknown entity '" + kind +
                          "' (arg, let, set_env, node, executable, include, group)");
      }
    }
  }

  std::string str(const YAML::Node& n, const Scope& scope, const std::string& key) {
    if (!n.IsScalar()) throw LaunchError(key + ": expected a string");
    try {
      return substitute(n.as<std::string>(), scope.vars, scope.dirname);
    } catch (const LaunchError& e) {
      throw LaunchError(key + ": " + e.what());
    }
  }
  std::string required(const YAML::Node& body, const char* k, const Scope& scope,
                       const std::string& at) {
    if (!body[k]) throw LaunchError(at + "." + k + ": missing required key");
    return str(body[k], scope, at + "." + k);
  }
  /// body[key] as a list of {k1, k2} maps (include args, remaps, env): calls
  /// each(v1, v2, where) per entry with both values substituted; a missing list is empty.
  template <typename Each>
  void pairList(const YAML::Node& body, const char* key, const char* k1, const char* k2,
                const Scope& scope, const std::string& at, Each each) {
    if (!body[key]) return;
    const std::string pair = std::string("{") + k1 + ", " + k2 + "}";
    if (!body[key].IsSequence()) throw LaunchError(at + "." + key + ": expected a list of " + pair);
    for (std::size_t j = 0; j < body[key].size(); ++j) {
      const std::string where = at + "." + key + "[" + std::to_string(j) + "]";
      const YAML::Node n = body[key][j];
      if (!n.IsMap()) throw LaunchError(where + ": expected " + pair);
      checkKeys(n, {k1, k2}, where + ".");
      const std::string v1 = required(n, k1, scope, where);
      each(v1, required(n, k2, scope, where), where);
    }
  }
  static bool boolValue(const std::string& v, const std::string& key) {
    if (v == "true" || v == "True" || v == "1") return true;
    if (v == "false" || v == "False" || v == "0") return false;
    throw LaunchError(key + ": expected true or false, got '" + v + "'");
  }
  bool condition(const YAML::Node& body, const Scope& scope, const std::string& at) {
    bool on = true;
    if (body["if"]) on = boolValue(str(body["if"], scope, at + ".if"), at + ".if");
    if (body["unless"])
      on = on && !boolValue(str(body["unless"], scope, at + ".unless"), at + ".unless");
    return on;
  }

  void arg(const YAML::Node& body, Scope& scope, const std::string& at) {
    checkKeys(body, {"name", "default", "description", "if", "unless"}, at + ".");
    ArgSpec a;
    a.name = required(body, "name", scope, at);
    if (body["default"]) {
      a.default_value = str(body["default"], scope, at + ".default");
      a.has_default = true;
    }
    if (body["description"]) a.description = str(body["description"], scope, at + ".description");
    used_args_.insert(a.name);
    auto g = given_->find(a.name);
    if (g != given_->end()) {
      scope.vars[a.name] = g->second;
    } else if (a.has_default) {
      scope.vars[a.name] = a.default_value;
    } else if (args_only_) {
      scope.vars[a.name] = "";
    } else if (!scope.vars.count(a.name)) {
      throw LaunchError(at + ": argument '" + a.name +
                        "' has no default and was not given (name:=value)");
    }
    spec_.args.push_back(a);
  }

  void include(const YAML::Node& body, const Scope& scope, const std::string& at, int depth) {
    checkKeys(body, {"file", "arg", "if", "unless"}, at + ".");
    const std::string f = absolute(scope.dirname, required(body, "file", scope, at));
    std::map<std::string, std::string> args;
    pairList(body, "arg", "name", "value", scope, at,
             [&](const std::string& name, const std::string& value, const std::string&) {
               args[name] = value;
             });
    // The included file sees only its own args (plus set_env of the includer).
    Scope inner;
    inner.env = scope.env;
    const auto* saved_given = given_;
    const auto saved_used = used_args_;
    file(f, inner, args, depth + 1);
    given_ = saved_given;
    used_args_ = saved_used;
  }

  void process(const std::string& kind, const YAML::Node& body, const Scope& scope,
               const std::string& at) {
    if (args_only_) return;  // --show-args: only the declarations matter
    const bool node = kind == "node";
    if (node) {
      checkKeys(body,
                {"pkg", "exec", "name", "namespace", "args", "ros_args", "param", "remap", "env",
                 "output", "on_exit", "sigterm_timeout", "if", "unless"},
                at + ".");
    } else {
      checkKeys(body,
                {"cmd", "args", "name", "cwd", "env", "output", "on_exit", "sigterm_timeout", "if",
                 "unless"},
                at + ".");
    }
    ProcessSpec ps;
    ps.required = false;
    std::vector<std::string> cmd;
    std::string label;
    if (node) {
      required(body, "pkg", scope, at);  // pronk finds exec next to itself / in PATH
      const std::string exe = required(body, "exec", scope, at);
      if (exe.empty() || exe.find('/') != std::string::npos)
        throw LaunchError(at + ".exec: expected an executable name, got '" + exe + "'");
      cmd.push_back(exe);
      label = exe;
    } else {
      cmd = words(body["cmd"], "cmd", scope, at, true);
      if (cmd.empty()) throw LaunchError(at + ".cmd: empty");
      label = cmd[0].substr(cmd[0].find_last_of('/') + 1);
    }
    ps.executable =
        resolveExecutable(cmd[0], scope.dirname, exe_dir_, at + (node ? ".exec" : ".cmd"));
    ps.args.assign(cmd.begin() + 1, cmd.end());
    if (body["args"]) {
      const auto a = words(body["args"], "args", scope, at, false);
      ps.args.insert(ps.args.end(), a.begin(), a.end());
    }
    std::string name;
    if (body["name"]) {
      name = required(body, "name", scope, at);
      label = name;
    }
    if (node) {
      std::vector<std::string> ros;
      if (!name.empty()) ros.insert(ros.end(), {"-r", "__node:=" + name});
      if (body["namespace"]) {
        std::string ns = required(body, "namespace", scope, at);
        if (!ns.empty() && ns[0] != '/') ns = "/" + ns;
        ros.insert(ros.end(), {"-r", "__ns:=" + ns});
      }
      params(body["param"], scope, at + ".param", &ros);
      pairList(body, "remap", "from", "to", scope, at,
               [&](const std::string& from, const std::string& to, const std::string&) {
                 ros.insert(ros.end(), {"-r", from + ":=" + to});
               });
      if (body["ros_args"]) {
        const auto a = words(body["ros_args"], "ros_args", scope, at, false);
        ros.insert(ros.end(), a.begin(), a.end());
      }
      if (!ros.empty()) {
        ps.args.push_back("--ros-args");
        ps.args.insert(ps.args.end(), ros.begin(), ros.end());
      }
    } else if (body["cwd"]) {
      ps.cwd = absolute(scope.dirname, required(body, "cwd", scope, at));
    }
    ps.env = scope.env;
    pairList(body, "env", "name", "value", scope, at,
             [&](const std::string& k, const std::string& value, const std::string& where) {
               if (k.empty() || k.find('=') != std::string::npos)
                 throw LaunchError(where + ".name: invalid variable name '" + k + "'");
               ps.env.emplace_back(k, value);
             });
    if (body["output"]) {
      const std::string o = required(body, "output", scope, at);
      if (o != "screen" && o != "log" && o != "both")
        throw LaunchError(at + ".output: expected screen, log or both, got '" + o + "'");
    }
    if (body["on_exit"]) {
      const std::string o = required(body, "on_exit", scope, at);
      if (o != "shutdown")
        throw LaunchError(at + ".on_exit: only 'shutdown' is supported, got '" + o + "'");
      ps.required = true;
    }
    if (body["sigterm_timeout"]) {
      const std::string v = required(body, "sigterm_timeout", scope, at);
      char* end = nullptr;
      const double t = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(t > 0.0 && t <= 60.0))
        throw LaunchError(at + ".sigterm_timeout: expected seconds in (0, 60], got '" + v + "'");
      // One stop for all processes: the longest SIGTERM -> SIGKILL delay asked for.
      if (!grace_set_ || t > spec_.grace_period_s) spec_.grace_period_s = t;
      grace_set_ = true;
    }
    // Output prefix: the name, else the executable (ROS 2 numbers duplicates the same way).
    for (char& c : label)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
    ps.name = label;
    for (int k = 2; labels_.count(ps.name); ++k) ps.name = label + "-" + std::to_string(k);
    labels_.insert(ps.name);
    spec_.processes.push_back(std::move(ps));
  }

  std::vector<std::string> words(const YAML::Node& n, const std::string& key, const Scope& scope,
                                 const std::string& at, bool required_key) {
    if (!n) {
      if (required_key) throw LaunchError(at + "." + key + ": missing required key");
      return {};
    }
    if (!n.IsScalar()) throw LaunchError(at + "." + key + ": expected a string (a command line)");
    std::vector<std::string> out;
    for (const auto& w : splitCommandLine(n.as<std::string>())) {
      try {
        out.push_back(substitute(w, scope.vars, scope.dirname));
      } catch (const LaunchError& e) {
        throw LaunchError(at + "." + key + ": " + e.what());
      }
    }
    return out;
  }

  void params(const YAML::Node& list, const Scope& scope, const std::string& at,
              std::vector<std::string>* ros) {
    if (!list) return;
    if (!list.IsSequence()) throw LaunchError(at + ": expected a list of {name, value} or {from}");
    YAML::Node inline_params(YAML::NodeType::Map);
    std::vector<std::string> files;
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string p = at + "[" + std::to_string(j) + "]";
      const YAML::Node n = list[j];
      if (!n.IsMap()) throw LaunchError(p + ": expected {name, value} or {from}");
      if (n["from"]) {
        checkKeys(n, {"from"}, p + ".");
        const std::string f = absolute(scope.dirname, required(n, "from", scope, p));
        if (access(f.c_str(), R_OK) != 0) throw LaunchError(p + ".from: cannot read '" + f + "'");
        files.push_back(f);
        continue;
      }
      checkKeys(n, {"name", "value"}, p + ".");
      const std::string name = required(n, "name", scope, p);
      if (!n["value"]) throw LaunchError(p + ".value: missing required key");
      inline_params[name] = substituted(n["value"], scope, p + ".value");
    }
    // launch_ros order: inline values in a generated file, then the `from` files, each a
    // --params-file.
    if (inline_params.size() > 0) {
      YAML::Node doc;
      doc["/**"]["ros__parameters"] = inline_params;
      YAML::Emitter em;
      em << doc;
      const std::string f =
          temp_dir_ + "/params_" + std::to_string(spec_.param_files.size()) + ".yaml";
      spec_.param_files.emplace_back(f, std::string(em.c_str()) + "\n");
      ros->insert(ros->end(), {"--params-file", f});
    }
    for (const auto& f : files) ros->insert(ros->end(), {"--params-file", f});
  }

  /// A parameter value with substitutions in its strings; lists of scalars allowed.
  YAML::Node substituted(const YAML::Node& v, const Scope& scope, const std::string& at) {
    if (v.IsScalar()) {
      const std::string s = str(v, scope, at);
      if (s == v.Scalar()) return YAML::Clone(v);  // keep YAML's typing (1, 1.5, true)
      return YAML::Load(s);                        // substituted text is typed like YAML text
    }
    if (v.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < v.size(); ++i)
        out.push_back(substituted(v[i], scope, at + "[" + std::to_string(i) + "]"));
      return out;
    }
    throw LaunchError(at + ": expected a scalar or a list of scalars");
  }

  LaunchSpec& spec_;
  std::string temp_dir_, exe_dir_;
  const std::map<std::string, std::string>* given_ = nullptr;
  std::set<std::string> used_args_;
  std::set<std::string> labels_;
  bool grace_set_ = false;
  bool args_only_ = false;
};

}  // namespace

std::vector<std::string> splitCommandLine(const std::string& s) {
  // Like splitWords, but a $(...) substitution is one unit (its spaces do not split).
  std::vector<std::string> out;
  std::string cur;
  bool in = false;
  char quote = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote == 0 && c == '$' && i + 1 < s.size() && s[i + 1] == '(') {
      const std::size_t close = matchingParen(s, i + 1);
      if (close == std::string::npos) throw LaunchError("unclosed '$(' in '" + s + "'");
      cur += s.substr(i, close - i + 1);
      in = true;
      i = close;
    } else if (quote != 0) {
      if (c == quote)
        quote = 0;
      else if (c == '\\' && quote == '"' && i + 1 < s.size())
        cur += s[++i];
      else
        cur += c;
    } else if (c == '\'' || c == '"') {
      quote = c;
      in = true;
    } else if (c == '\\' && i + 1 < s.size()) {
      cur += s[++i];
      in = true;
    } else if (c == ' ' || c == '\t' || c == '\n') {
      if (in) out.push_back(cur);
      cur.clear();
      in = false;
    } else {
      cur += c;
      in = true;
    }
  }
  if (quote != 0) throw LaunchError("unclosed quote in '" + s + "'");
  if (in) out.push_back(cur);
  return out;
}

std::string substitute(const std::string& text, const std::map<std::string, std::string>& vars,
                       const std::string& dirname) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$' || i + 1 >= text.size() || text[i + 1] != '(') {
      out += text[i];
      continue;
    }
    const std::size_t close = matchingParen(text, i + 1);
    if (close == std::string::npos) throw LaunchError("unclosed '$(' in '" + text + "'");
    const std::string inner = substitute(text.substr(i + 2, close - i - 2), vars, dirname);
    const auto w = splitWords(inner);
    if (w.empty()) throw LaunchError("empty substitution '$()'");
    const std::string& kind = w[0];
    if (kind == "var") {
      if (w.size() != 2) throw LaunchError("$(var NAME) takes one name, got '" + inner + "'");
      auto it = vars.find(w[1]);
      if (it == vars.end())
        throw LaunchError("$(var " + w[1] + "): undeclared argument '" + w[1] + "'");
      out += it->second;
    } else if (kind == "env") {
      if (w.size() != 2 && w.size() != 3)
        throw LaunchError("$(env NAME [DEFAULT]) takes one or two words, got '" + inner + "'");
      const char* v = std::getenv(w[1].c_str());
      if (v != nullptr)
        out += v;
      else if (w.size() == 3)
        out += w[2];
      else
        throw LaunchError("$(env " + w[1] + "): environment variable " + w[1] +
                          " is not set (give a default: $(env " + w[1] + " DEFAULT))");
    } else if (kind == "dirname") {
      if (w.size() != 1) throw LaunchError("$(dirname) takes no argument");
      out += dirname;
    } else if (kind == "find-pkg-share") {
      if (w.size() != 2 || w[1] != "pronk")
        throw LaunchError("$(find-pkg-share PKG): only the package 'pronk' is known, got '" +
                          inner + "'");
      out += pronk::dataRoot();
    } else {
      throw LaunchError("unknown substitution '$(" + inner +
                        ")' (var, env, dirname, find-pkg-share)");
    }
    i = close;
  }
  return out;
}

LaunchSpec parseLaunchFile(const std::string& path,
                           const std::map<std::string, std::string>& cli_args,
                           const std::string& temp_dir, const std::string& exe_dir,
                           bool args_only) {
  const YAML::Node root = loadLaunchYaml(path);
  if (!root.IsMap())
    throw LaunchError(path +
                      ": top level must be a mapping with key 'launch' (ROS 2 format) or "
                      "'processes'");
  if (!root["launch"]) {
    if (!cli_args.empty())
      throw LaunchError(path +
                        ": name:=value arguments need the ROS 2 format (launch: with arg entries)");
    try {
      return parseProcesses(root, path, exe_dir);
    } catch (const LaunchError& e) {
      throw LaunchError(path + ": " + e.what());
    }
  }
  LaunchSpec spec;
  Ros2Parser parser(spec, temp_dir, exe_dir, args_only);
  parser.document(root, path, Scope{}, cli_args, 0);
  if (spec.processes.empty() && !args_only)
    throw LaunchError(path + ": launch: no node or executable to start");
  return spec;
}

}  // namespace pronk::cli::launch
