#include "pronk/bag/reader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sqlite.hpp"

namespace fs = std::filesystem;

namespace pronk::bag {
namespace {

struct File {
  std::string rel;  // as listed
  std::string path;
  std::unique_ptr<detail::Database> db;
  std::unique_ptr<detail::Statement> cursor;
  bool has_row = false;
  int schema_version = 0;
  std::string ros_distro;
};

std::unique_ptr<detail::Database> openDatabase(const std::string& path) {
  // READONLY still replays a WAL left behind by a crashed writer, as long as
  // the -wal/-shm files are accessible; fall back to read-write if the -shm
  // cannot be created read-only.
  try {
    auto db = std::make_unique<detail::Database>(path, SQLITE_OPEN_READONLY);
    db->scalar("SELECT count(*) FROM sqlite_master;");
    return db;
  } catch (const detail::SqliteError&) {
    auto db = std::make_unique<detail::Database>(path, SQLITE_OPEN_READWRITE);
    db->scalar("SELECT count(*) FROM sqlite_master;");
    return db;
  }
}

int64_t dbSuffix(const fs::path& p) {
  // name_<N>.db3 -> N (files of a split bag in order)
  const std::string stem = p.stem().string();
  const auto us = stem.rfind('_');
  if (us == std::string::npos) return 0;
  try {
    return std::stoll(stem.substr(us + 1));
  } catch (const std::exception&) {
    return 0;
  }
}

std::string humanSize(uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 4) {
    v /= 1024.0;
    ++u;
  }
  char buf[32];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%" PRIu64 " B", bytes);
  else
    std::snprintf(buf, sizeof buf, "%.1f %s", v, units[u]);
  return buf;
}

std::string humanTime(int64_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns / 1000000000);
  std::tm tm{};
  localtime_r(&secs, &tm);
  char date[64];
  std::strftime(date, sizeof date, "%b %e %Y %H:%M:%S", &tm);
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s.%03d (%" PRId64 ".%03d)", date,
                static_cast<int>((ns / 1000000) % 1000), ns / 1000000000,
                static_cast<int>((ns / 1000000) % 1000));
  return buf;
}

}  // namespace

std::string formatSummary(const BagSummary& s) {
  std::ostringstream os;
  auto field = [&](const char* k) { os << k << std::string(19 - std::string(k).size(), ' '); };
  os << "\n";
  field("Files:");
  for (size_t i = 0; i < s.files.size(); ++i)
    os << (i ? std::string(19, ' ') : "") << s.files[i] << "\n";
  if (s.files.empty()) os << "\n";
  field("Bag size:");
  os << humanSize(s.size_bytes) << "\n";
  field("Storage id:");
  os << s.storage_identifier << "\n";
  field("Duration:");
  char dur[64];
  std::snprintf(dur, sizeof dur, "%.3fs", 1e-9 * static_cast<double>(s.duration_ns));
  os << dur << "\n";
  field("Start:");
  os << humanTime(s.starting_time_ns) << "\n";
  field("End:");
  os << humanTime(s.starting_time_ns + s.duration_ns) << "\n";
  field("Messages:");
  os << s.message_count << "\n";
  field("Topic information:");
  if (s.topics.empty()) os << "\n";
  for (size_t i = 0; i < s.topics.size(); ++i) {
    const auto& t = s.topics[i];
    os << (i ? std::string(19, ' ') : "") << "Topic: " << t.topic.name
       << " | Type: " << t.topic.type << " | Count: " << t.message_count
       << " | Serialization Format: " << t.topic.serialization_format << "\n";
  }
  return os.str();
}

struct Reader::Impl {
  std::string dir;
  std::vector<File> files;
  std::vector<TopicInfo> topics;
  std::set<std::string> filter;
  bool has_metadata = false;

  void openCursors() {
    for (auto& f : files) {
      f.cursor.reset();
      std::string sql =
          "SELECT messages.timestamp, topics.name, messages.data FROM messages JOIN topics ON "
          "messages.topic_id = topics.id";
      if (!filter.empty()) {
        sql += " WHERE topics.name IN (";
        for (size_t i = 0; i < filter.size(); ++i) sql += i ? ",?" : "?";
        sql += ")";
      }
      sql += " ORDER BY messages.timestamp, messages.id;";
      f.cursor = std::make_unique<detail::Statement>(f.db->get(), sql);
      int i = 1;
      for (const auto& name : filter) f.cursor->bind(i++, name);
      f.has_row = f.cursor->step();
    }
  }
};

Reader::Reader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  fs::path p(path);
  if (!fs::exists(p)) throw std::runtime_error("bag: '" + path + "' does not exist");
  std::vector<std::pair<std::string, fs::path>> listed;
  if (fs::is_regular_file(p)) {
    if (p.extension() != ".db3") throw std::runtime_error("bag: '" + path + "' is not a .db3 file");
    m.dir = p.parent_path().string();
    listed.emplace_back(p.filename().string(), p);
  } else if (fs::is_directory(p)) {
    m.dir = p.string();
    const fs::path meta = p / "metadata.yaml";
    if (fs::exists(meta)) {
      YAML::Node root;
      try {
        root = YAML::LoadFile(meta.string());
      } catch (const YAML::Exception& e) {
        throw std::runtime_error("bag: cannot parse " + meta.string() + ": " + e.what());
      }
      const YAML::Node info = root["rosbag2_bagfile_information"];
      if (!info || !info.IsMap()) {
        throw std::runtime_error("bag: " + meta.string() + " has no rosbag2_bagfile_information");
      }
      const std::string storage =
          info["storage_identifier"] ? info["storage_identifier"].as<std::string>() : "";
      if (storage != "sqlite3") {
        throw std::runtime_error("bag: storage_identifier '" + storage +
                                 "' is not supported (only sqlite3)");
      }
      if (info["compression_format"] && !info["compression_format"].as<std::string>().empty()) {
        throw std::runtime_error("bag: compressed bags are not supported");
      }
      m.has_metadata = true;
      for (const auto& n : info["relative_file_paths"]) {
        const std::string rel = n.as<std::string>();
        // Humble lists names relative to the bag directory; Foxy prefixed the directory.
        fs::path candidate = p / rel;
        if (!fs::exists(candidate) && fs::exists(p.parent_path() / rel))
          candidate = p.parent_path() / rel;
        if (!fs::exists(candidate))
          throw std::runtime_error("bag: listed file '" + rel + "' is missing");
        listed.emplace_back(rel, candidate);
      }
    } else {
      std::vector<fs::path> dbs;
      for (const auto& e : fs::directory_iterator(p)) {
        if (e.is_regular_file() && e.path().extension() == ".db3") dbs.push_back(e.path());
      }
      std::sort(dbs.begin(), dbs.end(), [](const fs::path& a, const fs::path& b) {
        return dbSuffix(a) < dbSuffix(b) || (dbSuffix(a) == dbSuffix(b) && a < b);
      });
      for (const auto& d : dbs) listed.emplace_back(d.filename().string(), d);
    }
    if (listed.empty()) throw std::runtime_error("bag: no .db3 file in '" + path + "'");
  } else {
    throw std::runtime_error("bag: '" + path + "' is neither a directory nor a .db3 file");
  }

  std::map<std::string, size_t> topic_index;
  for (auto& [rel, fp] : listed) {
    File f;
    f.rel = rel;
    f.path = fp.string();
    try {
      f.db = openDatabase(f.path);
      if (!f.db->hasTable("topics") || !f.db->hasTable("messages")) {
        throw std::runtime_error("bag: '" + f.path + "' has no rosbag2 topics/messages tables");
      }
      if (f.db->hasTable("schema")) {
        detail::Statement s(f.db->get(), "SELECT schema_version, ros_distro FROM schema;");
        if (s.step()) {
          f.schema_version = static_cast<int>(s.int64(0));
          f.ros_distro = s.text(1);
        }
      }
      // offered_qos_profiles exists since schema 2; older bags have no QoS.
      bool has_qos = false;
      {
        detail::Statement cols(f.db->get(), "PRAGMA table_info(topics);");
        while (cols.step()) has_qos = has_qos || cols.text(1) == "offered_qos_profiles";
      }
      detail::Statement s(f.db->get(), std::string("SELECT name, type, serialization_format") +
                                           (has_qos ? ", offered_qos_profiles" : "") +
                                           " FROM topics ORDER BY id;");
      while (s.step()) {
        TopicInfo t;
        t.name = s.text(0);
        t.type = s.text(1);
        t.serialization_format = s.text(2);
        if (has_qos) t.offered_qos = qosProfilesFromYaml(s.text(3));
        if (!topic_index.count(t.name)) {
          topic_index[t.name] = m.topics.size();
          m.topics.push_back(t);
        }
      }
    } catch (const detail::SqliteError& e) {
      throw std::runtime_error("bag: '" + f.path +
                               "' is not a readable rosbag2 database: " + e.what());
    }
    m.files.push_back(std::move(f));
  }
  m.openCursors();
}

Reader::~Reader() = default;

const std::vector<TopicInfo>& Reader::topics() const { return impl_->topics; }

const TopicInfo* Reader::topic(const std::string& name) const {
  for (const auto& t : impl_->topics)
    if (t.name == name) return &t;
  return nullptr;
}

BagSummary Reader::summary() const {
  BagSummary s;
  s.has_metadata_yaml = impl_->has_metadata;
  std::map<std::string, uint64_t> counts;
  int64_t min_ts = 0, max_ts = 0;
  bool any = false;
  for (const auto& f : impl_->files) {
    s.files.push_back(f.rel);
    std::error_code ec;
    for (const char* suffix : {"", "-wal"}) {
      const auto sz = fs::file_size(f.path + suffix, ec);
      if (!ec) s.size_bytes += sz;
    }
    if (f.schema_version > s.schema_version) {
      s.schema_version = f.schema_version;
      s.ros_distro = f.ros_distro;
    }
    detail::Statement q(f.db->get(),
                        "SELECT topics.name, COUNT(messages.id), MIN(messages.timestamp), "
                        "MAX(messages.timestamp) FROM messages JOIN topics ON topics.id = "
                        "messages.topic_id GROUP BY topics.name;");
    while (q.step()) {
      const uint64_t n = static_cast<uint64_t>(q.int64(1));
      counts[q.text(0)] += n;
      s.message_count += n;
      const int64_t lo = q.int64(2), hi = q.int64(3);
      if (!any) {
        min_ts = lo;
        max_ts = hi;
        any = true;
      }
      min_ts = std::min(min_ts, lo);
      max_ts = std::max(max_ts, hi);
    }
  }
  s.starting_time_ns = any ? min_ts : 0;
  s.duration_ns = any ? max_ts - min_ts : 0;
  for (const auto& t : impl_->topics) s.topics.push_back({t, counts[t.name]});
  return s;
}

void Reader::setTopicFilter(const std::set<std::string>& names) {
  for (const auto& n : names) {
    if (!topic(n)) throw std::invalid_argument("bag: topic '" + n + "' is not in the bag");
  }
  impl_->filter = names;
  impl_->openCursors();
}

std::optional<BagMessage> Reader::next() {
  File* best = nullptr;
  for (auto& f : impl_->files) {
    if (f.has_row && (!best || f.cursor->int64(0) < best->cursor->int64(0))) best = &f;
  }
  if (!best) return std::nullopt;
  BagMessage msg;
  msg.timestamp_ns = best->cursor->int64(0);
  msg.topic = best->cursor->text(1);
  size_t n = 0;
  const uint8_t* p = best->cursor->blob(2, &n);
  msg.data.assign(p, p + n);
  best->has_row = best->cursor->step();
  return msg;
}

void Reader::rewind() { impl_->openCursors(); }

std::vector<BagMessage> Reader::readAll() {
  rewind();
  std::vector<BagMessage> out;
  while (auto m = next()) out.push_back(std::move(*m));
  return out;
}

}  // namespace pronk::bag
