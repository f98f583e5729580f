// rosbag2 (sqlite3 storage, schema version 3 + metadata.yaml version 5) writer.
//
// Layout: DIR/metadata.yaml and DIR/<basename(DIR)>_0.db3 — the bag ROS 2 Humble
// writes by default and Jazzy still reads. Crash safety: the database runs in
// WAL mode with synchronous=NORMAL and messages are committed in transactions
// every `commit_period_s` or `commit_max_messages`, whichever comes first, so a
// kill -9 of the writer loses at most the open transaction and never the file.
// metadata.yaml is written when the bag is opened and rewritten atomically
// (write + rename) every `metadata_period_s` and at close, so a crashed bag
// still opens with `ros2 bag info/play`.
//
// Thread safety: every public member function may be called from any thread
// (DDS listener threads write concurrently); an internal mutex serialises them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pronk/bag/types.hpp"

namespace pronk::bag {

struct WriterOptions {
  double commit_period_s = 0.5;    ///< max age of the open transaction
  int commit_max_messages = 1000;  ///< max messages in one transaction
  double metadata_period_s = 1.0;  ///< metadata.yaml rewrite period
  std::string ros_distro;          ///< `schema.ros_distro`; empty -> $ROS_DISTRO or "humble"
};

class Writer {
 public:
  /// Creates DIR (must not exist, or be an empty directory) and the database.
  /// Throws std::runtime_error on failure.
  explicit Writer(const std::string& dir, WriterOptions options = {});
  ~Writer();  ///< close()s; never throws
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Registers a topic (idempotent for the same name). Returns its topics.id.
  int addTopic(const TopicInfo& topic);
  bool hasTopic(const std::string& name) const;

  /// Appends a message to a registered topic. `cdr` must include the 4-byte
  /// encapsulation header. Throws for an unknown topic or a payload < 4 bytes.
  void write(const std::string& topic, int64_t timestamp_ns, const uint8_t* cdr, size_t size);
  void write(const std::string& topic, int64_t timestamp_ns, const std::vector<uint8_t>& cdr) {
    write(topic, timestamp_ns, cdr.data(), cdr.size());
  }

  /// Commits the open transaction if it is older than the commit period and
  /// rewrites metadata.yaml when due; call it periodically when traffic may stop.
  void poll();
  /// Commits now and rewrites metadata.yaml.
  void flush();
  /// Commits, checkpoints the WAL back into the .db3 (journal_mode DELETE, so the
  /// bag is one file again), writes the final metadata.yaml. Idempotent.
  void close();

  const std::string& directory() const;
  std::string databasePath() const;
  uint64_t messageCount() const;    ///< messages written (committed or not)
  uint64_t committedCount() const;  ///< messages in committed transactions

  /// Current time as ns since the Unix epoch (the recorder's clock).
  static int64_t nowNs();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The exact statements rosbag2 Humble's SqliteStorage::initialize() executes
/// (schema version 3), in order. Exposed for the schema test.
const std::vector<std::string>& humbleSchemaStatements();

}  // namespace pronk::bag
