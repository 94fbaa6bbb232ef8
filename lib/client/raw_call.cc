#include "lib/client/raw_call.h"

#include <grpcpp/generic/generic_stub.h>

namespace uavtrack::client {

grpc::Status CallRaw(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                     const std::vector<std::string>& requests, std::vector<std::string>* responses,
                     absl::Duration timeout) {
  grpc::GenericStub stub(channel);
  grpc::CompletionQueue queue;
  grpc::ClientContext context;
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call = stub.PrepareCall(&context, method, &queue);
  // One operation is outstanding at a time, so the next event is always the
  // one just started; a different tag would be a bug in this function.
  void* tag = nullptr;
  bool ok = false;
  bool queue_broken = false;
  const auto step = [&](void* expected) {
    if (!queue.Next(&tag, &ok) || tag != expected) {
      queue_broken = true;
      return false;
    }
    return ok;
  };
  int tags[4];
  call->StartCall(&tags[0]);
  if (step(&tags[0])) {
    for (const std::string& request : requests) {
      grpc::Slice slice(request);
      grpc::ByteBuffer buffer(&slice, 1);
      call->Write(buffer, &tags[1]);
      if (!step(&tags[1])) break;
    }
    if (!queue_broken) {
      call->WritesDone(&tags[2]);
      step(&tags[2]);
    }
    while (!queue_broken) {
      grpc::ByteBuffer buffer;
      call->Read(&buffer, &tags[3]);
      if (!step(&tags[3])) break;
      std::vector<grpc::Slice> slices;
      (void)buffer.Dump(&slices);
      std::string bytes;
      for (const grpc::Slice& s : slices) bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
      responses->push_back(std::move(bytes));
    }
  }
  grpc::Status status;
  if (!queue_broken) {
    call->Finish(&status, &tags[0]);
    step(&tags[0]);
  }
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  if (queue_broken) return grpc::Status(grpc::StatusCode::INTERNAL, "CallRaw: unexpected completion queue event");
  return status;
}

}  // namespace uavtrack::client
