#include "pronk/services/names.hpp"

#include <cctype>
#include <stdexcept>

namespace pronk::services {
namespace {
constexpr std::size_t kMaxDdsTopicLength = 255;

bool validTokenChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

std::string validateToken(const std::string& tok) {
  if (tok.empty()) return "empty token";
  if (std::isdigit(static_cast<unsigned char>(tok[0])))
    return "token '" + tok + "' starts with a digit";
  for (char c : tok) {
    if (!validTokenChar(c))
      return std::string("invalid character '") + c + "' in token '" + tok + "'";
  }
  if (tok.find("__") != std::string::npos) return "token '" + tok + "' contains '__'";
  return "";
}
}  // namespace

std::string validateFullName(const std::string& fq) {
  if (fq.empty()) return "name is empty";
  if (fq[0] != '/') return "name does not start with '/'";
  if (fq == "/") return "name is only '/'";
  if (fq.back() == '/') return "name ends with '/'";
  if (fq.size() + 3 > kMaxDdsTopicLength) return "name longer than 252 characters";
  std::size_t start = 1;
  while (start <= fq.size()) {
    const std::size_t end = fq.find('/', start);
    const std::string tok =
        fq.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string err = validateToken(tok);
    if (!err.empty()) return err == "empty token" ? "name contains '//'" : err;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

std::string validateNodeName(const std::string& n) {
  if (n.empty()) return "node name is empty";
  const std::string err = validateToken(n);
  return err.empty() ? "" : "node name: " + err;
}

std::string resolveName(const std::string& name, const std::string& node_name,
                        const std::string& node_namespace) {
  std::string fq;
  if (name.empty()) throw std::invalid_argument("invalid name '': name is empty");
  if (name[0] == '/') {
    fq = name;
  } else if (name[0] == '~') {
    if (node_name.empty())
      throw std::invalid_argument("invalid name '" + name + "': '~' needs a node");
    if (name.size() > 1 && name[1] != '/') {
      throw std::invalid_argument("invalid name '" + name + "': '~' must be followed by '/'");
    }
    const std::string ns = node_namespace == "/" ? "" : node_namespace;
    fq = ns + "/" + node_name + name.substr(1);
  } else {
    const std::string ns = node_namespace == "/" ? "" : node_namespace;
    fq = ns + "/" + name;
  }
  const std::string err = validateFullName(fq);
  if (!err.empty()) throw std::invalid_argument("invalid name '" + name + "': " + err);
  return fq;
}

std::string topicToDds(const std::string& fq) { return "rt" + fq; }
std::string serviceRequestToDds(const std::string& fq) { return "rq" + fq + "Request"; }
std::string serviceReplyToDds(const std::string& fq) { return "rr" + fq + "Reply"; }

char ddsTopicKind(const std::string& t) {
  auto ends = [&](const std::string& s) {
    return t.size() >= s.size() && t.compare(t.size() - s.size(), s.size(), s) == 0;
  };
  if (t.rfind("rt/", 0) == 0 && t.size() > 3) return 't';
  if (t.rfind("rq/", 0) == 0 && ends("Request") && t.size() > 3 + 7) return 'q';
  if (t.rfind("rr/", 0) == 0 && ends("Reply") && t.size() > 3 + 5) return 'r';
  return 0;
}

std::string ddsToRosName(const std::string& t) {
  switch (ddsTopicKind(t)) {
    case 't':
      return t.substr(2);
    case 'q':
      return t.substr(2, t.size() - 2 - 7);
    case 'r':
      return t.substr(2, t.size() - 2 - 5);
    default:
      return "";
  }
}

}  // namespace pronk::services
