// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/frame_source.h"

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "obscura/core/error.h"

namespace obscura {
namespace fs = std::filesystem;

std::string ExpandFramePattern(const std::string& pattern, const std::string& camera, int frame) {
  std::string out;
  size_t i = 0;
  while (i < pattern.size()) {
    if (pattern[i] != '{') {
      out += pattern[i++];
      continue;
    }
    const size_t close = pattern.find('}', i);
    if (close == std::string::npos) throw InputError("pattern '" + pattern + "': unmatched '{'");
    const std::string field = pattern.substr(i + 1, close - i - 1);
    if (field == "camera") {
      out += camera;
    } else if (field == "frame" || field == "frame:d") {
      out += std::to_string(frame);
    } else {
      static const std::regex kPadded(R"(frame:0?(\d+)d)");
      std::smatch m;
      if (!std::regex_match(field, m, kPadded))
        throw InputError("pattern '" + pattern + "': unknown placeholder '{" + field +
                         "}' (expected {camera}, {frame} or {frame:06d})");
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%0*d", std::stoi(m[1]), frame);
      out += buf;
    }
    i = close + 1;
  }
  return out;
}

bool IsImagePattern(const std::string& pattern) { return pattern.find("{frame") != std::string::npos; }

struct FrameSource::VideoState {
  cv::VideoCapture capture;
  int next_frame = 0;
};

FrameSource::FrameSource(const Scene& scene, std::string pattern, std::string stream_key, Kind kind)
    : scene_(scene), pattern_(std::move(pattern)), stream_key_(std::move(stream_key)), kind_(kind) {
  ExpandFramePattern(pattern_, "x", 0);  // validates placeholders early
  videos_.resize(scene_.cameras.size());
}

FrameSource::~FrameSource() = default;

fs::path FrameSource::PathOf(int camera_index, int frame) const {
  return (scene_.root_dir / ExpandFramePattern(pattern_, scene_.cameras.at(camera_index).name, frame))
      .lexically_normal();
}

int FrameSource::CountAvailable(int camera_index) const {
  if (IsVideo()) {
    cv::VideoCapture cap(PathOf(camera_index, 0).string());
    if (!cap.isOpened()) return 0;
    return static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT));
  }
  int n = 0;
  while (fs::exists(PathOf(camera_index, n))) ++n;
  return n;
}

cv::Mat FrameSource::Read(int camera_index, int frame) const {
  const Camera& cam = scene_.cameras.at(camera_index);
  const fs::path path = PathOf(camera_index, frame);
  const std::string where = scene_.scene_file.string() + ": " + stream_key_ + ": camera '" + cam.name +
                            "', frame " + std::to_string(frame) + ": " + path.string();
  cv::Mat img;
  if (!IsVideo()) {
    if (!fs::exists(path)) throw InputError(where + ": file not found");
    img = cv::imread(path.string(), kind_ == Kind::kMask ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    if (img.empty()) throw InputError(where + ": unreadable image");
  } else {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& state = videos_.at(camera_index);
    if (!state) {
      if (!fs::exists(path)) throw InputError(where + ": video file not found");
      state = std::make_unique<VideoState>();
      state->capture.open(path.string());
      if (!state->capture.isOpened()) throw InputError(where + ": cannot open video");
    }
    if (state->next_frame != frame) {
      state->capture.set(cv::CAP_PROP_POS_FRAMES, frame);
      state->next_frame = frame;
    }
    if (!state->capture.read(img) || img.empty())
      throw InputError(where + ": cannot read frame " + std::to_string(frame) + " of the video");
    ++state->next_frame;
    if (kind_ == Kind::kMask && img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  }
  if (img.cols != cam.image_width || img.rows != cam.image_height)
    throw InputError(where + ": image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                     " but the calibration says " + std::to_string(cam.image_width) + "x" +
                     std::to_string(cam.image_height));
  return img;
}

}  // namespace obscura
