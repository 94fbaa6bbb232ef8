#include "server/subscriber_stream.h"

#include <chrono>
#include <memory>
#include <optional>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "lib/wire/service_metadata.h"

namespace uavtrack::server {
namespace {

// Owned by itself (self_) until OnDone; the subscription's FrameReady holds
// it only weakly, and may find it after OnDone, finished.
class SubscriberStream final : public grpc::ServerWriteReactor<v1::TrackFrame> {
 public:
  static grpc::ServerWriteReactor<v1::TrackFrame>* Start(ServiceCore& core, grpc::CallbackServerContext* context,
                                                         std::shared_ptr<HostedSession> hosted);

  void OnSendInitialMetadataDone(bool ok) override { WriteDone(ok); }
  void OnWriteDone(bool ok) override { WriteDone(ok); }
  void OnCancel() override;
  void OnDone() override;

 private:
  SubscriberStream(ServiceCore& core, grpc::CallbackServerContext* context, std::shared_ptr<HostedSession> hosted)
      : core_(core), context_(*context), hosted_(std::move(hosted)) {}

  // Writes the next frame if the stream is idle and one is waiting, or
  // finishes the call once the subscription is closed or the client left.
  void Pump() ABSL_LOCKS_EXCLUDED(mutex_);
  void WriteDone(bool ok) ABSL_LOCKS_EXCLUDED(mutex_);
  // The status of a stream the subscriber left (or the shutdown cut).
  grpc::Status Left();

  ServiceCore& core_;
  grpc::CallbackServerContext& context_;
  const std::shared_ptr<HostedSession> hosted_;
  std::shared_ptr<SubscriberStream> self_;
  // Set in Start before anything can call Pump past its first check.
  std::shared_ptr<Subscription> subscription_;
  std::optional<OpenStream> open_;

  absl::Mutex mutex_;
  // The initial metadata counts as a write: nothing is written before it.
  bool writing_ ABSL_GUARDED_BY(mutex_) = true;
  bool cancelled_ ABSL_GUARDED_BY(mutex_) = false;
  bool finished_ ABSL_GUARDED_BY(mutex_) = false;
  v1::TrackFrame frame_ ABSL_GUARDED_BY(mutex_);  // being written while writing_
};

grpc::ServerWriteReactor<v1::TrackFrame>* SubscriberStream::Start(ServiceCore& core,
                                                                  grpc::CallbackServerContext* context,
                                                                  std::shared_ptr<HostedSession> hosted) {
  std::shared_ptr<SubscriberStream> stream(new SubscriberStream(core, context, std::move(hosted)));
  stream->self_ = stream;
  absl::StatusOr<std::shared_ptr<Subscription>> subscription =
      stream->hosted_->broadcaster().Subscribe([weak = std::weak_ptr<SubscriberStream>(stream)] {
        if (std::shared_ptr<SubscriberStream> alive = weak.lock()) alive->Pump();
      });
  if (!subscription.ok()) {
    stream->Finish(CallStatus(*context, subscription.status()));
    return stream.get();
  }
  stream->subscription_ = *std::move(subscription);
  stream->open_.emplace(core.registry(), *stream->hosted_, "SubscribeTracks");
  context->AddInitialMetadata(wire::kSubscribedKey, "1");
  stream->StartSendInitialMetadata();
  return stream.get();
}

void SubscriberStream::Pump() {
  std::optional<grpc::Status> finish;
  const v1::TrackFrame* to_write = nullptr;
  {
    absl::MutexLock lock(&mutex_);
    if (writing_ || finished_) return;
    // Closed before Next: a closed subscription takes no more frames, so
    // an empty queue then means every frame was written.
    const bool closed = subscription_->closed();
    if (cancelled_) {
      finish = Left();
    } else if (std::optional<v1::TrackFrame> next = subscription_->Next(std::chrono::steady_clock::now())) {
      frame_ = *std::move(next);
      writing_ = true;
      to_write = &frame_;
    } else if (closed) {
      finish = CallStatus(context_, subscription_->status());
    } else {
      return;
    }
    finished_ = finish.has_value();
  }
  if (!finish) return StartWrite(to_write);
  // Unsubscribed before the end is logged and counted, so that whoever sees
  // the stream ended also sees the session without this subscriber.
  hosted_->broadcaster().Unsubscribe(subscription_);
  Finish(open_->End(*finish));
}

void SubscriberStream::WriteDone(bool ok) {
  {
    absl::MutexLock lock(&mutex_);
    writing_ = false;
    if (!ok) cancelled_ = true;
  }
  Pump();
}

void SubscriberStream::OnCancel() {
  {
    absl::MutexLock lock(&mutex_);
    cancelled_ = true;
  }
  Pump();
}

void SubscriberStream::OnDone() {
  std::shared_ptr<SubscriberStream> last = std::move(self_);  // frees this on return, unless a Pump holds it
}

grpc::Status SubscriberStream::Left() {
  if (core_.shutting_down()) return grpc::Status(grpc::StatusCode::UNAVAILABLE, kShuttingDown);
  return grpc::Status(grpc::StatusCode::CANCELLED, "the subscriber left");
}

}  // namespace

grpc::ServerWriteReactor<v1::TrackFrame>* StartSubscriberStream(ServiceCore& core, grpc::CallbackServerContext* context,
                                                                const v1::SessionRef& request) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core.FindNamed(*context, request.session_id());
  if (!hosted.ok()) return new Refusal<grpc::ServerWriteReactor<v1::TrackFrame>>(hosted.status());
  return SubscriberStream::Start(core, context, *std::move(hosted));
}

}  // namespace uavtrack::server
