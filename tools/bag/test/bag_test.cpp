// pronk::bag: rosbag2 sqlite3 writer/reader round trip, Humble schema, crash safety.
// Size (~530 lines): the crash-safety cases need the forked-writer helpers defined here.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "pronk/bag/reader.hpp"
#include "pronk/bag/writer.hpp"
#include "pronk/testing/interrupted_write.hpp"

namespace fs = std::filesystem;
using namespace pronk::bag;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path base =
      fs::temp_directory_path() / ("pronk_bag_test_" + std::to_string(::getpid()));
  fs::create_directories(base);
  const fs::path p = base / name;
  fs::remove_all(p);
  return p;
}

std::vector<uint8_t> payload(uint32_t i, size_t extra = 8) {
  std::vector<uint8_t> v = {0x00, 0x01, 0x00, 0x00};  // CDR_LE encapsulation header
  for (int b = 0; b < 4; ++b) v.push_back(static_cast<uint8_t>(i >> (8 * b)));
  for (size_t k = 0; k < extra; ++k) v.push_back(static_cast<uint8_t>(i * 7 + k));
  return v;
}

uint32_t indexOf(const std::vector<uint8_t>& v) {
  return static_cast<uint32_t>(v[4]) | static_cast<uint32_t>(v[5]) << 8 |
         static_cast<uint32_t>(v[6]) << 16 | static_cast<uint32_t>(v[7]) << 24;
}

std::vector<std::string> sqlColumn(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::string> out;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const auto* t = sqlite3_column_text(st, 0);
    out.emplace_back(t ? reinterpret_cast<const char*>(t) : "");
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TopicInfo topic(const std::string& name, int reliability, int durability) {
  TopicInfo t;
  t.name = name;
  t.type = "pronk_msgs/msg/JointState";
  QosProfile q;
  q.reliability = reliability;
  q.durability = durability;
  t.offered_qos = {q};
  return t;
}

}  // namespace

TEST(BagQos, HumbleStringExact) {
  // The string rosbag2 Humble stores for a default (reliable, volatile) publisher.
  const std::string expected =
      "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: "
      "9223372036\n"
      "    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: "
      "1\n"
      "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n"
      "  avoid_ros_namespace_conventions: false";
  EXPECT_EQ(qosProfilesToYaml({QosProfile{}}), expected);
  const auto back = qosProfilesFromYaml(expected);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0] == QosProfile{});
  EXPECT_TRUE(qosProfilesFromYaml("").empty());
}

TEST(BagQos, RoundTripAndJazzyStrings) {
  QosProfile a;
  a.history = QosProfile::kKeepLast;
  a.depth = 7;
  a.reliability = QosProfile::kBestEffort;
  a.durability = QosProfile::kTransientLocal;
  a.deadline = RmwDuration::fromSeconds(0.25);
  QosProfile b;
  b.liveliness = QosProfile::kManualByTopic;
  const auto back = qosProfilesFromYaml(qosProfilesToYaml({a, b}));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[0] == a);
  EXPECT_TRUE(back[1] == b);
  EXPECT_EQ(back[0].deadline.nsec, 250000000);
  // Jazzy metadata v9 style (string enums).
  const auto j = qosProfilesFromYaml(
      "- history: keep_last\n  depth: 1\n  reliability: best_effort\n  durability: "
      "transient_local\n"
      "  liveliness: automatic\n");
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0].history, QosProfile::kKeepLast);
  EXPECT_EQ(j[0].reliability, QosProfile::kBestEffort);
  EXPECT_EQ(j[0].durability, QosProfile::kTransientLocal);
  EXPECT_THROW(qosProfilesFromYaml("- reliability: sometimes\n"), std::runtime_error);
  EXPECT_THROW(qosProfilesFromYaml("history: 1\n"), std::runtime_error);
}

TEST(BagSchema, MatchesRosbag2HumbleExactly) {
  const fs::path dir = freshDir("schema_bag");
  { Writer w(dir.string()); }
  const std::string db = (dir / "schema_bag_0.db3").string();
  ASSERT_TRUE(fs::exists(db));
  // sqlite_master keeps the CREATE statements as executed (without the ';'); these are the
  // statements of rosbag2_storage_default_plugins@humble SqliteStorage::initialize().
  const std::vector<std::string> expected = {
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL)",
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata "
      "TEXT NOT NULL)",
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL)",
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER "
      "NOT NULL, "
      "data BLOB NOT NULL)",
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC)",
  };
  EXPECT_EQ(sqlColumn(db, "SELECT sql FROM sqlite_master ORDER BY rowid;"), expected);
  EXPECT_EQ(sqlColumn(db, "SELECT schema_version || ',' || ros_distro FROM schema;").size(), 1u);
  EXPECT_EQ(sqlColumn(db, "SELECT schema_version FROM schema;").at(0), "3");
  EXPECT_EQ(sqlColumn(db, "PRAGMA journal_mode;").at(0), "delete");  // closed bag = one file
  EXPECT_FALSE(fs::exists(db + "-wal"));
  // The Humble reader's query must run on it.
  EXPECT_TRUE(sqlColumn(db,
                        "SELECT data, timestamp, topics.name FROM messages JOIN topics ON "
                        "messages.topic_id = topics.id ORDER BY messages.timestamp;")
                  .empty());
}

TEST(BagRoundTrip, WriteReadInfoFilterMetadata) {
  const fs::path dir = freshDir("rt_bag");
  std::map<std::string, std::vector<std::pair<int64_t, std::vector<uint8_t>>>> sent;
  {
    Writer w(dir.string());
    EXPECT_EQ(w.addTopic(topic("/joint_states", 1, 2)), 1);
    EXPECT_EQ(w.addTopic(topic("/plan", 1, 1)), 2);
    EXPECT_EQ(w.addTopic(topic("/plan", 1, 1)), 2);  // idempotent
    const int64_t t0 = 1700000000000000000LL;
    for (uint32_t i = 0; i < 500; ++i) {
      // out-of-order timestamps on purpose: the reader must sort by timestamp
      const int64_t ts = t0 + static_cast<int64_t>(i) * 1000000 + ((i % 2) ? -500000 : 0);
      const std::string name = (i % 5 == 0) ? "/plan" : "/joint_states";
      const auto data = payload(i, i % 13);
      w.write(name, ts, data);
      sent[name].emplace_back(ts, data);
    }
    EXPECT_THROW(w.write("/nope", t0, payload(0)), std::invalid_argument);
    EXPECT_THROW(w.write("/plan", t0, std::vector<uint8_t>{0, 1}), std::invalid_argument);
    EXPECT_EQ(w.messageCount(), 500u);
  }
  Reader r(dir.string());
  ASSERT_EQ(r.topics().size(), 2u);
  EXPECT_EQ(r.topics()[0].name, "/joint_states");
  EXPECT_EQ(r.topic("/plan")->offered_qos.at(0).durability, QosProfile::kTransientLocal);
  const auto all = r.readAll();
  ASSERT_EQ(all.size(), 500u);
  for (size_t i = 1; i < all.size(); ++i) ASSERT_LE(all[i - 1].timestamp_ns, all[i].timestamp_ns);
  std::map<std::string, size_t> seen;
  for (const auto& m : all) {
    const auto& [ts, data] = sent[m.topic].at(seen[m.topic]++);  // per-topic order preserved
    ASSERT_EQ(m.timestamp_ns, ts);
    ASSERT_EQ(m.data, data);
  }
  r.setTopicFilter({"/plan"});
  size_t n_plan = 0;
  while (auto m = r.next()) {
    ASSERT_EQ(m->topic, "/plan");
    ++n_plan;
  }
  EXPECT_EQ(n_plan, 100u);
  EXPECT_THROW(r.setTopicFilter({"/missing"}), std::invalid_argument);

  const BagSummary s = r.summary();
  EXPECT_EQ(s.message_count, 500u);
  EXPECT_EQ(s.schema_version, 3);
  EXPECT_TRUE(s.has_metadata_yaml);
  EXPECT_EQ(s.files, std::vector<std::string>{"rt_bag_0.db3"});
  EXPECT_EQ(s.starting_time_ns, all.front().timestamp_ns);
  EXPECT_EQ(s.duration_ns, all.back().timestamp_ns - all.front().timestamp_ns);
  const std::string text = formatSummary(s);
  EXPECT_NE(text.find("Messages:          500"), std::string::npos) << text;
  EXPECT_NE(text.find("Topic: /plan | Type: pronk_msgs/msg/JointState | Count: 100 | Serialization "
                      "Format: cdr"),
            std::string::npos)
      << text;

  // metadata.yaml: version 5, QoS as a YAML string with int enums, counts and files.
  const YAML::Node info =
      YAML::LoadFile((dir / "metadata.yaml").string())["rosbag2_bagfile_information"];
  EXPECT_EQ(info["version"].as<int>(), 5);
  EXPECT_EQ(info["storage_identifier"].as<std::string>(), "sqlite3");
  EXPECT_EQ(info["message_count"].as<uint64_t>(), 500u);
  EXPECT_EQ(info["starting_time"]["nanoseconds_since_epoch"].as<int64_t>(), s.starting_time_ns);
  EXPECT_EQ(info["duration"]["nanoseconds"].as<int64_t>(), s.duration_ns);
  EXPECT_EQ(info["relative_file_paths"][0].as<std::string>(), "rt_bag_0.db3");
  EXPECT_EQ(info["files"][0]["path"].as<std::string>(), "rt_bag_0.db3");
  EXPECT_EQ(info["files"][0]["message_count"].as<uint64_t>(), 500u);
  EXPECT_EQ(info["compression_format"].as<std::string>(), "");
  const YAML::Node t1 = info["topics_with_message_count"][1];
  EXPECT_EQ(t1["message_count"].as<uint64_t>(), 100u);
  ASSERT_TRUE(t1["topic_metadata"]["offered_qos_profiles"].IsScalar());
  const auto qos =
      qosProfilesFromYaml(t1["topic_metadata"]["offered_qos_profiles"].as<std::string>());
  ASSERT_EQ(qos.size(), 1u);
  EXPECT_EQ(qos[0].durability, 1);
  EXPECT_NE(t1["topic_metadata"]["offered_qos_profiles"].as<std::string>().find("durability: 1"),
            std::string::npos);

  // A lone .db3 (no metadata.yaml) opens too, as in ros2 bag.
  const fs::path lone = freshDir("lone");
  fs::create_directories(lone);
  fs::copy_file(dir / "rt_bag_0.db3", lone / "x_0.db3");
  Reader r2((lone / "x_0.db3").string());
  EXPECT_EQ(r2.readAll().size(), 500u);
  Reader r3(lone.string());
  EXPECT_FALSE(r3.summary().has_metadata_yaml);
  EXPECT_EQ(r3.summary().message_count, 500u);
}

// A bag written by rosbag2 Jazzy (sqlite schema 4, QoS as string enums in the db) reads too.
TEST(BagReaderCompat, JazzySchema4LoneDb) {
  const fs::path dir = freshDir("jazzy_bag");
  fs::create_directories(dir);
  const std::string db = (dir / "jazzy_bag_0.db3").string();
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  const char* sql =
      "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
      "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,metadata "
      "TEXT NOT NULL);"
      "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
      "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,type_description_hash "
      "TEXT NOT NULL);"
      "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,encoding "
      "TEXT NOT NULL,"
      "encoded_message_definition TEXT NOT NULL,type_description_hash TEXT NOT NULL);"
      "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,timestamp INTEGER "
      "NOT NULL, "
      "data BLOB NOT NULL);"
      "CREATE INDEX timestamp_idx ON messages (timestamp ASC);"
      "INSERT INTO schema VALUES(4,'jazzy');"
      "INSERT INTO topics VALUES(1,'/chatter','std_msgs/msg/String','cdr',"
      "'- history: keep_last\n  depth: 10\n  reliability: best_effort\n  durability: "
      "volatile\n','RIHS01_x');"
      "INSERT INTO messages(topic_id,timestamp,data) "
      "VALUES(1,20,X'000100000600000068656C6C6F0000');"
      "INSERT INTO messages(topic_id,timestamp,data) VALUES(1,10,X'0001000003000000686900');";
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(h, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_close(h);
  Reader r(dir.string());
  ASSERT_EQ(r.topics().size(), 1u);
  EXPECT_EQ(r.topics()[0].type, "std_msgs/msg/String");
  ASSERT_EQ(r.topics()[0].offered_qos.size(), 1u);
  EXPECT_EQ(r.topics()[0].offered_qos[0].reliability, QosProfile::kBestEffort);
  EXPECT_EQ(r.topics()[0].offered_qos[0].depth, 10);
  const auto all = r.readAll();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].timestamp_ns, 10);
  EXPECT_EQ(all[0].data.size(), 11u);
  const BagSummary s = r.summary();
  EXPECT_EQ(s.schema_version, 4);
  EXPECT_EQ(s.ros_distro, "jazzy");
  EXPECT_EQ(s.duration_ns, 10);
}

TEST(BagBadInput, ClearErrors) {
  const fs::path dir = freshDir("bad");
  fs::create_directories(dir);
  { std::ofstream(dir / "junk.txt") << "x"; }
  EXPECT_THROW(Writer w(dir.string()), std::runtime_error);  // not empty
  EXPECT_THROW(Reader r((dir / "nothing").string()), std::runtime_error);
  EXPECT_THROW(Reader r(dir.string()), std::runtime_error);  // no .db3
  { std::ofstream(dir / "fake.db3") << "this is not sqlite"; }
  EXPECT_THROW(Reader r((dir / "fake.db3").string()), std::runtime_error);
  WriterOptions o;
  o.commit_period_s = 0;
  EXPECT_THROW(Writer w(freshDir("bad2").string(), o), std::invalid_argument);
}

// A writer process killed with SIGKILL mid-transaction leaves a bag that opens, passes
// integrity_check and holds every message committed before the kill, with no hole. No sleeps:
// the parent waits for the child's own commit counter (event), then kills it while it writes.
TEST(BagCrash, KillNineKeepsEveryCommittedMessage) {
  const fs::path dir = freshDir("crash_bag");
  struct Shared {
    std::atomic<uint64_t> written{0};
    std::atomic<uint64_t> committed{0};
  };
  auto* shared = static_cast<Shared*>(
      mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(shared, MAP_FAILED);
  new (shared) Shared();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      Writer w(dir.string());  // default options: commit every 0.5 s / 1000 messages
      w.addTopic(topic("/joint_states", 1, 2));
      for (uint32_t i = 0;; ++i) {
        w.write("/joint_states", Writer::nowNs(), payload(i, 64));
        shared->written.store(i + 1);
        shared->committed.store(w.committedCount());
      }
    } catch (...) {
      _exit(3);
    }
  }
  // Wait (generously) until at least two transactions are committed and a third is open.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(shared->committed.load() >= 2000 && shared->written.load() > shared->committed.load())) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "writer child made no progress";
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const uint64_t committed_before_kill = shared->committed.load();
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  const uint64_t written_at_kill = shared->written.load();

  const std::string db = (dir / "crash_bag_0.db3").string();
  EXPECT_TRUE(fs::exists(db + "-wal"));  // really crashed in WAL mode
  EXPECT_TRUE(fs::exists(dir / "metadata.yaml"));
  EXPECT_NO_THROW(YAML::LoadFile((dir / "metadata.yaml").string()));
  {
    Reader r(dir.string());
    const auto all = r.readAll();
    EXPECT_GE(all.size(), committed_before_kill);
    EXPECT_LE(all.size(), written_at_kill + 1);
    for (size_t i = 0; i < all.size(); ++i) {
      ASSERT_EQ(indexOf(all[i].data), i) << "hole in the recovered bag";
      ASSERT_EQ(all[i].data, payload(static_cast<uint32_t>(i), 64));
    }
    EXPECT_EQ(r.summary().message_count, all.size());
    std::printf("crash: %llu written at kill, %zu recovered, %llu committed before the kill\n",
                static_cast<unsigned long long>(written_at_kill), all.size(),
                static_cast<unsigned long long>(committed_before_kill));
  }
  EXPECT_EQ(sqlColumn(db, "PRAGMA integrity_check;"), std::vector<std::string>{"ok"});
  munmap(shared, sizeof(Shared));
}

// metadata.yaml is rewritten with write + rename: a writer killed in the middle of the rewrite
// (SIGXFSZ at a 512-byte file size limit) leaves the previous metadata.yaml intact.
TEST(BagCrash, MetadataRewriteIsAtomic) {
  const fs::path dir = freshDir("meta_atomic_bag");
  const fs::path expected = freshDir("meta_atomic_expected.yaml");
  Writer* w = nullptr;
  const int status = pronk::testing::runWithFileSizeLimit(
      512,
      [&] {
        w = new Writer(dir.string());  // never destroyed: the child dies
        for (const char* name : {"/pronk/joint_states_with_a_long_name", "/pronk/base_state_too",
                                 "/pronk/feedforward_profile_topic"}) {
          w->addTopic(topic(name, 1, 2));
          for (uint32_t i = 0; i < 10; ++i) w->write(name, 1000 + i, payload(i));
        }
        w->flush();
        fs::copy_file(dir / "metadata.yaml", expected);
      },
      [&] { w->flush(); });
  ASSERT_TRUE(pronk::testing::killedByFileSizeLimit(status)) << "status " << status;
  EXPECT_EQ(fs::file_size(dir / ".metadata.yaml.tmp"), 512u);  // really cut mid-rewrite
  const std::string before = pronk::testing::fileBytes(expected.string());
  ASSERT_GT(before.size(), 512u);
  EXPECT_EQ(pronk::testing::fileBytes((dir / "metadata.yaml").string()), before);
  Reader r(dir.string());
  EXPECT_TRUE(r.summary().has_metadata_yaml);
  EXPECT_EQ(r.summary().message_count, 30u);
}

namespace {
ino_t sys_stat(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? st.st_ino : 0;
}
uint64_t metadataCount(const fs::path& dir) {
  return YAML::LoadFile(
             (dir / "metadata.yaml").string())["rosbag2_bagfile_information"]["message_count"]
      .as<uint64_t>();
}
double since(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

// poll() commits the open transaction once it is commit_period_s old and rewrites metadata.yaml
// once it is metadata_period_s old: never before, and at the first poll after. Judged from the
// clock readings bracketing each event, so a loaded machine cannot make it fail.
TEST(BagWriter, PollCommitsAndRewritesMetadataInTheirWindows) {
  using Clock = std::chrono::steady_clock;
  const fs::path dir = freshDir("poll_bag");
  WriterOptions o;
  o.commit_period_s = 0.2;
  o.metadata_period_s = 0.5;
  Writer w(dir.string(), o);
  const auto a0 = Clock::now();
  w.addTopic(topic("/a", 1, 2));  // rewrites metadata.yaml (0 messages)
  const auto a1 = Clock::now();
  // Every rewrite renames a new file over metadata.yaml: a new inode marks the event.
  const auto inode = [&] { return sys_stat((dir / "metadata.yaml").string()); };
  const ino_t ino0 = inode();
  const auto w0 = Clock::now();
  w.write("/a", 1, payload(1));
  const auto w1 = Clock::now();
  bool committed = false, rewritten = false;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (!(committed && rewritten && metadataCount(dir) == 1)) {
    ASSERT_LT(Clock::now(), deadline);
    const auto s0 = Clock::now();
    w.poll();
    const auto s1 = Clock::now();
    if (!committed) {
      if (w.committedCount() == 1) {
        committed = true;
        EXPECT_GE(since(w0, s1), o.commit_period_s) << "committed early";
      } else {
        EXPECT_LT(since(w1, s0), o.commit_period_s) << "a due commit was not made";
      }
    }
    if (!rewritten) {
      if (inode() != ino0) {
        rewritten = true;
        EXPECT_GE(since(a0, s1), o.metadata_period_s) << "metadata rewritten early";
      } else {
        EXPECT_LT(since(a1, s0), o.metadata_period_s) << "a due metadata rewrite was not made";
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // pacing only
  }
  EXPECT_EQ(w.messageCount(), 1u);
}

// A split bag (name_0.db3, name_1.db3, no metadata.yaml) reads as one: topics merged by name
// (their ids differ per file), messages in timestamp order across files.
TEST(BagReader, SplitFilesMergeInTimestampOrder) {
  const fs::path a = freshDir("split_a"), b = freshDir("split_b"), dir = freshDir("split");
  {
    Writer w(a.string());
    w.addTopic(topic("/x", 1, 2));  // id 1 here
    w.addTopic(topic("/y", 1, 2));  // id 2 here
    for (uint32_t i = 0; i < 20; i += 2) w.write(i % 4 ? "/y" : "/x", 100 + i, payload(i));
  }
  {
    Writer w(b.string());
    w.addTopic(topic("/y", 1, 2));  // id 1 in this file
    w.addTopic(topic("/z", 1, 2));
    for (uint32_t i = 1; i < 20; i += 2) w.write(i % 3 ? "/y" : "/z", 100 + i, payload(i));
  }
  fs::create_directories(dir);
  fs::copy_file(b / "split_b_0.db3", dir / "split_1.db3");  // copied out of order on purpose
  fs::copy_file(a / "split_a_0.db3", dir / "split_0.db3");
  Reader r(dir.string());
  EXPECT_EQ(r.summary().files, (std::vector<std::string>{"split_0.db3", "split_1.db3"}));
  ASSERT_EQ(r.topics().size(), 3u);
  const auto all = r.readAll();
  ASSERT_EQ(all.size(), 20u);
  for (uint32_t i = 0; i < 20; ++i) {
    EXPECT_EQ(all[i].timestamp_ns, 100 + int64_t(i));
    EXPECT_EQ(indexOf(all[i].data), i);
    const std::string want = i % 2 == 0 ? (i % 4 ? "/y" : "/x") : (i % 3 ? "/y" : "/z");
    EXPECT_EQ(all[i].topic, want) << i;
  }
  r.setTopicFilter({"/y"});
  size_t n_y = 0;
  while (auto m = r.next()) {
    EXPECT_EQ(m->topic, "/y");
    ++n_y;
  }
  EXPECT_EQ(n_y, 5u + 7u);  // even 2 6 10 14 18; odd 1 5 7 11 13 17 19
  EXPECT_EQ(r.summary().message_count, 20u);
}

TEST(BagCli, InfoAndBadUsage) {
  const fs::path dir = freshDir("cli_bag");
  {
    Writer w(dir.string());
    w.addTopic(topic("/base_state", 2, 2));
    for (uint32_t i = 0; i < 42; ++i) w.write("/base_state", 1000 + i, payload(i));
  }
  auto run = [](const std::string& cmd, std::string* out) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    char buf[512];
    while (fgets(buf, sizeof buf, p)) *out += buf;
    return WEXITSTATUS(pclose(p));
  };
  std::string out;
  EXPECT_EQ(run(std::string(PRONK_BAG_EXE) + " info " + dir.string(), &out), 0);
  EXPECT_NE(out.find("Messages:          42"), std::string::npos) << out;
  EXPECT_NE(out.find("Topic: /base_state"), std::string::npos) << out;
  out.clear();
  EXPECT_EQ(run(std::string(PRONK_BAG_EXE) + " info /nonexistent/bag", &out), 2);
  out.clear();
  EXPECT_EQ(run(std::string(PRONK_BAG_EXE) + " frobnicate", &out), 2);
}

namespace {
// Removes this process's scratch directory after the run.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("pronk_bag_test_" + std::to_string(::getpid())),
                   ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);
}  // namespace
