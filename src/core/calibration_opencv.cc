// SPDX-License-Identifier: Apache-2.0
/// @file calibration_opencv.cc
/// @brief The native calib/cameras.yaml (OpenCV FileStorage) reader and writer.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <set>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

const std::set<std::string> kCameraKeys = {"name", "image_width", "image_height", "K", "dist", "R", "t"};

cv::Mat ReadMatrix(const cv::FileNode& cam, const std::string& key, int rows, int cols,
                   const std::string& where, bool required) {
  const cv::FileNode node = cam[key];
  if (node.empty() || node.isNone()) {
    if (!required) return {};
    throw InputError(where + ": missing key '" + key + "'");
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    throw InputError(where + ": key '" + key + "' is not an !!opencv-matrix (" + e.msg + ")");
  }
  if (m.empty()) throw InputError(where + ": key '" + key + "' is not an !!opencv-matrix");
  // Accept a distortion vector written as a column as well as a row, and 4, 5, 8, ... coefficients
  // only when they are the first five of OpenCV's model (extra ones must be zero).
  if (key == "dist") {
    m = m.reshape(1, 1);
    if (m.cols < 4)
      throw InputError(where + ": key 'dist' must have 4 or 5 coefficients (k1 k2 p1 p2 [k3]), got " +
                       std::to_string(m.cols));
  } else if (m.rows != rows || m.cols != cols) {
    std::ostringstream os;
    os << where << ": key '" << key << "' must be a " << rows << "x" << cols << " matrix, got "
       << m.rows << "x" << m.cols;
    throw InputError(os.str());
  }
  m.convertTo(m, CV_64F);
  return m;
}

int ReadPositiveInt(const cv::FileNode& cam, const std::string& key, const std::string& where) {
  const cv::FileNode node = cam[key];
  if (node.empty() || node.isNone()) throw InputError(where + ": missing key '" + key + "'");
  if (!node.isInt()) throw InputError(where + ": key '" + key + "' must be an integer");
  return static_cast<int>(node);
}

}  // namespace

namespace {

std::vector<Camera> ParseCamerasOpenCv(const fs::path& path) {
  cv::FileStorage fsr;
  try {
    fsr.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(path.string() + ": malformed calibration file (" + e.msg + ")");
  }
  if (!fsr.isOpened()) throw InputError(path.string() + ": cannot parse as OpenCV FileStorage YAML/XML");
  const cv::FileNode list = fsr["cameras"];
  if (list.empty() || !list.isSeq())
    throw InputError(path.string() + ": missing key 'cameras' (expected a list of cameras)");
  std::vector<Camera> cameras;
  std::set<std::string> names;
  int index = 0;
  for (const cv::FileNode& node : list) {
    std::string where = path.string() + ": cameras[" + std::to_string(index) + "]";
    if (!node.isMap()) throw InputError(where + ": expected a map with keys name, K, dist, R, t, ...");
    Camera cam;
    if (!node["name"].isString()) throw InputError(where + ": missing key 'name' (a string)");
    cam.name = static_cast<std::string>(node["name"]);
    where += " ('" + cam.name + "')";
    for (const std::string& key : node.keys())
      if (!kCameraKeys.count(key))
        throw InputError(where + ": unknown key '" + key +
                         "' (expected name, image_width, image_height, K, dist, R, t)");
    if (!names.insert(cam.name).second) throw InputError(where + ": duplicate camera name");
    cam.image_width = ReadPositiveInt(node, "image_width", where);
    cam.image_height = ReadPositiveInt(node, "image_height", where);
    cv::cv2eigen(ReadMatrix(node, "K", 3, 3, where, true), cam.K);
    cv::Mat dist = ReadMatrix(node, "dist", 1, 5, where, false);
    if (!dist.empty()) {
      for (int c = 0; c < dist.cols; ++c) {
        if (c < 5) cam.dist[c] = dist.at<double>(0, c);
        else if (dist.at<double>(0, c) != 0.0)
          throw InputError(where + ": key 'dist' has non-zero coefficients beyond k3, which are not supported");
      }
    }
    cv::cv2eigen(ReadMatrix(node, "R", 3, 3, where, true), cam.cam_from_world_R);
    cv::cv2eigen(ReadMatrix(node, "t", 3, 1, where, true), cam.cam_from_world_t);
    cam.Validate(path.string());
    cameras.push_back(std::move(cam));
    ++index;
  }
  if (cameras.empty()) throw InputError(path.string() + ": 'cameras' is empty");
  return cameras;
}

}  // namespace

std::vector<Camera> ReadCamerasOpenCv(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string() + ": calibration file not found");
  try {
    return ParseCamerasOpenCv(path);
  } catch (const cv::Exception& e) {
    // FileNode accessors throw on a document of the wrong shape (fuzz: a top-level sequence).
    throw InputError(path.string() + ": malformed calibration file (" + e.msg + ")");
  }
}

void WriteCamerasOpenCv(const fs::path& path, const std::vector<Camera>& cameras) {
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    // FileStorage chooses the format by extension: keep it on the temporary file.
    cv::FileStorage out(tmp.string(), cv::FileStorage::WRITE);
    if (!out.isOpened()) throw InputError(path.string() + ": cannot open for writing");
    out << "cameras" << "[";
    for (const Camera& cam : cameras) {
      cv::Mat K, dist, R, t;
      cv::eigen2cv(cam.K, K);
      Eigen::Matrix<double, 1, 5> d = cam.dist.transpose();
      cv::eigen2cv(d, dist);
      cv::eigen2cv(cam.cam_from_world_R, R);
      cv::eigen2cv(cam.cam_from_world_t, t);
      out << "{" << "name" << cam.name << "image_width" << cam.image_width << "image_height"
          << cam.image_height << "K" << K << "dist" << dist << "R" << R << "t" << t << "}";
    }
    out << "]";
    out.release();
  });
}

}  // namespace obscura
