// rosbag2 sqlite3 reader: a bag directory (metadata.yaml + .db3 files), a
// directory without metadata.yaml (every *.db3 in it), or a lone .db3 file.
// Reads schema versions 2..4 (Humble writes 3, Jazzy 4), also from a database
// left in WAL mode by a crashed writer. Messages come in timestamp order.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pronk/bag/types.hpp"

namespace pronk::bag {

class Reader {
 public:
  /// Throws std::runtime_error if `path` is not a readable bag.
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::vector<TopicInfo>& topics() const;
  const TopicInfo* topic(const std::string& name) const;
  BagSummary summary() const;

  /// Restricts iteration to these topic names (empty = all); restarts iteration.
  /// Throws if a name is not in the bag.
  void setTopicFilter(const std::set<std::string>& names);
  /// Next message in timestamp order (ties: insertion order), or nullopt at the end.
  std::optional<BagMessage> next();
  /// Starts again from the first message.
  void rewind();

  /// Reads every (filtered) message.
  std::vector<BagMessage> readAll();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::bag
