// Copying fixed-size Eigen values to and from the repeated fields of a state
// checkpoint (proto/uavtrack/v1/session_state.proto), with the size checked
// on the way back: a checkpoint is a file, and a short field must be an
// error naming it, not a read past its end. Generic over the container (any
// with size(), operator[] and Add), so that lib/core needs no protobuf.
#ifndef UAVTRACK_CORE_STATE_FIELDS_H_
#define UAVTRACK_CORE_STATE_FIELDS_H_

#include <Eigen/Core>
#include <cstddef>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace uavtrack {

// Appends every coefficient of `value` (Eigen's storage order) to `field`.
template <typename Field, typename Dense>
void AppendCoefficients(const Dense& value, Field* field) {
  for (Eigen::Index i = 0; i < value.size(); ++i) field->Add(value.data()[i]);
}

// Reads `field` into `value`; InvalidArgument naming `name` when the field
// does not hold exactly value.size() entries.
template <typename Field, typename Dense>
absl::Status ReadCoefficients(const Field& field, absl::string_view name, Dense* value) {
  if (static_cast<Eigen::Index>(field.size()) != value->size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("state field ", name, " has ", field.size(), " values, not ", value->size()));
  }
  for (Eigen::Index i = 0; i < value->size(); ++i) value->data()[i] = field[static_cast<int>(i)];
  return absl::OkStatus();
}

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_STATE_FIELDS_H_
