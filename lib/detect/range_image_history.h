// The range images of a sensor's last few scans (range_image.h), kept in a
// ring: what those scans saw at any point, for the tests of a candidate
// that one scan cannot answer, such as whether something stands under it.
#ifndef UAVTRACK_DETECT_RANGE_IMAGE_HISTORY_H_
#define UAVTRACK_DETECT_RANGE_IMAGE_HISTORY_H_

#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "lib/detect/range_image.h"

namespace uavtrack::detect {

class RangeImageHistory {
 public:
  // Keeps `capacity` (>= 1) images.
  explicit RangeImageHistory(int capacity) : images_(static_cast<size_t>(capacity < 1 ? 1 : capacity)) {}

  // The image of the newest scan, to be built into (it reuses the oldest
  // one's memory); the scans before it stay as they were.
  RangeImage& StartScan() {
    latest_ = (latest_ + 1) % images_.size();
    if (kept_ < static_cast<int>(images_.size())) ++kept_;
    return images_[latest_];
  }
  const RangeImage& latest() const { return images_[latest_]; }
  // The images kept so far (at most the capacity), and the one `i` scans
  // before the newest (i < kept()).
  int kept() const { return kept_; }
  int capacity() const { return static_cast<int>(images_.size()); }
  const RangeImage& ago(int i) const { return images_[(latest_ + images_.size() - i) % images_.size()]; }

  // How many of the newest `newest` kept scans but the newest `skip` said
  // `evidence` of `p_global` (RangeImage::Classify with `margin`).
  int Count(const Eigen::Vector3d& p_global, double margin, RayEvidence evidence, int skip, int newest) const {
    int count = 0;
    for (int i = skip; i < std::min(kept_, newest); ++i) {
      count += images_[(latest_ + images_.size() - i) % images_.size()].Classify(p_global, margin) == evidence;
    }
    return count;
  }

 private:
  std::vector<RangeImage> images_;
  size_t latest_ = 0;
  int kept_ = 0;
};

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_RANGE_IMAGE_HISTORY_H_
