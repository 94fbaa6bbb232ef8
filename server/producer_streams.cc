#include "server/producer_streams.h"

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"

namespace uavtrack::server {
namespace {

constexpr char kOnlyScans[] = "after the first message, every message is a scan";

// The read side of both producer calls, over the reactor type `Base` of the
// call. One read is outstanding at a time and nothing else runs between its
// completion and the next read but the scan's pass on a worker, so the
// members below are only ever touched by one thread at a time.
template <class Base>
class ProducerStream : public Base {
 public:
  void OnReadDone(bool ok) final {
    if (!ok) {
      if (hosted_ == nullptr) return this->Finish(grpc::Status::OK);  // an empty stream
      return ReadsEnded();
    }
    if (hosted_ == nullptr) return Open();
    if (!request_.has_scan()) return Refuse(absl::InvalidArgumentError(kOnlyScans));
    hosted_->passes().Post(core_.workers(), [this] { ScanDone(core_.Submit(*hosted_, request_.scan())); });
  }

 protected:
  ProducerStream(ServiceCore& core, grpc::CallbackServerContext* context, std::string kind)
      : core_(core), context_(*context), kind_(std::move(kind)) {
    ReadNext();
  }

  void ReadNext() { this->StartRead(&request_); }
  grpc::Status ReadsRanOut() { return StreamEnd(context_, core_.shutting_down()); }

  // On a worker: what became of the scan just read.
  virtual void ScanDone(absl::StatusOr<std::vector<v1::TrackFrame>> frames) = 0;
  // The client will send no more (it closed its side, left, or the server
  // cut the call).
  virtual void ReadsEnded() = 0;
  // A message that is not a scan.
  virtual void Refuse(const absl::Status& why) = 0;

  ServiceCore& core_;
  grpc::CallbackServerContext& context_;
  std::shared_ptr<HostedSession> hosted_;
  std::optional<OpenStream> open_;

 private:
  void Open() {
    absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core_.OpenProducer(context_, request_);
    if (!hosted.ok()) return this->Finish(ToGrpc(hosted.status()));
    hosted_ = *std::move(hosted);
    open_.emplace(core_.registry(), *hosted_, kind_);
    ReadNext();
  }

  const std::string kind_;
  v1::ProcessRequest request_;  // the message being read, then processed
};

// Process: frames go back in order through an outbox with one write
// outstanding. The outbox is shared by the read side (which fills it) and
// the write completions (which empty it); the call finishes once the read
// side has ended and the outbox is empty.
class ProcessStream final : public ProducerStream<grpc::ServerBidiReactor<v1::ProcessRequest, v1::TrackFrame>> {
 public:
  ProcessStream(ServiceCore& core, grpc::CallbackServerContext* context) : ProducerStream(core, context, "Process") {}

  void OnWriteDone(bool ok) override;
  void OnDone() override { delete this; }

 private:
  // A client that reads no frames stops being read once this many wait.
  static constexpr size_t kMaxWaitingFrames = 8;

  void ScanDone(absl::StatusOr<std::vector<v1::TrackFrame>> frames) override;
  void ReadsEnded() override;
  void Refuse(const absl::Status& why) override { EndWith(open_->End(context_, why)); }

  // Queues frames and starts writing them; false once a write failed.
  bool Send(std::vector<v1::TrackFrame> frames) ABSL_LOCKS_EXCLUDED(mutex_);
  // Finishes with `status` now, or after the last queued frame is written.
  void EndWith(grpc::Status status) ABSL_LOCKS_EXCLUDED(mutex_);
  static grpc::Status ClientLeft() { return grpc::Status(grpc::StatusCode::CANCELLED, "the client left"); }

  absl::Mutex mutex_;
  // References stay valid while others are appended (std::deque): the
  // front is being written until its OnWriteDone.
  std::deque<v1::TrackFrame> outbox_ ABSL_GUARDED_BY(mutex_);
  bool writing_ ABSL_GUARDED_BY(mutex_) = false;
  bool write_failed_ ABSL_GUARDED_BY(mutex_) = false;
  bool read_deferred_ ABSL_GUARDED_BY(mutex_) = false;
  std::optional<grpc::Status> ending_ ABSL_GUARDED_BY(mutex_);
};

void ProcessStream::ScanDone(absl::StatusOr<std::vector<v1::TrackFrame>> frames) {
  if (!frames.ok()) return EndWith(open_->End(context_, frames.status()));
  if (!Send(*std::move(frames))) return EndWith(open_->End(ClientLeft()));
  {
    absl::MutexLock lock(&mutex_);
    if (outbox_.size() > kMaxWaitingFrames) {
      read_deferred_ = true;  // OnWriteDone reads on
      return;
    }
  }
  ReadNext();
}

void ProcessStream::ReadsEnded() {
  const grpc::Status end = ReadsRanOut();
  if (!end.ok()) return EndWith(open_->End(end));
  // A half-close is the end of the client's scans: what the session still
  // holds for re-ordering is processed now and comes back on this stream.
  hosted_->passes().Post(core_.workers(), [this] {
    const bool sent = Send(hosted_->Flush());
    EndWith(open_->End(sent ? grpc::Status::OK : ClientLeft()));
  });
}

bool ProcessStream::Send(std::vector<v1::TrackFrame> frames) {
  const v1::TrackFrame* first = nullptr;
  {
    absl::MutexLock lock(&mutex_);
    if (write_failed_) return false;
    for (v1::TrackFrame& frame : frames) outbox_.push_back(std::move(frame));
    if (writing_ || outbox_.empty()) return true;
    writing_ = true;
    first = &outbox_.front();
  }
  StartWrite(first);
  return true;
}

void ProcessStream::OnWriteDone(bool ok) {
  const v1::TrackFrame* next = nullptr;
  std::optional<grpc::Status> finish;
  bool read_next = false;
  {
    absl::MutexLock lock(&mutex_);
    outbox_.pop_front();
    if (!ok) {
      write_failed_ = true;
      outbox_.clear();
    }
    if (!outbox_.empty()) {
      next = &outbox_.front();
    } else {
      writing_ = false;
      finish = ending_;
    }
    if (read_deferred_ && outbox_.size() <= kMaxWaitingFrames) {
      read_deferred_ = false;
      read_next = true;
    }
  }
  // The read side is idle while its read is deferred, and ending_ is set
  // only when it has ended: neither Finish nor a read can race this.
  if (finish) return Finish(*std::move(finish));
  if (next != nullptr) StartWrite(next);
  if (read_next) ReadNext();
}

void ProcessStream::EndWith(grpc::Status status) {
  {
    absl::MutexLock lock(&mutex_);
    ending_ = status;
    if (writing_) return;  // the last OnWriteDone finishes
  }
  Finish(std::move(status));
}

class PublishStream final : public ProducerStream<grpc::ServerReadReactor<v1::ProcessRequest>> {
 public:
  PublishStream(ServiceCore& core, grpc::CallbackServerContext* context, v1::PublishScansResponse* response)
      : ProducerStream(core, context, "PublishScans"), response_(*response) {}

  void OnDone() override { delete this; }

 private:
  void ScanDone(absl::StatusOr<std::vector<v1::TrackFrame>> frames) override {
    if (!frames.ok()) return Refuse(frames.status());
    response_.set_scans_accepted(response_.scans_accepted() + 1);
    ReadNext();
  }
  void ReadsEnded() override { Finish(open_->End(ReadsRanOut())); }
  // The count of what was taken goes into the status, its payloads kept.
  void Refuse(const absl::Status& why) override {
    absl::Status counted(why.code(), absl::StrCat(why.message(), " (", response_.scans_accepted(),
                                                  " scans of this stream were accepted before it)"));
    why.ForEachPayload([&](absl::string_view type, const absl::Cord& payload) { counted.SetPayload(type, payload); });
    Finish(open_->End(context_, counted));
  }

  v1::PublishScansResponse& response_;
};

}  // namespace

grpc::ServerBidiReactor<v1::ProcessRequest, v1::TrackFrame>* StartProcessStream(ServiceCore& core,
                                                                                grpc::CallbackServerContext* context) {
  return new ProcessStream(core, context);
}

grpc::ServerReadReactor<v1::ProcessRequest>* StartPublishStream(ServiceCore& core, grpc::CallbackServerContext* context,
                                                                v1::PublishScansResponse* response) {
  return new PublishStream(core, context, response);
}

}  // namespace uavtrack::server
