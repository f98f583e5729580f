#include "pronk/bag/writer.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>

#include "sqlite.hpp"

namespace fs = std::filesystem;

namespace pronk::bag {

const std::vector<std::string>& humbleSchemaStatements() {
  // rosbag2_storage_default_plugins@humble SqliteStorage::initialize(), verbatim.
  static const std::vector<std::string> kStatements = {
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);",
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
      "metadata TEXT NOT NULL);",
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL);",
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
      "timestamp INTEGER NOT NULL, data BLOB NOT NULL);",
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
  };
  return kStatements;
}

namespace {

constexpr int kSchemaVersion = 3;
constexpr int kMetadataVersion = 5;

struct TopicState {
  TopicInfo info;
  int id = 0;
  uint64_t written = 0;
  uint64_t committed = 0;
};

}  // namespace

struct Writer::Impl {
  using Clock = std::chrono::steady_clock;

  WriterOptions options;
  std::string dir;
  std::string db_name;  // relative to dir
  std::unique_ptr<detail::Database> db;
  std::unique_ptr<detail::Statement> insert;
  std::map<std::string, TopicState> topics;
  std::vector<std::string> topic_order;
  bool in_txn = false;
  int txn_count = 0;
  Clock::time_point txn_start;
  Clock::time_point last_metadata;
  uint64_t written = 0;
  uint64_t committed = 0;
  int64_t min_ts = std::numeric_limits<int64_t>::max();
  int64_t max_ts = std::numeric_limits<int64_t>::min();
  int64_t committed_min_ts = 0, committed_max_ts = 0;
  bool closed = false;
  mutable std::mutex mutex;

  void begin() {
    if (in_txn) return;
    db->exec("BEGIN TRANSACTION;");
    in_txn = true;
    txn_count = 0;
    txn_start = Clock::now();
  }

  void commit() {
    if (in_txn) {
      db->exec("COMMIT;");
      in_txn = false;
      txn_count = 0;
    }
    committed = written;
    committed_min_ts = written ? min_ts : 0;
    committed_max_ts = written ? max_ts : 0;
    for (auto& [name, t] : topics) t.committed = t.written;
  }

  void maybeCommitAndMetadata(bool force) {
    const auto now = Clock::now();
    const double age = std::chrono::duration<double>(now - txn_start).count();
    if (force ||
        (in_txn && (txn_count >= options.commit_max_messages || age >= options.commit_period_s))) {
      commit();
    }
    if (force ||
        std::chrono::duration<double>(now - last_metadata).count() >= options.metadata_period_s) {
      writeMetadata();
      last_metadata = now;
    }
  }

  void writeMetadata() const {
    const int64_t start = committed ? committed_min_ts : 0;
    const int64_t duration = committed ? committed_max_ts - committed_min_ts : 0;
    YAML::Emitter out;
    out << YAML::BeginMap << YAML::Key << "rosbag2_bagfile_information" << YAML::Value
        << YAML::BeginMap;
    out << YAML::Key << "version" << YAML::Value << kMetadataVersion;
    out << YAML::Key << "storage_identifier" << YAML::Value << "sqlite3";
    out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
        << YAML::Value << duration << YAML::EndMap;
    out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
        << "nanoseconds_since_epoch" << YAML::Value << start << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << committed;
    out << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
    for (const auto& name : topic_order) {
      const TopicState& t = topics.at(name);
      out << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
      out << YAML::Key << "name" << YAML::Value << t.info.name;
      out << YAML::Key << "type" << YAML::Value << t.info.type;
      out << YAML::Key << "serialization_format" << YAML::Value << t.info.serialization_format;
      // A YAML *string* (Humble form); force quoting so an empty list stays a string.
      out << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted
          << qosProfilesToYaml(t.info.offered_qos);
      out << YAML::EndMap;
      out << YAML::Key << "message_count" << YAML::Value << t.committed << YAML::EndMap;
    }
    out << YAML::EndSeq;
    out << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted << "";
    out << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << "";
    out << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq << db_name
        << YAML::EndSeq;
    out << YAML::Key << "files" << YAML::Value << YAML::BeginSeq << YAML::BeginMap;
    out << YAML::Key << "path" << YAML::Value << db_name;
    out << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
        << "nanoseconds_since_epoch" << YAML::Value << start << YAML::EndMap;
    out << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
        << YAML::Value << duration << YAML::EndMap;
    out << YAML::Key << "message_count" << YAML::Value << committed;
    out << YAML::EndMap << YAML::EndSeq;
    out << YAML::EndMap << YAML::EndMap;

    const fs::path final_path = fs::path(dir) / "metadata.yaml";
    const fs::path tmp_path = fs::path(dir) / ".metadata.yaml.tmp";
    {
      std::ofstream f(tmp_path, std::ios::trunc);
      f << out.c_str() << "\n";
      if (!f) throw std::runtime_error("bag: cannot write " + tmp_path.string());
    }
    fs::rename(tmp_path, final_path);
  }
};

Writer::Writer(const std::string& dir, WriterOptions options) : impl_(std::make_unique<Impl>()) {
  if (!(options.commit_period_s > 0) || options.commit_max_messages < 1 ||
      !(options.metadata_period_s > 0)) {
    throw std::invalid_argument(
        "bag writer: commit_period_s, commit_max_messages, metadata_period_s must be > 0");
  }
  Impl& m = *impl_;
  m.options = options;
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // trailing slash
  if (fs::exists(p) && !(fs::is_directory(p) && fs::is_empty(p))) {
    throw std::runtime_error("bag: output '" + p.string() +
                             "' already exists and is not an empty directory");
  }
  fs::create_directories(p);
  m.dir = p.string();
  m.db_name = p.filename().string() + "_0.db3";
  const std::string db_path = (p / m.db_name).string();
  m.db = std::make_unique<detail::Database>(db_path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  // rosbag2's "resilient" preset: the WAL survives a crash of the writer process.
  m.db->exec("PRAGMA journal_mode=WAL;");
  m.db->exec("PRAGMA synchronous=NORMAL;");
  m.db->exec("BEGIN TRANSACTION;");
  for (const auto& sql : humbleSchemaStatements()) m.db->exec(sql);
  {
    std::string distro = options.ros_distro;
    if (distro.empty()) {
      const char* env = std::getenv("ROS_DISTRO");
      distro = env && *env ? env : "humble";
    }
    detail::Statement s(m.db->get(),
                        "INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?);");
    s.bind(1, static_cast<int64_t>(kSchemaVersion));
    s.bind(2, distro);
    s.step();
  }
  m.db->exec("COMMIT;");
  m.insert = std::make_unique<detail::Statement>(
      m.db->get(), "INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?);");
  m.txn_start = m.last_metadata = Impl::Clock::now();
  m.writeMetadata();
}

Writer::~Writer() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "bag: error while closing: " << e.what() << "\n";
  }
}

int Writer::addTopic(const TopicInfo& topic) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Impl& m = *impl_;
  if (m.closed) throw std::runtime_error("bag: addTopic on a closed writer");
  if (auto it = m.topics.find(topic.name); it != m.topics.end()) return it->second.id;
  if (topic.name.empty() || topic.type.empty() || topic.serialization_format.empty()) {
    throw std::invalid_argument("bag: topic needs a name, a type and a serialization format");
  }
  m.commit();  // the topic row lands in its own transaction, before its messages
  detail::Statement s(m.db->get(),
                      "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles) "
                      "VALUES (?, ?, ?, ?);");
  s.bind(1, topic.name);
  s.bind(2, topic.type);
  s.bind(3, topic.serialization_format);
  s.bind(4, qosProfilesToYaml(topic.offered_qos));
  s.step();
  TopicState t;
  t.info = topic;
  t.id = static_cast<int>(sqlite3_last_insert_rowid(m.db->get()));
  m.topics.emplace(topic.name, t);
  m.topic_order.push_back(topic.name);
  m.writeMetadata();
  m.last_metadata = Impl::Clock::now();
  return t.id;
}

bool Writer::hasTopic(const std::string& name) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->topics.count(name) > 0;
}

void Writer::write(const std::string& topic, int64_t timestamp_ns, const uint8_t* cdr,
                   size_t size) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Impl& m = *impl_;
  if (m.closed) throw std::runtime_error("bag: write on a closed writer");
  auto it = m.topics.find(topic);
  if (it == m.topics.end()) throw std::invalid_argument("bag: topic '" + topic + "' was not added");
  if (size < 4) throw std::invalid_argument("bag: CDR payload shorter than its 4-byte header");
  m.begin();
  m.insert->bind(1, timestamp_ns);
  m.insert->bind(2, static_cast<int64_t>(it->second.id));
  m.insert->bindBlob(3, cdr, size);
  m.insert->step();
  m.insert->reset();
  ++m.txn_count;
  ++m.written;
  ++it->second.written;
  m.min_ts = std::min(m.min_ts, timestamp_ns);
  m.max_ts = std::max(m.max_ts, timestamp_ns);
  m.maybeCommitAndMetadata(false);
}

void Writer::poll() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->closed) impl_->maybeCommitAndMetadata(false);
}

void Writer::flush() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->closed) impl_->maybeCommitAndMetadata(true);
}

void Writer::close() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  Impl& m = *impl_;
  if (m.closed) return;
  m.closed = true;
  m.commit();
  m.writeMetadata();
  m.insert.reset();
  // Fold the WAL back into the .db3 so the closed bag is a single file.
  m.db->exec("PRAGMA wal_checkpoint(TRUNCATE);");
  m.db->exec("PRAGMA journal_mode=DELETE;");
  m.db.reset();
}

const std::string& Writer::directory() const { return impl_->dir; }
std::string Writer::databasePath() const {
  return (fs::path(impl_->dir) / impl_->db_name).string();
}
uint64_t Writer::messageCount() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->written;
}
uint64_t Writer::committedCount() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->committed;
}

int64_t Writer::nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace pronk::bag
