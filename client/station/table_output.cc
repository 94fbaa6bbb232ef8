#include "client/station/table_output.h"

namespace uavtrack::client {
namespace {

class TableOutput : public FrameSink {
 public:
  explicit TableOutput(std::FILE* out) : out_(out) {}

  absl::Status Took(const std::string& /*session*/, const v1::TrackFrame& /*frame*/, const TrackBoard& board) override {
    std::fprintf(out_, "\x1b[H\x1b[2J%s", board.Table().c_str());
    std::fflush(out_);
    return absl::OkStatus();
  }

 private:
  std::FILE* const out_;
};

}  // namespace

std::unique_ptr<FrameSink> MakeTableOutput(std::FILE* out) { return std::make_unique<TableOutput>(out); }

}  // namespace uavtrack::client
