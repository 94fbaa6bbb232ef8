// One scan's points as a PCD file (PCL's format, ascii, binary or
// binary_compressed), in the sensor frame L, metres.
//
// Fields: x, y, z (required); intensity (optional, 0 when absent);
// offset_time (optional, the point's time after the scan's t_ns in ns, the
// name Livox's driver uses); each with COUNT 1 and any PCD scalar type (the
// value is converted); other fields are skipped. Written files are binary
// with x y z intensity as float32 and, when the scan has time offsets,
// offset_time as uint32, with PCL's header. Both directions are our own,
// so that the clients that replay logs link no PCL; the tests check them
// against PCL's reader and writer. Reading checks header and body value by
// value: PCL 1.13's reader crashes on malformed headers and reads malformed
// ascii bodies as zeros.
#ifndef UAVTRACK_IO_PCD_FILE_H_
#define UAVTRACK_IO_PCD_FILE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "lib/core/scan.h"

namespace uavtrack::io {

// Fills scan->points and scan->time_offset_ns (left empty when the file has
// no offset_time field); other members of `scan` are untouched. NotFound for
// a missing file, InvalidArgument naming the file for anything unreadable.
absl::Status ReadPcdFile(const std::string& path, Scan* scan);

absl::Status WritePcdFile(const std::string& path, const Scan& scan);

}  // namespace uavtrack::io

#endif  // UAVTRACK_IO_PCD_FILE_H_
