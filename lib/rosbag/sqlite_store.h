// The sqlite3 storage of a ROS 2 bag (rosbag2's default storage before
// Jazzy, rosbag2_storage_sqlite3) as a MessageStore, read with sqlite3's C
// API, read-only: tables topics(id, name, type, serialization_format,
// offered_qos_profiles) and messages(id, topic_id, timestamp, data), and,
// written by Iron and later, message_definitions(topic_type, encoding,
// encoded_message_definition, ...), whose "ros2msg" texts become
// Topic::definition. Messages must be CDR-serialized (every rmw's format);
// a topic in another format is refused by name.
//
// A split bag (several .db3 files, one after another in time) is read as one
// store when the files' times do not overlap. OpenRos2Bag (ros2_bag.h)
// finds the files from a bag folder's metadata.yaml.
#ifndef UAVTRACK_ROSBAG_SQLITE_STORE_H_
#define UAVTRACK_ROSBAG_SQLITE_STORE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"

namespace uavtrack::rosbag {

// Opens the .db3 files of one bag, in the order metadata.yaml lists them;
// path() is `name` (the bag folder, or the lone file), format() "ROS 2 bag
// (sqlite3)". Topics are merged across files by name and type. NotFound
// for a missing file; InvalidArgument for a file that is no rosbag2 sqlite3
// database, a topic not in CDR, or split files whose times overlap;
// DataLoss naming the file and row for a corrupt one. A MessageRef's offset
// is the row id in messages, its inner the file's index.
absl::StatusOr<std::unique_ptr<MessageStore>> OpenSqliteStore(const std::vector<std::string>& files,
                                                              const std::string& name);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_SQLITE_STORE_H_
