// Fuzzes lib/mcap's McapReader, which reads recordings from outside: the
// input is one MCAP file, read from memory (McapReader::FromBuffer). Open
// may refuse it; otherwise every message is visited in log-time order and
// read again by its location. Checked besides crashes and sanitizer
// reports:
//   - every error (Open's, damage(), ForEachMessage's) names the file;
//   - ForEachMessage visits messages in non-decreasing log time, each on a
//     channel the reader lists, and when it succeeds, as many per channel
//     as StatsOf counts;
//   - ReadMessage of a visited location gives the visited bytes again.
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <vector>

#include "lib/mcap/mcap_reader.h"

namespace uavtrack::fuzz {
namespace {

constexpr char kName[] = "fuzz.mcap";

[[noreturn]] void McapFail(const char* what) {
  std::fprintf(stderr, "mcap_reader_fuzzer: %s\n", what);
  __builtin_trap();
}

void McapRequire(bool condition, const char* what) {
  if (!condition) McapFail(what);
}

bool NamesTheFile(const absl::Status& s) { return s.ok() || s.message().find(kName) != absl::string_view::npos; }

struct Visited {
  mcap::MessageLocation location;
  std::vector<uint8_t> data;
};

void CheckMcap(const uint8_t* data, size_t size) {
  absl::StatusOr<std::unique_ptr<mcap::McapReader>> opened =
      mcap::McapReader::FromBuffer(std::vector<uint8_t>(data, data + size), kName);
  if (!opened.ok()) {
    McapRequire(NamesTheFile(opened.status()), "an Open error without the file's name");
    return;
  }
  const mcap::McapReader& reader = **opened;
  McapRequire(NamesTheFile(reader.damage()), "damage() without the file's name");
  std::vector<uint16_t> ids;
  for (const mcap::Channel& c : reader.channels()) ids.push_back(c.id);
  std::vector<Visited> visited;
  std::map<uint16_t, uint64_t> counts;
  uint64_t last_time = 0;
  const absl::Status all = reader.ForEachMessage(ids, [&](const mcap::MessageView& m) {
    McapRequire(reader.FindChannel(m.channel_id) != nullptr, "a message on an unlisted channel");
    McapRequire(m.log_time >= last_time, "log times out of order");
    last_time = m.log_time;
    ++counts[m.channel_id];
    visited.push_back({m.location, std::vector<uint8_t>(m.data.begin(), m.data.end())});
    return absl::OkStatus();
  });
  McapRequire(NamesTheFile(all), "a ForEachMessage error without the file's name");
  if (all.ok()) {
    for (const uint16_t id : ids) McapRequire(counts[id] == reader.StatsOf(id).message_count, "counts differ");
  }
  std::vector<uint8_t> again;
  for (const Visited& v : visited) {
    const absl::Status read = reader.ReadMessage(v.location, again);
    McapRequire(read.ok(), "a visited message cannot be read again");
    McapRequire(again == v.data, "a message read again differs");
  }
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  uavtrack::fuzz::CheckMcap(data, size);
  return 0;
}
