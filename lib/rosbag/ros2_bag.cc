#include "lib/rosbag/ros2_bag.h"

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/strings/strip.h"
#include "lib/core/status_macros.h"
#include "lib/rosbag/mcap_store.h"
#include "lib/rosbag/sqlite_store.h"

namespace uavtrack::rosbag {
namespace {

constexpr char kRos2MetadataName[] = "metadata.yaml";
constexpr char kRos2MetadataRoot[] = "rosbag2_bagfile_information:";
// The first 16 bytes of every sqlite3 database (sqlite.org, "Database File
// Format", 1.3).
constexpr absl::string_view kSqliteMagic("SQLite format 3\0", 16);

bool Ros2IsDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool Ros2IsFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool Ros2StartsWithSqliteMagic(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  char head[16];
  const size_t got = std::fread(head, 1, sizeof head, f);
  std::fclose(f);
  return got == sizeof head && absl::string_view(head, sizeof head) == kSqliteMagic;
}

absl::string_view Ros2Basename(absl::string_view path) {
  const size_t slash = path.rfind('/');
  return slash == absl::string_view::npos ? path : path.substr(slash + 1);
}

std::string Ros2Parent(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

// The keys of metadata.yaml this reader needs.
struct Ros2Metadata {
  std::string storage_identifier;
  std::vector<std::string> relative_file_paths;
  std::string compression_format;
};

// A YAML scalar as rosbag2 writes one: plain, or in single or double quotes.
std::string Ros2Scalar(absl::string_view value) {
  value = absl::StripAsciiWhitespace(value);
  if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front()) {
    value = value.substr(1, value.size() - 2);
  }
  return std::string(value);
}

size_t Ros2Indent(absl::string_view line) {
  size_t n = 0;
  while (n < line.size() && line[n] == ' ') ++n;
  return n;
}

// relative_file_paths as a flow sequence, "[a.db3, b.db3]".
void Ros2FlowList(absl::string_view value, std::vector<std::string>* out) {
  value = absl::StripSuffix(absl::StripPrefix(absl::StripAsciiWhitespace(value), "["), "]");
  for (absl::string_view item : absl::StrSplit(value, ',', absl::SkipWhitespace())) out->push_back(Ros2Scalar(item));
}

// Reads the block-style YAML rosbag2 writes: the root key, keys indented by
// two under it, relative_file_paths' items as "- name" lines below it. Other
// keys and deeper structure (topics, durations) are skipped.
absl::StatusOr<Ros2Metadata> ParseRos2Metadata(const std::string& text, const std::string& path) {
  Ros2Metadata metadata;
  bool in_root = false, in_files = false;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    line = absl::StripSuffix(line, "\r");
    absl::string_view content = absl::StripAsciiWhitespace(line);
    if (content.empty() || content.front() == '#') continue;
    const size_t indent = Ros2Indent(line);
    if (!in_root) {
      if (indent != 0 || content != kRos2MetadataRoot) {
        return absl::InvalidArgumentError(absl::StrCat(path, ": not rosbag2 metadata (no ", kRos2MetadataRoot, ")"));
      }
      in_root = true;
      continue;
    }
    if (in_files && indent >= 2 && absl::ConsumePrefix(&content, "-")) {
      metadata.relative_file_paths.push_back(Ros2Scalar(content));
      continue;
    }
    in_files = false;
    if (indent != 2) continue;
    const size_t colon = content.find(':');
    if (colon == absl::string_view::npos) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": line \"", content, "\": expected \"key: value\""));
    }
    const absl::string_view key = content.substr(0, colon);
    const absl::string_view value = content.substr(colon + 1);
    if (key == "storage_identifier") metadata.storage_identifier = Ros2Scalar(value);
    if (key == "compression_format") metadata.compression_format = Ros2Scalar(value);
    if (key == "relative_file_paths") {
      if (absl::StripAsciiWhitespace(value).empty()) in_files = true;
      Ros2FlowList(value, &metadata.relative_file_paths);
    }
  }
  if (metadata.storage_identifier.empty() || metadata.relative_file_paths.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": rosbag2 metadata without storage_identifier or relative_file_paths"));
  }
  return metadata;
}

// A listed file, relative to the bag folder; Foxy's rosbag2 wrote the paths
// relative to the folder's parent ("bag/bag_0.db3").
absl::StatusOr<std::string> Ros2StorageFile(const std::string& dir, const std::string& relative,
                                            const std::string& metadata_path) {
  if (!relative.empty() && relative.front() == '/' && Ros2IsFile(relative)) return relative;
  const std::string in_dir = absl::StrCat(dir, "/", relative);
  if (Ros2IsFile(in_dir)) return in_dir;
  const std::string in_parent = absl::StrCat(Ros2Parent(dir), "/", relative);
  if (Ros2IsFile(in_parent)) return in_parent;
  return absl::NotFoundError(absl::StrCat(metadata_path, ": lists storage file ", relative, ", not found in ", dir));
}

absl::StatusOr<std::unique_ptr<MessageStore>> OpenRos2BagFolder(const std::string& dir) {
  const std::string metadata_path = absl::StrCat(dir, "/", kRos2MetadataName);
  std::ifstream in(metadata_path);
  if (!in) return absl::NotFoundError(absl::StrCat(metadata_path, ": cannot open (no ROS 2 bag folder)"));
  std::stringstream text;
  text << in.rdbuf();
  UAVTRACK_ASSIGN_OR_RETURN(const Ros2Metadata metadata, ParseRos2Metadata(text.str(), metadata_path));
  if (!metadata.compression_format.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(metadata_path, ": a compressed bag (", metadata.compression_format,
                                                   "); decompress it first"));
  }
  std::vector<std::string> files;
  for (const std::string& relative : metadata.relative_file_paths) {
    UAVTRACK_ASSIGN_OR_RETURN(std::string file, Ros2StorageFile(dir, relative, metadata_path));
    files.push_back(std::move(file));
  }
  if (metadata.storage_identifier == "sqlite3") return OpenSqliteStore(files, dir);
  if (metadata.storage_identifier == "mcap") {
    if (files.size() != 1) {
      return absl::InvalidArgumentError(
          absl::StrCat(metadata_path, ": a split MCAP bag of ", files.size(), " files (one file is read)"));
    }
    return OpenMcapStore(files.front(), "ROS 2 bag (MCAP)");
  }
  return absl::InvalidArgumentError(absl::StrCat(metadata_path, ": storage '", metadata.storage_identifier,
                                                 "' (sqlite3 and mcap are read)"));
}

}  // namespace

bool IsRos2BagDir(const std::string& path) {
  if (Ros2IsDirectory(path)) return Ros2IsFile(absl::StrCat(path, "/", kRos2MetadataName));
  if (!Ros2IsFile(path)) return false;
  return Ros2Basename(path) == kRos2MetadataName || Ros2StartsWithSqliteMagic(path);
}

absl::StatusOr<std::unique_ptr<MessageStore>> OpenRos2Bag(const std::string& path) {
  if (Ros2IsDirectory(path)) return OpenRos2BagFolder(path);
  if (!Ros2IsFile(path)) return absl::NotFoundError(absl::StrCat(path, ": no such file or folder"));
  if (Ros2Basename(path) == kRos2MetadataName) return OpenRos2BagFolder(Ros2Parent(path));
  if (Ros2StartsWithSqliteMagic(path)) return OpenSqliteStore({path}, path);
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": not a ROS 2 bag (neither a folder with metadata.yaml nor an sqlite3 file)"));
}

}  // namespace uavtrack::rosbag
