#include "lib/track/data_associator.h"

#include "lib/track/hungarian_associator.h"
#include "lib/track/jipda_associator.h"
#include "lib/track/jpda_associator.h"

namespace uavtrack::track {

std::unique_ptr<DataAssociator> MakeDataAssociator(const v1::TrackerConfig& config) {
  switch (config.association()) {
    case v1::ASSOCIATION_HUNGARIAN:
      return std::make_unique<HungarianAssociator>(config.hungarian());
    case v1::ASSOCIATION_JPDA:
      return std::make_unique<JpdaAssociator>(config.jpda());
    case v1::ASSOCIATION_JIPDA:
      return std::make_unique<JipdaAssociator>(config.jipda(), /*best_permutation=*/false);
    case v1::ASSOCIATION_JIPDA_STAR:
      return std::make_unique<JipdaAssociator>(config.jipda(), /*best_permutation=*/true);
  }
  return nullptr;  // unreachable for a validated config
}

}  // namespace uavtrack::track
