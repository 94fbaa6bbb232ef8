#include "lib/rosbag/sqlite_store.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosbag {
namespace {

struct SqliteCloser {
  void operator()(sqlite3* db) const { sqlite3_close(db); }
};
struct SqliteFinalizer {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using SqliteStatement = std::unique_ptr<sqlite3_stmt, SqliteFinalizer>;

// sqlite3 reports a file that is no database as SQLITE_NOTADB (the caller
// gave the wrong file) and damage as SQLITE_CORRUPT and the like.
absl::Status SqliteError(const std::string& where, sqlite3* db) {
  const int code = sqlite3_extended_errcode(db) & 0xff;
  const std::string text = absl::StrCat(where, ": sqlite3: ", sqlite3_errmsg(db));
  if (code == SQLITE_NOTADB) return absl::InvalidArgumentError(text);
  return absl::DataLossError(text);
}

std::string SqliteText(sqlite3_stmt* s, int column) {
  const unsigned char* text = sqlite3_column_text(s, column);
  if (text == nullptr) return "";
  return std::string(reinterpret_cast<const char*>(text), static_cast<size_t>(sqlite3_column_bytes(s, column)));
}

struct SqliteTopicRow {
  int64_t id = 0;
  Topic topic;
};

// One .db3 file: its connection, its topics by row id and its time span.
struct SqliteFile {
  std::string path;
  std::unique_ptr<sqlite3, SqliteCloser> db;
  std::vector<SqliteTopicRow> topics;
  std::map<int64_t, size_t> store_topic;  // topics.id -> index into the store's topics
  int64_t first_ns = 0;
  int64_t last_ns = 0;
  uint64_t messages = 0;
  SqliteStatement read_row;  // "SELECT topic_id, data FROM messages WHERE id = ?", used under the store's mutex
};

absl::StatusOr<SqliteStatement> SqlitePrepare(const SqliteFile& file, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(file.db.get(), sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    return SqliteError(file.path, file.db.get());
  }
  return SqliteStatement(s);
}

absl::StatusOr<std::set<std::string>> SqliteTables(const SqliteFile& file) {
  UAVTRACK_ASSIGN_OR_RETURN(SqliteStatement s, SqlitePrepare(file, "SELECT name FROM sqlite_master WHERE type='table'"));
  std::set<std::string> tables;
  int step;
  while ((step = sqlite3_step(s.get())) == SQLITE_ROW) tables.insert(SqliteText(s.get(), 0));
  if (step != SQLITE_DONE) return SqliteError(file.path, file.db.get());
  return tables;
}

// Iron and later store each type's full definition; only the "ros2msg"
// encoding is the .msg form Topic::definition holds (the others are IDL).
absl::StatusOr<std::map<std::string, std::string>> SqliteDefinitions(const SqliteFile& file) {
  UAVTRACK_ASSIGN_OR_RETURN(
      SqliteStatement s,
      SqlitePrepare(file, "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions"));
  std::map<std::string, std::string> definitions;
  int step;
  while ((step = sqlite3_step(s.get())) == SQLITE_ROW) {
    if (SqliteText(s.get(), 1) == "ros2msg") definitions[SqliteText(s.get(), 0)] = SqliteText(s.get(), 2);
  }
  if (step != SQLITE_DONE) return SqliteError(absl::StrCat(file.path, ": message_definitions"), file.db.get());
  return definitions;
}

absl::Status ReadSqliteTopics(SqliteFile& file, const std::map<std::string, std::string>& definitions) {
  UAVTRACK_ASSIGN_OR_RETURN(
      SqliteStatement s, SqlitePrepare(file, "SELECT id, name, type, serialization_format FROM topics ORDER BY id"));
  int step;
  while ((step = sqlite3_step(s.get())) == SQLITE_ROW) {
    SqliteTopicRow row;
    row.id = sqlite3_column_int64(s.get(), 0);
    row.topic.name = SqliteText(s.get(), 1);
    row.topic.type = SqliteText(s.get(), 2);
    row.topic.encoding = MessageEncoding::kCdr;
    const std::string format = SqliteText(s.get(), 3);
    if (format != "cdr") {
      return absl::InvalidArgumentError(absl::StrCat(file.path, ": topic ", row.topic.name, ": serialization format '",
                                                     format, "' (only cdr is read)"));
    }
    if (const auto d = definitions.find(row.topic.type); d != definitions.end()) row.topic.definition = d->second;
    file.topics.push_back(std::move(row));
  }
  if (step != SQLITE_DONE) return SqliteError(absl::StrCat(file.path, ": topics"), file.db.get());
  return absl::OkStatus();
}

absl::Status CountSqliteMessages(SqliteFile& file) {
  UAVTRACK_ASSIGN_OR_RETURN(
      SqliteStatement s,
      SqlitePrepare(file, "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id"));
  int step;
  while ((step = sqlite3_step(s.get())) == SQLITE_ROW) {
    const int64_t id = sqlite3_column_int64(s.get(), 0);
    auto row = std::find_if(file.topics.begin(), file.topics.end(), [&](const SqliteTopicRow& t) { return t.id == id; });
    if (row == file.topics.end()) {
      return absl::DataLossError(absl::StrCat(file.path, ": messages on topic id ", id, ", which topics does not list"));
    }
    row->topic.message_count = static_cast<uint64_t>(sqlite3_column_int64(s.get(), 1));
    row->topic.first_ns = sqlite3_column_int64(s.get(), 2);
    row->topic.last_ns = sqlite3_column_int64(s.get(), 3);
    file.first_ns = file.messages == 0 ? row->topic.first_ns : std::min(file.first_ns, row->topic.first_ns);
    file.last_ns = file.messages == 0 ? row->topic.last_ns : std::max(file.last_ns, row->topic.last_ns);
    file.messages += row->topic.message_count;
  }
  if (step != SQLITE_DONE) return SqliteError(absl::StrCat(file.path, ": messages"), file.db.get());
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<SqliteFile>> OpenSqliteFile(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such file"));
  }
  auto file = std::make_unique<SqliteFile>();
  file->path = path;
  sqlite3* db = nullptr;
  const int opened = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX, nullptr);
  file->db.reset(db);
  if (opened != SQLITE_OK) return SqliteError(path, db);
  // A 400 kB scan spans a hundred overflow pages; read through a memory map
  // they are copied, not read one pread(2) each (sqlite.org, "Memory-Mapped
  // I/O"). Where mmap is unavailable sqlite3 ignores the pragma.
  sqlite3_exec(db, "PRAGMA mmap_size = 1099511627776", nullptr, nullptr, nullptr);
  UAVTRACK_ASSIGN_OR_RETURN(const std::set<std::string> tables, SqliteTables(*file));
  if (tables.count("topics") == 0 || tables.count("messages") == 0) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": no topics and messages tables: not a rosbag2 sqlite3 file"));
  }
  std::map<std::string, std::string> definitions;
  if (tables.count("message_definitions") != 0) {
    UAVTRACK_ASSIGN_OR_RETURN(definitions, SqliteDefinitions(*file));
  }
  UAVTRACK_RETURN_IF_ERROR(ReadSqliteTopics(*file, definitions));
  UAVTRACK_RETURN_IF_ERROR(CountSqliteMessages(*file));
  UAVTRACK_ASSIGN_OR_RETURN(file->read_row, SqlitePrepare(*file, "SELECT topic_id, data FROM messages WHERE id = ?"));
  return file;
}

class SqliteStore final : public MessageStore {
 public:
  explicit SqliteStore(std::string name) : name_(std::move(name)) {}

  // Adds a file's topics to the store's (merged by name and type).
  void AddFile(std::unique_ptr<SqliteFile> file);

  const std::string& path() const override { return name_; }
  std::string_view format() const override { return "ROS 2 bag (sqlite3)"; }
  const std::vector<Topic>& topics() const override { return topics_; }
  absl::Status ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const override;
  absl::Status ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const override;

 private:
  absl::Status ForEachInFile(size_t file_index, const std::vector<bool>& chosen, const Visitor& each) const;

  const std::string name_;
  std::vector<std::unique_ptr<SqliteFile>> files_;
  std::vector<Topic> topics_;
  mutable absl::Mutex mu_;  // guards every file's read_row statement
};

void SqliteStore::AddFile(std::unique_ptr<SqliteFile> file) {
  for (const SqliteTopicRow& row : file->topics) {
    size_t index = 0;
    while (index < topics_.size() && (topics_[index].name != row.topic.name || topics_[index].type != row.topic.type)) {
      ++index;
    }
    if (index == topics_.size()) {
      topics_.push_back(row.topic);
      topics_.back().message_count = 0;
    }
    Topic& topic = topics_[index];
    if (topic.definition.empty()) topic.definition = row.topic.definition;
    if (row.topic.message_count > 0) {
      topic.first_ns = topic.message_count == 0 ? row.topic.first_ns : std::min(topic.first_ns, row.topic.first_ns);
      topic.last_ns = topic.message_count == 0 ? row.topic.last_ns : std::max(topic.last_ns, row.topic.last_ns);
      topic.message_count += row.topic.message_count;
    }
    file->store_topic[row.id] = index;
  }
  files_.push_back(std::move(file));
}

absl::Status SqliteStore::ForEachInFile(size_t file_index, const std::vector<bool>& chosen,
                                        const Visitor& each) const {
  const SqliteFile& file = *files_[file_index];
  std::vector<std::string> ids;
  for (const auto& [id, topic] : file.store_topic) {
    if (chosen[topic]) ids.push_back(absl::StrCat(id));
  }
  if (ids.empty()) return absl::OkStatus();
  // The timestamp index rosbag2 creates serves the order; ties in row order.
  UAVTRACK_ASSIGN_OR_RETURN(SqliteStatement s,
                            SqlitePrepare(file, absl::StrCat("SELECT id, topic_id, timestamp, data FROM messages "
                                                             "WHERE topic_id IN (", absl::StrJoin(ids, ","),
                                                             ") ORDER BY timestamp, id")));
  int64_t last_row = 0;
  int step;
  while ((step = sqlite3_step(s.get())) == SQLITE_ROW) {
    MessageRef ref;
    last_row = sqlite3_column_int64(s.get(), 0);
    ref.offset = static_cast<uint64_t>(last_row);
    ref.inner = file_index;
    ref.topic = file.store_topic.at(sqlite3_column_int64(s.get(), 1));
    ref.log_time_ns = sqlite3_column_int64(s.get(), 2);
    const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(s.get(), 3));
    ref.size = static_cast<uint32_t>(sqlite3_column_bytes(s.get(), 3));
    UAVTRACK_RETURN_IF_ERROR(each(ref, absl::MakeConstSpan(data, ref.size)));
  }
  if (step != SQLITE_DONE) {
    return SqliteError(absl::StrCat(file.path, ": messages: after row ", last_row), file.db.get());
  }
  return absl::OkStatus();
}

absl::Status SqliteStore::ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const {
  std::vector<bool> chosen(topics_.size(), false);
  for (size_t t : topics) {
    if (t >= topics_.size()) {
      return absl::InvalidArgumentError(absl::StrCat(name_, ": no topic ", t, " (", topics_.size(), " topics)"));
    }
    chosen[t] = true;
  }
  for (size_t f = 0; f < files_.size(); ++f) UAVTRACK_RETURN_IF_ERROR(ForEachInFile(f, chosen, each));
  return absl::OkStatus();
}

absl::Status SqliteStore::ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const {
  if (ref.inner >= files_.size() || ref.topic >= topics_.size()) {
    return absl::InvalidArgumentError(absl::StrCat(name_, ": message ref (file ", ref.inner, ", topic ", ref.topic,
                                                   ") is not from this bag"));
  }
  const SqliteFile& file = *files_[ref.inner];
  const std::string where = absl::StrCat(file.path, ": topic ", topics_[ref.topic].name, ": messages row ", ref.offset);
  absl::MutexLock lock(&mu_);
  sqlite3_stmt* s = file.read_row.get();
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, static_cast<int64_t>(ref.offset));
  const int step = sqlite3_step(s);
  if (step == SQLITE_DONE) return absl::NotFoundError(absl::StrCat(where, ": no such row"));
  if (step != SQLITE_ROW) return SqliteError(where, file.db.get());
  const auto topic = file.store_topic.find(sqlite3_column_int64(s, 0));
  if (topic == file.store_topic.end() || topic->second != ref.topic) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": the row is on another topic"));
  }
  const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(s, 1));
  out.assign(data, data + sqlite3_column_bytes(s, 1));
  sqlite3_reset(s);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<MessageStore>> OpenSqliteStore(const std::vector<std::string>& files,
                                                              const std::string& name) {
  if (files.empty()) return absl::InvalidArgumentError(absl::StrCat(name, ": no storage files"));
  auto store = std::make_unique<SqliteStore>(name);
  int64_t previous_last_ns = 0;
  for (size_t i = 0; i < files.size(); ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<SqliteFile> file, OpenSqliteFile(files[i]));
    // Files are visited one after another: their times must not overlap.
    if (i > 0 && file->messages > 0 && file->first_ns < previous_last_ns) {
      return absl::InvalidArgumentError(absl::StrCat(name, ": split bag of ", files.size(), " files whose times overlap (",
                                                     files[i], " starts before the previous file ends): not read"));
    }
    if (file->messages > 0) previous_last_ns = file->last_ns;
    store->AddFile(std::move(file));
  }
  return store;
}

}  // namespace uavtrack::rosbag
