// Fuzzes lib/rosbag's ROS 1 bag reader (OpenRos1Store: its record layout
// checks, then Debian's librosbag), the code that reads bag files users
// hand the tools. Each input is written to a file (librosbag reads files
// only), opened, and every message read twice. Checked besides crashes:
//   - no exception crosses the API (librosbag throws; the store catches);
//   - an error names the file;
//   - an opened bag's messages come in log-time order, as many as its
//     topics count, each ReadMessage giving the bytes ForEachMessage gave.
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "lib/rosbag/ros1_store.h"

namespace uavtrack::fuzz {
namespace {

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "ros1_bag_fuzzer: %s\n", what);
  __builtin_trap();
}

void Require(bool condition, const char* what) {
  if (!condition) Fail(what);
}

// One file per process, rewritten for every input.
const std::string& InputPath() {
  static const std::string* path = [] {
    const char* dir = std::getenv("TMPDIR");
    return new std::string(std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/ros1_bag_fuzzer_" +
                           std::to_string(::getpid()) + ".bag");
  }();
  return *path;
}

void WriteInput(const uint8_t* data, size_t size) {
  std::FILE* f = std::fopen(InputPath().c_str(), "wb");
  Require(f != nullptr, "cannot write the input file");
  Require(std::fwrite(data, 1, size, f) == size, "cannot write the input file");
  std::fclose(f);
}

void CheckMessages(const rosbag::MessageStore& store) {
  std::vector<size_t> all;
  uint64_t counted = 0;
  for (size_t i = 0; i < store.topics().size(); ++i) {
    all.push_back(i);
    counted += store.topics()[i].message_count;
  }
  uint64_t seen = 0;
  int64_t last_ns = INT64_MIN;
  std::vector<uint8_t> again;
  const absl::Status s = store.ForEachMessage(all, [&](const rosbag::MessageRef& ref, absl::Span<const uint8_t> bytes) {
    Require(ref.log_time_ns >= last_ns, "messages out of log-time order");
    last_ns = ref.log_time_ns;
    ++seen;
    Require(ref.size == bytes.size(), "ref size differs from the bytes");
    const absl::Status read = store.ReadMessage(ref, again);
    if (read.ok()) {
      Require(again.size() == bytes.size() && std::equal(again.begin(), again.end(), bytes.begin()),
              "ReadMessage differs from ForEachMessage");
    }
    return absl::OkStatus();
  });
  if (s.ok()) {
    Require(seen == counted, "message count differs from the topics' counts");
  } else {
    Require(s.message().find(store.path()) != std::string::npos, "read error without the file name");
  }
}

void CheckBag(const uint8_t* data, size_t size) {
  WriteInput(data, size);
  try {
    absl::StatusOr<std::unique_ptr<rosbag::MessageStore>> store = rosbag::OpenRos1Store(InputPath());
    if (!store.ok()) {
      Require(store.status().message().find(InputPath()) != std::string::npos, "open error without the file name");
      return;
    }
    CheckMessages(**store);
  } catch (...) {
    Fail("an exception crossed the API");
  }
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uavtrack::fuzz::CheckBag(data, size);
  return 0;
}
