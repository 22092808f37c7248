// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/frame_source.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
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
      if (!std::regex_match(field, m, kPadded) || m[1].length() > 2)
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

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Reads an image file whole and checks that it ends where its format ends (PNG: the IEND chunk;
/// JPEG: the EOI marker): decoders fill a truncated file's missing rows with grey instead of
/// failing. Returns an empty string if fine, else what is wrong.
std::string ReadImageBytes(const fs::path& path, std::vector<unsigned char>* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open the file";
  bytes->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes->empty()) return "empty file";
  const std::string ext = Lower(path.extension().string());
  const size_t n = bytes->size();
  if (ext == ".png") {
    static const unsigned char kIend[] = {'I', 'E', 'N', 'D'};
    if (n < 12 || !std::equal(kIend, kIend + 4, bytes->end() - 8)) return "truncated PNG (no IEND chunk at the end)";
  } else if (ext == ".jpg" || ext == ".jpeg") {
    bool eoi = false;  // EOI (FF D9) at the end, allowing up to 64 padding bytes after it
    for (size_t i = n > 66 ? n - 66 : 0; i + 1 < n; ++i) eoi = eoi || ((*bytes)[i] == 0xFF && (*bytes)[i + 1] == 0xD9);
    if (!eoi) return "truncated JPEG (no end-of-image marker)";
  }
  return "";
}

}  // namespace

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
    // Only an existing file: OpenCV would try camera devices and image-sequence patterns for a
    // name it cannot open (seconds each, and libusb leaks; found by fuzz/scene_fuzzer.cc).
    if (!fs::is_regular_file(PathOf(camera_index, 0))) return 0;
    cv::VideoCapture cap(PathOf(camera_index, 0).string());
    if (!cap.isOpened()) return 0;
    return static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT));
  }
  int n = 0;
  while (fs::exists(PathOf(camera_index, n))) ++n;
  return n;
}

void FrameSource::CheckPresent(int first_frame, int last_frame) const {
  for (size_t c = 0; c < scene_.cameras.size(); ++c) {
    const int camera = static_cast<int>(c);
    const std::string where = scene_.scene_file.string() + ": " + stream_key_ + ": camera '" +
                              scene_.cameras[c].name + "', ";
    if (IsVideo()) {
      const int n = CountAvailable(camera);
      if (n > 0 && n <= last_frame)  // n == 0: unknown count (or unopenable: Read says why)
        throw InputError(where + "frame " + std::to_string(last_frame) + ": " + PathOf(camera, 0).string() +
                         ": the video has only " + std::to_string(n) + " frames");
      continue;
    }
    for (int f = first_frame; f <= last_frame; ++f)
      if (!fs::exists(PathOf(camera, f)))
        throw InputError(where + "frame " + std::to_string(f) + ": " + PathOf(camera, f).string() + ": file not found");
  }
}

cv::Mat FrameSource::Read(int camera_index, int frame) const {
  const Camera& cam = scene_.cameras.at(camera_index);
  const fs::path path = PathOf(camera_index, frame);
  const std::string where = scene_.scene_file.string() + ": " + stream_key_ + ": camera '" + cam.name +
                            "', frame " + std::to_string(frame) + ": " + path.string();
  cv::Mat img;
  if (!IsVideo()) {
    if (!fs::exists(path)) throw InputError(where + ": file not found");
    std::vector<unsigned char> bytes;
    const std::string problem = ReadImageBytes(path, &bytes);
    if (!problem.empty()) throw InputError(where + ": unreadable image: " + problem);
    img = cv::imdecode(bytes, kind_ == Kind::kMask ? cv::IMREAD_UNCHANGED : cv::IMREAD_COLOR);
    if (img.empty()) throw InputError(where + ": unreadable image (corrupt or not an image)");
    if (kind_ == Kind::kMask) {
      // dataset-format.md: masks are 8-bit (0..255 = probability); a 16-bit mask is not rescaled.
      if (img.depth() != CV_8U)
        throw InputError(where + ": mask of " + std::to_string(8 * img.elemSize1()) +
                         "-bit depth, expected 8-bit (0..255 = probability)");
      if (img.channels() == 3) cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
      else if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
    }
  } else {
    std::lock_guard<std::mutex> lock(mutex_);
    auto& state = videos_.at(camera_index);
    if (!state) {
      if (!fs::is_regular_file(path)) throw InputError(where + ": video file not found");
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
