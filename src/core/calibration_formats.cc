// SPDX-License-Identifier: Apache-2.0
/// @file calibration_formats.cc
/// @brief Importers/exporters besides the native YAML: Middlebury `*_par.txt`, COLMAP text models,
/// raw 3x4 projection matrices, and the format guess/dispatch used by `obscura convert-calib`.
///
/// Design: every reader tokenizes with a strict number parser (a token must be consumed entirely;
/// "nan"/"inf" parse and are then rejected by Camera::Validate with the camera named), reports the
/// file and line of each problem as InputError, and validates each camera. Every writer refuses a
/// camera its format cannot hold (distortion in Middlebury or P matrices, skew in COLMAP) instead
/// of silently dropping parameters, and writes each file atomically with 17 significant digits so
/// that write -> read is exact to the last bit or two.
///
/// Conventions (docs/calibration.md):
///  - OpenCV/Middlebury/P matrices: pixel (0, 0) is the centre of the top-left pixel.
///  - COLMAP: the top-left pixel's centre is (0.5, 0.5), so cx_colmap = cx + 0.5, cy_colmap = cy + 0.5.
///  - COLMAP images.txt holds cam_from_world as a unit quaternion (QW QX QY QZ) and a translation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "obscura/core/atomic_file.h"
#include "obscura/core/calibration_io.h"
#include "obscura/core/error.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

// ---------------------------------------------------------------------------------------------
// Text helpers

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream is(line);
  std::string tok;
  while (is >> tok) tokens.push_back(tok);
  return tokens;
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

/// "<file>:<line>: " prefix for messages.
std::string Where(const fs::path& file, int line) { return file.string() + ":" + std::to_string(line) + ": "; }

double ParseDouble(const std::string& tok, const std::string& where, const std::string& what) {
  const char* begin = tok.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0')
    throw InputError(where + what + ": expected a number, got '" + tok + "'");
  return v;
}

int ParseInt(const std::string& tok, const std::string& where, const std::string& what) {
  const char* begin = tok.c_str();
  char* end = nullptr;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || *end != '\0' || v < -2147483647L || v > 2147483647L)
    throw InputError(where + what + ": expected an integer, got '" + tok + "'");
  return static_cast<int>(v);
}

/// Shortest text that reads back as exactly the same double.
std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::vector<std::string> ReadLines(const fs::path& path, const std::string& what) {
  if (!fs::exists(path)) throw InputError(path.string() + ": " + what + " not found");
  if (fs::is_directory(path)) throw InputError(path.string() + ": expected a file, found a folder");
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot open " + what);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool IsCommentOrBlank(const std::string& line) {
  const std::string t = Trim(line);
  return t.empty() || t[0] == '#';
}

/// Image name without its extension ("dinoSR0001.png" -> "dinoSR0001", "a/b.jpg" -> "a/b").
std::string NameFromImage(const std::string& image_name) {
  return fs::path(image_name).replace_extension().generic_string();
}

/// Refuses cameras with distortion for formats that cannot hold it.
void RequireNoDistortion(const Camera& cam, const fs::path& path, const std::string& format) {
  if (cam.HasDistortion())
    throw InputError(path.string() + ": camera '" + cam.name + "' has lens distortion, which the " +
                     format + " format cannot hold (convert to OpenCV YAML or COLMAP instead)");
}

/// Checks cameras before writing: valid, uniquely named, and (for the whitespace-separated text
/// formats) with names free of whitespace.
void ValidateAll(const std::vector<Camera>& cameras, const fs::path& path, bool text_format = true) {
  if (cameras.empty()) throw InputError(path.string() + ": no camera to write");
  std::set<std::string> names;
  for (const Camera& cam : cameras) {
    cam.Validate(path.string());
    if (cam.name.empty() || (text_format && cam.name.find_first_of(" \t\r\n") != std::string::npos))
      throw InputError(path.string() + ": camera '" + cam.name +
                       "': names must be non-empty and contain no whitespace in this format");
    if (!names.insert(cam.name).second)
      throw InputError(path.string() + ": camera '" + cam.name + "' appears twice");
  }
}

/// Keeps camera names unique while reading (a repeated name would make `cameras:` ambiguous).
void CheckUnique(std::set<std::string>* names, const std::string& name, const std::string& where) {
  if (!names->insert(name).second) throw InputError(where + "camera '" + name + "' appears twice");
}

// ---------------------------------------------------------------------------------------------
// COLMAP camera models

const std::map<std::string, int> kColmapParamCount = {
    {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4}, {"SIMPLE_RADIAL", 4},
    {"RADIAL", 5},         {"OPENCV", 8},  {"FULL_OPENCV", 12}};

struct ColmapIntrinsics {
  int width = 0, height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();
};

/// Maps one cameras.txt line onto K and OpenCV's (k1 k2 p1 p2 k3); COLMAP's principal point is
/// shifted by -0.5 px to our pixel-centre convention.
ColmapIntrinsics ParseColmapCamera(const std::vector<std::string>& tok, const std::string& where) {
  const std::string& model = tok[1];
  auto it = kColmapParamCount.find(model);
  if (it == kColmapParamCount.end())
    throw InputError(where + "camera model '" + model +
                     "' is not supported (expected SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV or "
                     "FULL_OPENCV with k4 = k5 = k6 = 0)");
  if (static_cast<int>(tok.size()) != 4 + it->second)
    throw InputError(where + "model " + model + " needs " + std::to_string(it->second) + " parameters, got " +
                     std::to_string(static_cast<int>(tok.size()) - 4));
  ColmapIntrinsics c;
  c.width = ParseInt(tok[2], where, "WIDTH");
  c.height = ParseInt(tok[3], where, "HEIGHT");
  std::vector<double> p;
  for (size_t i = 4; i < tok.size(); ++i) p.push_back(ParseDouble(tok[i], where, "PARAMS[" + std::to_string(i - 4) + "]"));
  double fx, fy, cx, cy;
  if (model == "SIMPLE_PINHOLE" || model == "SIMPLE_RADIAL" || model == "RADIAL") {
    fx = fy = p[0];
    cx = p[1];
    cy = p[2];
    if (model == "SIMPLE_RADIAL") c.dist[0] = p[3];
    if (model == "RADIAL") c.dist << p[3], p[4], 0, 0, 0;
  } else {  // PINHOLE, OPENCV, FULL_OPENCV: fx fy cx cy ...
    fx = p[0];
    fy = p[1];
    cx = p[2];
    cy = p[3];
    if (model == "OPENCV") c.dist << p[4], p[5], p[6], p[7], 0;
    if (model == "FULL_OPENCV") {
      if (p[9] != 0 || p[10] != 0 || p[11] != 0)
        throw InputError(where + "FULL_OPENCV with non-zero k4, k5 or k6 (a rational model) is not supported");
      c.dist << p[4], p[5], p[6], p[7], p[8];
    }
  }
  c.K << fx, 0, cx - 0.5, 0, fy, cy - 0.5, 0, 0, 1;
  return c;
}

// ---------------------------------------------------------------------------------------------
// Projection matrix lines

Eigen::Matrix<double, 3, 4> ParseP(const std::vector<std::string>& tok, size_t first, const std::string& where) {
  Eigen::Matrix<double, 3, 4> P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      P(r, c) = ParseDouble(tok[first + 4 * r + c], where, "p" + std::to_string(r + 1) + std::to_string(c + 1));
  return P;
}

std::string ToLower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::tolower(ch); });
  return s;
}

/// Sniffs an existing *.txt: Middlebury starts with a lone camera count; P-matrix lines have 15 tokens.
std::optional<CalibFormat> SniffTextFormat(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (IsCommentOrBlank(line)) continue;
    const std::vector<std::string> tok = SplitWhitespace(line);
    if (tok.size() == 1) return CalibFormat::kMiddleburyPar;
    if (tok.size() == 22) return CalibFormat::kMiddleburyPar;
    if (tok.size() == 15) return CalibFormat::kProjectionMatrices;
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

// -----------------------------------------------------------------------------------------------
// Format names and guessing

CalibFormat ParseCalibFormat(const std::string& name_in) {
  const std::string name = ToLower(name_in);
  if (name == "opencv" || name == "yaml") return CalibFormat::kOpenCvYaml;
  if (name == "middlebury") return CalibFormat::kMiddleburyPar;
  if (name == "colmap") return CalibFormat::kColmapText;
  if (name == "pmatrix") return CalibFormat::kProjectionMatrices;
  throw UsageError("unknown calibration format '" + name_in +
                   "' (expected opencv, middlebury, colmap or pmatrix)");
}

CalibFormat GuessCalibFormat(const fs::path& path) {
  const std::string ext = ToLower(path.extension().string());
  const std::string file = path.filename().string();
  if (ext == ".yaml" || ext == ".yml" || ext == ".xml" || ext == ".json") return CalibFormat::kOpenCvYaml;
  if (file == "cameras.txt" || file == "images.txt" || file == "points3D.txt") return CalibFormat::kColmapText;
  if (fs::is_directory(path)) return CalibFormat::kColmapText;
  if (ToLower(file).size() >= 8 && ToLower(file).substr(ToLower(file).size() - 8) == "_par.txt")
    return CalibFormat::kMiddleburyPar;
  if (ext == ".p") return CalibFormat::kProjectionMatrices;
  if (ext == ".txt") {
    if (fs::is_regular_file(path)) {
      if (auto sniffed = SniffTextFormat(path)) return *sniffed;
      throw UsageError(path.string() +
                       ": cannot tell whether this is a Middlebury par file or projection matrices; "
                       "pass --from/--to");
    }
    return CalibFormat::kProjectionMatrices;
  }
  if (ext.empty() && !fs::exists(path)) return CalibFormat::kColmapText;  // a folder to be created
  throw UsageError(path.string() +
                   ": cannot guess the calibration format from the path (use *.yaml, *_par.txt, a COLMAP "
                   "folder, *.P, or pass --from/--to)");
}

// -----------------------------------------------------------------------------------------------
// Middlebury *_par.txt

std::vector<Camera> ReadMiddleburyPar(const fs::path& path, int default_width, int default_height) {
  const std::vector<std::string> lines = ReadLines(path, "Middlebury par file");
  std::vector<Camera> cameras;
  std::set<std::string> names;
  int expected = -1;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (IsCommentOrBlank(lines[i])) continue;
    const std::string where = Where(path, static_cast<int>(i + 1));
    const std::vector<std::string> tok = SplitWhitespace(lines[i]);
    if (expected < 0) {
      if (tok.size() != 1) throw InputError(where + "expected the number of cameras on the first line");
      expected = ParseInt(tok[0], where, "camera count");
      if (expected <= 0) throw InputError(where + "expected a positive number of cameras");
      continue;
    }
    if (tok.size() != 22)
      throw InputError(where + "expected 'imgname k11 k12 k13 k21 k22 k23 k31 k32 k33 r11 ... r33 t1 t2 t3' "
                               "(22 fields), got " + std::to_string(tok.size()));
    Camera cam;
    cam.name = NameFromImage(tok[0]);
    const std::string where_cam = where + "camera '" + cam.name + "': ";
    CheckUnique(&names, cam.name, where);
    for (int k = 0; k < 9; ++k) cam.K(k / 3, k % 3) = ParseDouble(tok[1 + k], where_cam, "K");
    for (int k = 0; k < 9; ++k) cam.cam_from_world_R(k / 3, k % 3) = ParseDouble(tok[10 + k], where_cam, "R");
    for (int k = 0; k < 3; ++k) cam.cam_from_world_t[k] = ParseDouble(tok[19 + k], where_cam, "t");
    // Middlebury K's are written as 9 numbers; normalize a scaled last row (K(2,2) != 1).
    if (std::isfinite(cam.K(2, 2)) && cam.K(2, 2) != 0 && cam.K(2, 2) != 1) cam.K /= cam.K(2, 2);
    // Image size: from the image named in the line, next to the par file.
    const fs::path image = path.parent_path() / tok[0];
    cv::Mat img;
    if (fs::is_regular_file(image)) img = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
    if (!img.empty()) {
      cam.image_width = img.cols;
      cam.image_height = img.rows;
    } else if (default_width > 0 && default_height > 0) {
      cam.image_width = default_width;
      cam.image_height = default_height;
    } else {
      throw InputError(where_cam + "image " + image.string() +
                       " not found or unreadable, so its size is unknown (give --width and --height)");
    }
    cam.Validate(path.string());
    cameras.push_back(std::move(cam));
  }
  if (expected < 0) throw InputError(path.string() + ": empty Middlebury par file (expected the camera count)");
  if (static_cast<int>(cameras.size()) != expected)
    throw InputError(path.string() + ": the first line says " + std::to_string(expected) + " cameras but " +
                     std::to_string(cameras.size()) + " are listed");
  return cameras;
}

void WriteMiddleburyPar(const fs::path& path, const std::vector<Camera>& cameras) {
  ValidateAll(cameras, path);
  std::ostringstream os;
  os << cameras.size() << "\n";
  for (const Camera& cam : cameras) {
    RequireNoDistortion(cam, path, "Middlebury par");
    os << cam.name << ".png";
    for (int k = 0; k < 9; ++k) os << " " << Num(cam.K(k / 3, k % 3));
    for (int k = 0; k < 9; ++k) os << " " << Num(cam.cam_from_world_R(k / 3, k % 3));
    for (int k = 0; k < 3; ++k) os << " " << Num(cam.cam_from_world_t[k]);
    os << "\n";
  }
  WriteTextFileAtomically(path, os.str());
}

// -----------------------------------------------------------------------------------------------
// COLMAP text model

/// A COLMAP model is named by its folder or by one of its files.
fs::path ColmapFolder(const fs::path& path) {
  const std::string file = path.filename().string();
  return (file == "cameras.txt" || file == "images.txt" || file == "points3D.txt") ? path.parent_path() : path;
}

std::vector<Camera> ReadColmapText(const fs::path& folder_in) {
  const fs::path folder = ColmapFolder(folder_in);
  const fs::path cameras_txt = folder / "cameras.txt", images_txt = folder / "images.txt";
  // cameras.txt: CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]
  std::map<int, ColmapIntrinsics> intrinsics;
  {
    const std::vector<std::string> lines = ReadLines(cameras_txt, "COLMAP cameras.txt");
    for (size_t i = 0; i < lines.size(); ++i) {
      if (IsCommentOrBlank(lines[i])) continue;
      const std::string where = Where(cameras_txt, static_cast<int>(i + 1));
      const std::vector<std::string> tok = SplitWhitespace(lines[i]);
      if (tok.size() < 4) throw InputError(where + "expected 'CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]'");
      const int id = ParseInt(tok[0], where, "CAMERA_ID");
      if (intrinsics.count(id)) throw InputError(where + "CAMERA_ID " + std::to_string(id) + " appears twice");
      intrinsics[id] = ParseColmapCamera(tok, where);
    }
  }
  // images.txt: two lines per image; "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME", then POINTS2D.
  const std::vector<std::string> lines = ReadLines(images_txt, "COLMAP images.txt");
  std::map<int, Camera> by_image_id;
  std::set<std::string> names;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (IsCommentOrBlank(lines[i])) continue;
    const std::string where = Where(images_txt, static_cast<int>(i + 1));
    const std::vector<std::string> tok = SplitWhitespace(lines[i]);
    if (tok.size() < 10)
      throw InputError(where + "expected 'IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME', got " +
                       std::to_string(tok.size()) + " fields");
    ++i;  // the POINTS2D line (possibly empty) belongs to this image
    const int image_id = ParseInt(tok[0], where, "IMAGE_ID");
    if (by_image_id.count(image_id)) throw InputError(where + "IMAGE_ID " + std::to_string(image_id) + " appears twice");
    Camera cam;
    // NAME is the rest of the line (COLMAP allows spaces there).
    std::string name = tok[9];
    for (size_t k = 10; k < tok.size(); ++k) name += " " + tok[k];
    cam.name = NameFromImage(name);
    const std::string where_cam = where + "image '" + name + "': ";
    CheckUnique(&names, cam.name, where);
    const Eigen::Quaterniond q(ParseDouble(tok[1], where_cam, "QW"), ParseDouble(tok[2], where_cam, "QX"),
                               ParseDouble(tok[3], where_cam, "QY"), ParseDouble(tok[4], where_cam, "QZ"));
    if (!std::isfinite(q.norm()) || q.norm() < 1e-12)
      throw InputError(where_cam + "the quaternion QW QX QY QZ is zero or not finite");
    cam.cam_from_world_R = q.normalized().toRotationMatrix();
    for (int k = 0; k < 3; ++k) cam.cam_from_world_t[k] = ParseDouble(tok[5 + k], where_cam, "T");
    const int camera_id = ParseInt(tok[8], where_cam, "CAMERA_ID");
    auto it = intrinsics.find(camera_id);
    if (it == intrinsics.end())
      throw InputError(where_cam + "CAMERA_ID " + std::to_string(camera_id) + " is not in " + cameras_txt.string());
    cam.image_width = it->second.width;
    cam.image_height = it->second.height;
    cam.K = it->second.K;
    cam.dist = it->second.dist;
    cam.Validate(images_txt.string());
    by_image_id[image_id] = std::move(cam);
  }
  if (by_image_id.empty()) throw InputError(images_txt.string() + ": no image listed");
  std::vector<Camera> cameras;
  for (auto& kv : by_image_id) cameras.push_back(std::move(kv.second));
  return cameras;
}

void WriteColmapText(const fs::path& folder_in, const std::vector<Camera>& cameras) {
  const fs::path folder = ColmapFolder(folder_in);
  ValidateAll(cameras, folder);
  std::ostringstream cams, imgs;
  cams << "# Camera list with one line of data per camera:\n"
          "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
          "# Number of cameras: "
       << cameras.size() << "\n";
  imgs << "# Image list with two lines of data per image:\n"
          "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
          "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
          "# Number of images: "
       << cameras.size() << ", mean observations per image: 0\n";
  for (size_t i = 0; i < cameras.size(); ++i) {
    const Camera& cam = cameras[i];
    const int id = static_cast<int>(i + 1);
    if (cam.K(0, 1) != 0)
      throw InputError(folder.string() + ": camera '" + cam.name +
                       "' has a skewed K (K(0,1) != 0), which COLMAP camera models cannot hold");
    // COLMAP's principal point is relative to the top-left image corner (pixel centres at +0.5).
    const double fx = cam.K(0, 0), fy = cam.K(1, 1), cx = cam.K(0, 2) + 0.5, cy = cam.K(1, 2) + 0.5;
    const auto& d = cam.dist;
    cams << id << " ";
    if (!cam.HasDistortion()) {
      cams << "PINHOLE " << cam.image_width << " " << cam.image_height << " " << Num(fx) << " " << Num(fy) << " "
           << Num(cx) << " " << Num(cy);
    } else {
      cams << (d[4] == 0 ? "OPENCV " : "FULL_OPENCV ") << cam.image_width << " " << cam.image_height << " "
           << Num(fx) << " " << Num(fy) << " " << Num(cx) << " " << Num(cy) << " " << Num(d[0]) << " "
           << Num(d[1]) << " " << Num(d[2]) << " " << Num(d[3]);
      if (d[4] != 0) cams << " " << Num(d[4]) << " 0 0 0";
    }
    cams << "\n";
    const Eigen::Quaterniond q(cam.cam_from_world_R);
    const Eigen::Vector3d& t = cam.cam_from_world_t;
    imgs << id << " " << Num(q.w()) << " " << Num(q.x()) << " " << Num(q.y()) << " " << Num(q.z()) << " "
         << Num(t.x()) << " " << Num(t.y()) << " " << Num(t.z()) << " " << id << " " << cam.name << ".png\n\n";
  }
  WriteTextFileAtomically(folder / "cameras.txt", cams.str());
  WriteTextFileAtomically(folder / "images.txt", imgs.str());
  WriteTextFileAtomically(folder / "points3D.txt",
                          "# 3D point list with one line of data per point:\n"
                          "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
                          "# Number of points: 0, mean track length: 0\n");
}

// -----------------------------------------------------------------------------------------------
// Projection matrices

Camera CameraFromProjectionMatrix(const Eigen::Matrix<double, 3, 4>& P_in, const std::string& name, int width,
                                  int height) {
  Eigen::Matrix<double, 3, 4> P = P_in;
  if (!P.allFinite()) throw InputError("camera '" + name + "': projection matrix contains NaN or inf");
  Eigen::Matrix3d M = P.leftCols<3>();
  const double scale = M.norm();
  if (!(scale > 0) || std::abs(M.determinant()) <= 1e-12 * scale * scale * scale)
    throw InputError("camera '" + name + "': projection matrix is degenerate (its left 3x3 block is singular)");
  // P is defined up to scale, sign included; K [R | t] with det R = +1 and K's diagonal > 0 has
  // det M = det K > 0, so pick the sign that makes det M positive.
  if (M.determinant() < 0) {
    P = -P;
    M = -M;
  }
  // RQ decomposition M = K R from the QR decomposition of the row-reversed transpose
  // (Hartley & Zisserman, A4.1.1): with J the exchange matrix, (J M)^T = Q U gives
  // M = (J U^T J) (J Q^T), an upper-triangular times an orthogonal matrix.
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1;
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr((J * M).transpose());
  const Eigen::Matrix3d Q = qr.householderQ();
  const Eigen::Matrix3d U = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d K = J * U.transpose() * J;
  Eigen::Matrix3d R = J * Q.transpose();
  // Make K's diagonal positive: K R = (K D)(D R) for D = diag(+-1).
  const Eigen::Vector3d signs(K(0, 0) < 0 ? -1 : 1, K(1, 1) < 0 ? -1 : 1, K(2, 2) < 0 ? -1 : 1);
  K = K * signs.asDiagonal();
  R = signs.asDiagonal() * R;
  // P = s K' [R | t] with K'(2,2) = 1: t = K'^-1 p4 / s.
  const double s = K(2, 2);
  K /= s;
  K(1, 0) = K(2, 0) = K(2, 1) = 0;
  K(2, 2) = 1;
  Camera cam;
  cam.name = name;
  cam.image_width = width;
  cam.image_height = height;
  cam.K = K;
  cam.cam_from_world_R = R;
  cam.cam_from_world_t = K.inverse() * P.col(3) / s;
  return cam;
}

std::vector<Camera> ReadProjectionMatrices(const fs::path& path) {
  const std::vector<std::string> lines = ReadLines(path, "projection matrix file");
  std::vector<Camera> cameras;
  std::set<std::string> names;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (IsCommentOrBlank(lines[i])) continue;
    const std::string where = Where(path, static_cast<int>(i + 1));
    const std::vector<std::string> tok = SplitWhitespace(lines[i]);
    if (tok.size() != 15)
      throw InputError(where + "expected 'name width height p11 p12 p13 p14 p21 ... p34' (15 fields), got " +
                       std::to_string(tok.size()));
    const std::string where_cam = where + "camera '" + tok[0] + "': ";
    CheckUnique(&names, tok[0], where);
    const int width = ParseInt(tok[1], where_cam, "width");
    const int height = ParseInt(tok[2], where_cam, "height");
    Camera cam;
    try {
      cam = CameraFromProjectionMatrix(ParseP(tok, 3, where_cam), tok[0], width, height);
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
    cam.Validate(path.string());
    cameras.push_back(std::move(cam));
  }
  if (cameras.empty()) throw InputError(path.string() + ": no projection matrix found");
  return cameras;
}

void WriteProjectionMatrices(const fs::path& path, const std::vector<Camera>& cameras) {
  ValidateAll(cameras, path);
  std::ostringstream os;
  os << "# obscura projection matrices: name width height P (3x4 row-major, P = K [R | t], pixel (0,0) = "
        "centre of the top-left pixel)\n";
  for (const Camera& cam : cameras) {
    RequireNoDistortion(cam, path, "projection-matrix");
    const Eigen::Matrix<double, 3, 4> P = cam.ProjectionMatrix();
    os << cam.name << " " << cam.image_width << " " << cam.image_height;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) os << " " << Num(P(r, c));
    os << "\n";
  }
  WriteTextFileAtomically(path, os.str());
}

// -----------------------------------------------------------------------------------------------
// Dispatch

std::vector<Camera> ReadCalibration(const fs::path& path, CalibFormat format) {
  switch (format) {
    case CalibFormat::kOpenCvYaml: return ReadCamerasOpenCv(path);
    case CalibFormat::kMiddleburyPar: return ReadMiddleburyPar(path);
    case CalibFormat::kColmapText: return ReadColmapText(path);
    case CalibFormat::kProjectionMatrices: return ReadProjectionMatrices(path);
  }
  throw std::logic_error("ReadCalibration: unhandled format");
}

void WriteCalibration(const fs::path& path, CalibFormat format, const std::vector<Camera>& cameras) {
  switch (format) {
    case CalibFormat::kOpenCvYaml:
      ValidateAll(cameras, path, /*text_format=*/false);
      WriteCamerasOpenCv(path, cameras);
      return;
    case CalibFormat::kMiddleburyPar: WriteMiddleburyPar(path, cameras); return;
    case CalibFormat::kColmapText: WriteColmapText(path, cameras); return;
    case CalibFormat::kProjectionMatrices: WriteProjectionMatrices(path, cameras); return;
  }
  throw std::logic_error("WriteCalibration: unhandled format");
}

}  // namespace obscura
