#include "lib/rosbag/mcap_store.h"

#include <cstring>
#include <fstream>
#include <map>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"
#include "lib/mcap/mcap_reader.h"

namespace uavtrack::rosbag {
namespace {

// The topic of one channel, mapped as mcap_store.h describes.
Topic McapChannelTopic(const mcap::McapReader& reader, const mcap::Channel& channel) {
  Topic topic;
  topic.name = channel.topic;
  const mcap::Schema* schema = reader.FindSchema(channel.schema_id);
  const std::string schema_name = schema != nullptr ? schema->name : "";
  topic.type = schema_name;
  if (channel.message_encoding == "cdr") {
    topic.encoding = MessageEncoding::kCdr;
  } else if (channel.message_encoding == "ros1") {
    topic.encoding = MessageEncoding::kRos1;
  } else {
    topic.type = absl::StrCat(channel.message_encoding, ":", schema_name);
  }
  const bool ros_encoded = channel.message_encoding == "cdr" || channel.message_encoding == "ros1";
  if (ros_encoded && schema != nullptr && (schema->encoding == "ros2msg" || schema->encoding == "ros1msg")) {
    topic.definition = schema->data;
  }
  const mcap::ChannelStats stats = reader.StatsOf(channel.id);
  topic.message_count = stats.message_count;
  topic.first_ns = static_cast<int64_t>(stats.first_log_time);
  topic.last_ns = static_cast<int64_t>(stats.last_log_time);
  return topic;
}

class McapStore : public MessageStore {
 public:
  McapStore(std::unique_ptr<mcap::McapReader> reader, std::string path, std::string format)
      : reader_(std::move(reader)), path_(std::move(path)), format_(std::move(format)) {
    for (const mcap::Channel& c : reader_->channels()) {
      topic_of_channel_[c.id] = topics_.size();
      channel_of_topic_.push_back(c.id);
      topics_.push_back(McapChannelTopic(*reader_, c));
    }
  }

  const std::string& path() const override { return path_; }
  std::string_view format() const override { return format_; }
  const std::vector<Topic>& topics() const override { return topics_; }

  absl::Status ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const override {
    std::vector<uint16_t> channels;
    for (const size_t t : topics) {
      if (t >= topics_.size()) {
        return absl::InvalidArgumentError(absl::StrCat(path_, ": no topic ", t, " (", topics_.size(), " topics)"));
      }
      channels.push_back(channel_of_topic_[t]);
    }
    UAVTRACK_RETURN_IF_ERROR(reader_->ForEachMessage(channels, [&](const mcap::MessageView& m) {
      const auto topic = topic_of_channel_.find(m.channel_id);
      if (topic == topic_of_channel_.end()) {
        return absl::InternalError(absl::StrCat(path_, ": a message on unlisted channel ", m.channel_id));
      }
      MessageRef ref;
      ref.topic = topic->second;
      ref.log_time_ns = static_cast<int64_t>(m.log_time);
      ref.offset = m.location.chunk_offset;
      ref.inner = m.location.record_offset;
      ref.size = static_cast<uint32_t>(m.data.size());
      return each(ref, m.data);
    }));
    return reader_->damage();
  }

  absl::Status ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const override {
    UAVTRACK_RETURN_IF_ERROR(reader_->ReadMessage({ref.offset, ref.inner}, out));
    if (out.size() != ref.size) {
      return absl::InvalidArgumentError(absl::StrCat(path_, ": the message at chunk offset ", ref.offset,
                                                     ", record offset ", ref.inner, " has ", out.size(),
                                                     " bytes, the reference says ", ref.size));
    }
    return absl::OkStatus();
  }

 private:
  std::unique_ptr<mcap::McapReader> reader_;
  std::string path_;
  std::string format_;
  std::vector<Topic> topics_;
  std::vector<uint16_t> channel_of_topic_;
  std::map<uint16_t, size_t> topic_of_channel_;
};

}  // namespace

bool IsMcapFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[mcap::kMagicSize] = {};
  in.read(magic, sizeof(magic));
  return in.gcount() == static_cast<std::streamsize>(sizeof(magic)) &&
         std::memcmp(magic, mcap::kMagic, sizeof(magic)) == 0;
}

absl::StatusOr<std::unique_ptr<MessageStore>> OpenMcapStore(const std::string& path, std::string_view format) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<mcap::McapReader> reader, mcap::McapReader::Open(path));
  return std::make_unique<McapStore>(std::move(reader), path, std::string(format));
}

bool IsRosEncodedTopic(const Topic& topic) { return topic.type.find(':') == std::string::npos; }

}  // namespace uavtrack::rosbag
