#include "client/station/mcap_output.h"

#include <utility>

#include "client/mcap_recording.h"
#include "client/station/file_outputs.h"

namespace uavtrack::client {
namespace {

class McapOutput : public FrameSink {
 public:
  McapOutput(std::string path, bool several) : path_(std::move(path)), several_(several) {}

  // Before the board, which keeps one sensor's frame of an instant: the
  // recording keeps every sensor's.
  absl::Status Received(const std::string& session, const v1::TrackFrame& frame) override {
    return recordings_.Record(PathForSession(path_, session, several_), session, frame);
  }
  absl::Status Close(const TrackBoard& /*board*/) override { return recordings_.CloseAll(); }

 private:
  const std::string path_;
  const bool several_;
  McapRecordings recordings_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeMcapOutput(std::string path, bool several) {
  return std::make_unique<McapOutput>(std::move(path), several);
}

}  // namespace uavtrack::client
