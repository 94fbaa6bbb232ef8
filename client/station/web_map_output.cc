#include "client/station/web_map_output.h"

#include <httplib.h>

#include <optional>
#include <set>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "client/station/web_assets.h"
#include "client/station/web_map_access.h"
#include "client/station/web_map_queue.h"
#include "client/station/web_map_state.h"
#include "lib/http/exclusive_port.h"
#include "lib/http/listener_thread.h"

namespace uavtrack::client {
namespace {

// Every answer: no caching (the map is live), nothing loaded from elsewhere
// and no inline script (Content Security Policy Level 3), never framed, and
// no Referer that could carry a ?token= away.
httplib::Headers SecurityHeaders() {
  return {{"Content-Security-Policy",
           "default-src 'none'; script-src 'self'; style-src 'self'; connect-src 'self'; img-src 'self' data:; "
           "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"},
          {"X-Content-Type-Options", "nosniff"},
          {"Referrer-Policy", "no-referrer"},
          {"Cache-Control", "no-store"}};
}

std::string UrlHost(const std::string& host) { return host.find(':') == std::string::npos ? host : "[" + host + "]"; }

class WebMapOutput : public FrameSink {
 public:
  WebMapOutput(const WebMapOptions& options, HttpAddress address)
      : options_(options), address_(std::move(address)), state_(options.trail) {}
  ~WebMapOutput() override { Shutdown(); }

  absl::Status Listen(std::string* url);

  absl::Status Received(const std::string& session, const v1::TrackFrame& frame) override {
    absl::MutexLock lock(&mutex_);
    state_.Receive(session, frame);
    return absl::OkStatus();
  }
  absl::Status Took(const std::string& session, const v1::TrackFrame& frame, const TrackBoard&) override {
    absl::MutexLock lock(&mutex_);
    Publish("frame", state_.Take(session, frame, absl::Now()));
    return absl::OkStatus();
  }
  absl::Status Stats(const std::string& session, const v1::SessionStatsMessage& stats) override {
    absl::MutexLock lock(&mutex_);
    Publish("stats", state_.SetStats(session, stats));
    return absl::OkStatus();
  }
  absl::Status Tick(const TrackBoard&, absl::Time now) override {
    absl::MutexLock lock(&mutex_);
    if (!browsers_.empty()) Publish("heartbeat", state_.Heartbeat(now));
    return absl::OkStatus();
  }
  absl::Status Ended(const std::string& session, FollowEnd why, const TrackBoard&) override {
    // A station that stops closes the map's connections: the browsers show
    // the map as disconnected, not the session as ended.
    if (why == FollowEnd::kStopped) return absl::OkStatus();
    absl::MutexLock lock(&mutex_);
    Publish("ended", state_.End(session));
    return absl::OkStatus();
  }
  absl::Status Close(const TrackBoard&) override {
    Shutdown();
    return absl::OkStatus();
  }

 private:
  void Publish(absl::string_view kind, const std::string& json) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
    const auto event = std::make_shared<const std::string>(ServerSentEvent(kind, json));
    for (const std::shared_ptr<BrowserQueue>& browser : browsers_) browser->Push(event);
  }
  std::string SnapshotEvent() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
    return ServerSentEvent("snapshot", state_.Snapshot(absl::Now()));
  }
  void Route();
  httplib::Server::HandlerResponse Admit(const httplib::Request& request, httplib::Response& response) const;
  void ServeEvents(httplib::Response& response);
  // Writes what waits for one browser, after waiting up to a second for it,
  // and ends the stream once the station closes; false when the browser went
  // away.
  bool Stream(BrowserQueue& queue, httplib::DataSink& sink);
  void Shutdown();

  const WebMapOptions options_;
  const HttpAddress address_;
  std::optional<AccessPolicy> policy_;  // set before the listener starts, read-only after
  httplib::Server server_;
  http::ListenerThread listener_;  // after server_, which it runs

  mutable absl::Mutex mutex_;
  WebMapState state_ ABSL_GUARDED_BY(mutex_);
  std::set<std::shared_ptr<BrowserQueue>> browsers_ ABSL_GUARDED_BY(mutex_);
  bool closing_ ABSL_GUARDED_BY(mutex_) = false;
};

absl::Status WebMapOutput::Listen(std::string* url) {
  const int threads = options_.max_streams + 8;  // the event streams, and the page's other requests beside them
  server_.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_.set_keep_alive_timeout(1);  // an idle connection holds a thread that long, and delays Close
  server_.set_read_timeout(5, 0);
  server_.set_write_timeout(2, 0);  // a stalled browser's stream ends after this
  server_.set_payload_max_length(64 * 1024);
  server_.set_default_headers(SecurityHeaders());
  http::ListenExclusively(server_);
  int port = address_.port;
  const bool bound =
      port == 0 ? (port = server_.bind_to_any_port(address_.host)) > 0 : server_.bind_to_port(address_.host, port);
  if (!bound) {
    return absl::UnavailableError(absl::StrCat("--http ", UrlHost(address_.host), ":", address_.port,
                                               ": cannot listen there (port in use, or not an address of this host)"));
  }
  policy_.emplace(options_.token, IsLoopbackHost(address_.host), port);
  Route();
  listener_.Start(server_);
  *url = absl::StrCat("http://", UrlHost(address_.host), ":", port, "/");
  return absl::OkStatus();
}

void WebMapOutput::Route() {
  server_.set_pre_routing_handler(
      [this](const httplib::Request& request, httplib::Response& response) { return Admit(request, response); });
  server_.Get("/api/events", [this](const httplib::Request&, httplib::Response& response) { ServeEvents(response); });
  server_.Get("/api/snapshot", [this](const httplib::Request&, httplib::Response& response) {
    absl::MutexLock lock(&mutex_);
    response.set_content(state_.Snapshot(absl::Now()), "application/json");
  });
  server_.Get("/.*", [](const httplib::Request& request, httplib::Response& response) {
    const WebAsset* asset = FindWebAsset(request.path);
    if (asset == nullptr) {
      response.status = 404;
      response.set_content("no such page\n", "text/plain; charset=utf-8");
      return;
    }
    response.set_content(reinterpret_cast<const char*>(asset->bytes), asset->size, asset->content_type);
  });
}

httplib::Server::HandlerResponse WebMapOutput::Admit(const httplib::Request& request,
                                                     httplib::Response& response) const {
  RequestCredentials credentials;
  credentials.has_query_token = request.has_param("token");
  credentials.query_token = request.get_param_value("token");
  credentials.cookie = request.get_header_value("Cookie");
  credentials.authorization = request.get_header_value("Authorization");
  credentials.host = request.get_header_value("Host");
  const AccessVerdict verdict = policy_->Check(credentials);
  if (verdict.status != 200) {
    response.status = verdict.status;
    if (verdict.status == 401) response.set_header("WWW-Authenticate", "Bearer realm=\"uavtrack web map\"");
    response.set_content(verdict.reason + "\n", "text/plain; charset=utf-8");
    return httplib::Server::HandlerResponse::Handled;
  }
  if (verdict.set_cookie) response.set_header("Set-Cookie", policy_->SetCookieHeader());
  return httplib::Server::HandlerResponse::Unhandled;
}

void WebMapOutput::ServeEvents(httplib::Response& response) {
  std::shared_ptr<BrowserQueue> queue;
  std::string first;
  {
    absl::MutexLock lock(&mutex_);
    if (closing_ || browsers_.size() >= static_cast<size_t>(options_.max_streams)) {
      response.status = 503;
      response.set_content(absl::StrCat("this web map serves ", options_.max_streams, " pages at once\n"),
                           "text/plain; charset=utf-8");
      return;
    }
    queue = std::make_shared<BrowserQueue>(options_.queue_events);
    browsers_.insert(queue);
    // The snapshot and the queue start together, under the lock every event
    // is published under: the browser misses no event and sees none twice.
    first = "retry: 2000\n\n" + SnapshotEvent();
  }
  response.set_chunked_content_provider(
      "text/event-stream",
      [this, queue, first](size_t /*offset*/, httplib::DataSink& sink) mutable {
        if (first.empty()) return Stream(*queue, sink);
        const std::string out = std::exchange(first, "");
        return sink.write(out.data(), out.size());
      },
      [this, queue](bool /*success*/) {
        absl::MutexLock lock(&mutex_);
        browsers_.erase(queue);
      });
}

bool WebMapOutput::Stream(BrowserQueue& queue, httplib::DataSink& sink) {
  std::string out;
  bool closing = false;
  {
    absl::MutexLock lock(&mutex_);
    const auto ready = [this, &queue]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return closing_ || queue.HasWork(); };
    mutex_.AwaitWithTimeout(absl::Condition(&ready), absl::Seconds(1));
    closing = closing_;
    out = queue.Take([this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return SnapshotEvent(); });
  }
  if (!out.empty() && !sink.write(out.data(), out.size())) return false;
  // What was published before the station closed (a session's end) goes
  // out, then the stream ends as a stream should (the last chunk).
  if (closing) sink.done();
  return true;
}

void WebMapOutput::Shutdown() {
  {
    absl::MutexLock lock(&mutex_);
    closing_ = true;
  }
  listener_.Stop();
}

}  // namespace

absl::StatusOr<std::unique_ptr<FrameSink>> MakeWebMapOutput(const WebMapOptions& options, std::string* url) {
  absl::StatusOr<HttpAddress> address = ParseHttpAddress(options.address);
  if (!address.ok()) return address.status();
  if (absl::Status exposure = CheckHttpExposure(*address, options.token); !exposure.ok()) return exposure;
  auto output = std::make_unique<WebMapOutput>(options, *std::move(address));
  if (absl::Status listening = output->Listen(url); !listening.ok()) return listening;
  return output;
}

}  // namespace uavtrack::client
