// SPDX-License-Identifier: Apache-2.0
// Placeholder until the multi-object stage lands (this session, helper W6): it must not be
// enabled before then, so construction with options.enabled fails loudly.
#include "obscura/pipeline/multi_object_stage.h"

#include <stdexcept>

namespace obscura {

bool MultiObjectStageOptions::Check(std::string* error) const {
  if (!(label_threshold > 0 && label_threshold < 1)) {
    if (error) *error = "label_threshold must be in (0, 1)";
    return false;
  }
  return tracker.Check(error);
}

struct MultiObjectStage::Impl {};

MultiObjectStage::MultiObjectStage(const Scene&, const std::vector<Camera>&, const VolumeSpec&,
                                   const MultiObjectStageOptions&, const std::filesystem::path&) {
  throw std::logic_error("MultiObjectStage: not implemented yet");
}
MultiObjectStage::~MultiObjectStage() = default;
MultiObjectStageFrame MultiObjectStage::Process(int, double, const std::vector<cv::Mat>&,
                                                const std::vector<cv::Mat>&,
                                                openvdb::FloatGrid::ConstPtr) {
  throw std::logic_error("MultiObjectStage: not implemented yet");
}
void MultiObjectStage::SetOccluderUpdateHook(
    std::function<void(const multiobject::OccluderUpdateContext&)>) {}
std::vector<int> MultiObjectStage::Labels() const { return {}; }
nlohmann::json MultiObjectStage::SummaryJson() const { return nlohmann::json::object(); }

}  // namespace obscura
