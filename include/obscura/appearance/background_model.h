// SPDX-License-Identifier: Apache-2.0
/// @file background_model.h
/// @brief Per-camera background colour model B_i: an independent RGB Gaussian per pixel.
///
/// Design (docs/method.md, "Inputs and state": L_∅(I) = N(I; μ_B, Σ_B)):
///  - Σ_B is diagonal (one variance per channel and pixel). A full 3x3 covariance per pixel
///    would cost 6 floats per pixel for a gain that the sensor model (which caps every pixel's
///    evidence at log(P_d / (1 - P_d))) does not need; channel correlation of sensor noise is weak.
///  - Learning is streamed: BackgroundAccumulator runs Welford's update per pixel and channel in
///    double precision, so only one frame is in memory at a time (a video is read sequentially).
///  - Every variance is floored at `variance_floor` (8-bit colour units squared). A background
///    seen in a few identical frames (static, or re-encoded video) would otherwise get a variance
///    near 0 and turn any sensor noise or JPEG / video-codec error of the live frame into
///    "foreground". The default 16 (σ = 4 levels) is the order of 8-bit sensor noise plus JPEG
///    quantization error at usual quality settings.
///  - Colour units are 8-bit values everywhere (0..255 per channel), so densities are per
///    (8-bit level)^3 and the uniform model U is 1/256^3 (log = -16.636).
///
/// A saved model is three standard files: `<base>.yml` (OpenCV FileStorage metadata: camera name,
/// image size, background source and frame range, floor, and a checksum of each image),
/// `<base>.mean.tiff` and `<base>.variance.tiff` (32-bit float BGR TIFF, lossless). FileStorage
/// alone would be simpler but parses a 720x480 float model in ~1 s; TIFF loads in milliseconds.
/// Each file is written atomically, images first and the metadata last, and Load verifies the
/// checksums, so a torn, stale or foreign set is detected (InputError).
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "obscura/appearance/pixel_footprint.h"

namespace obscura {

/// log(1/256^3): the uniform colour density of the unidentified label U (method, "Inputs").
constexpr double kLogUniformColorDensity = -16.635532333438686;  // -3 * log(256)

struct BackgroundModelOptions {
  /// Lower bound on every per-pixel, per-channel variance, in (8-bit level)^2. Default 16
  /// (σ = 4): sensor noise + JPEG/codec error. Must be > 0.
  double variance_floor = 16.0;
  /// Fewest background frames accepted by Learn (the variance of fewer frames is meaningless).
  int min_frames = 2;
  /// Use every `frame_stride`-th frame of the background range (1 = all). Consecutive video
  /// frames are strongly correlated, so a stride > 1 costs little accuracy and saves decoding.
  int frame_stride = 1;
  /// Few background frames (issue #21: 10): the per-pixel variance of n frames is itself noisy
  /// (relative s.d. sqrt(2/(n-1)) = 0.47 at n = 10) and a new frame deviates from the n-frame mean
  /// by σ²(1 + 1/n). With ν = `variance_prior_frames` > 0 the learned variance is the posterior
  /// predictive one (background_variance_prior.h): shrunk towards the image's per-channel median
  /// variance with the weight of ν frames, then x (1 + 1/n). 0 = the plain n-frame variance.
  double variance_prior_frames = 0.0;
  bool Check(std::string* error) const;
};

/// Streaming per-pixel mean/variance (Welford). Add frames one at a time, then Finish().
class BackgroundAccumulator {
 public:
  /// Adds one 8UC3 BGR frame; all frames must have the same size (else InputError).
  void Add(const cv::Mat& bgr);
  int Count() const { return count_; }
  /// Mean (CV_32FC3) of the frames so far.
  cv::Mat Mean() const;
  /// Population variance (divided by n, CV_32FC3), without the floor.
  cv::Mat Variance() const;

 private:
  int count_ = 0;
  cv::Mat mean_;  // CV_64FC3
  cv::Mat m2_;    // CV_64FC3, sum of squared deviations
};

/// Where a model was learned from: stored with it and compared on reuse.
struct BackgroundModelSource {
  std::string camera_name;
  std::string background_pattern;  // scene.yaml `background` value (empty if unknown)
  int first_frame = 0;
  int last_frame = -1;
  int frame_stride = 1;
};

class BackgroundModel {
 public:
  BackgroundModel() = default;
  /// Takes a mean and an (unfloored) variance, both CV_32FC3 of the same size; applies the floor.
  BackgroundModel(BackgroundModelSource source, cv::Mat mean, cv::Mat variance,
                  int frames_used, double variance_floor);

  /// Streams the frames of `source` for camera `camera_index` from `frames` (a FrameSource of the
  /// scene's `background` stream, or anything with the same Read signature).
  template <typename FrameReader>
  static BackgroundModel Learn(const FrameReader& frames, int camera_index,
                               const BackgroundModelSource& source,
                               const BackgroundModelOptions& options);

  /// Per-pixel natural-log density log N(I; g ⊙ μ_B, Σ_B) of an 8UC3 BGR frame, CV_32FC1, in 8-bit
  /// colour units. `gain_bgr` (per channel, B G R order) multiplies the mean: the illumination
  /// compensation of color_compensation.h; (1, 1, 1) = none. Row-parallel.
  ///
  /// `neighborhood_radius_px` r > 0 tolerates a small misregistration between the background
  /// frames and the live frame (camera vibration, rolling re-encoding): the density of I(x) is the
  /// best over the models of the (2r+1)^2 pixels x' around x, max_x' N(I(x); g ⊙ μ(x'), Σ(x')).
  /// Without it every strong image edge turns into a thin false silhouette when the image moves by
  /// a pixel. r = 0 is the plain per-pixel model. A pixel whose own model already gives at least
  /// `accept_log_likelihood` (plus `accept_offset(x)` if that CV_32FC1 map is given) keeps that
  /// value without searching the window (a lower bound of the windowed maximum; the default +inf
  /// always searches, i.e. is exact).
  cv::Mat LogLikelihood(const cv::Mat& bgr, const cv::Vec3f& gain_bgr = cv::Vec3f(1, 1, 1),
                        int neighborhood_radius_px = 0,
                        float accept_log_likelihood = std::numeric_limits<float>::infinity(),
                        const cv::Mat& accept_offset = cv::Mat()) const;
  /// The same density at one pixel (reference implementation for tests and tools).
  double LogLikelihoodAt(int x, int y, const cv::Vec3b& bgr,
                         const cv::Vec3f& gain_bgr = cv::Vec3f(1, 1, 1)) const;

  /// Writes the model: `path` is the metadata file (`<base>.yml`), the images go next to it.
  void Save(const std::filesystem::path& path) const;
  /// The two image files that belong to metadata file `path`.
  static std::filesystem::path MeanImagePath(const std::filesystem::path& path);
  static std::filesystem::path VarianceImagePath(const std::filesystem::path& path);
  /// Reads a model; throws InputError naming the file if it is unreadable or malformed, or if it
  /// was learned for another camera or image size than expected (an empty expected name or
  /// a zero size skips that check).
  static BackgroundModel Load(const std::filesystem::path& path,
                              const std::string& expected_camera = "",
                              const cv::Size& expected_size = cv::Size());

  bool Empty() const { return mean_.empty(); }
  cv::Size Size() const { return mean_.size(); }
  const BackgroundModelSource& Source() const { return source_; }
  const cv::Mat& Mean() const { return mean_; }          // CV_32FC3, BGR
  const cv::Mat& Variance() const { return variance_; }  // CV_32FC3, floored

  /// The pixels where LogLikelihood (and ComputePixelLikelihoods) evaluate the model: the view's
  /// footprint of the reconstruction volume (pixel_footprint.h; whole image by default). Outside,
  /// LogLikelihood gives the model's own peak log N(μ; μ, Σ) ("the frame is the background
  /// there"). Not saved with the model. Throws std::invalid_argument if it has another row count.
  void SetFootprint(PixelFootprint footprint);
  const PixelFootprint& Footprint() const { return footprint_; }
  int FramesUsed() const { return frames_used_; }
  double VarianceFloor() const { return variance_floor_; }

 private:
  void Precompute();
  BackgroundModelSource source_;
  cv::Mat mean_, variance_;
  cv::Mat inv_variance_;  // CV_32FC3
  cv::Mat log_norm_;      // CV_32FC1: -0.5 Σ_c log(2π σ_c²)
  PixelFootprint footprint_;
  int frames_used_ = 0;
  double variance_floor_ = 0;
};

// ---------------------------------------------------------------------------------------------
/// Non-template worker behind Learn: `read(frame)` returns one 8UC3 BGR frame.
BackgroundModel LearnBackgroundModel(const std::function<cv::Mat(int frame)>& read,
                                     const BackgroundModelSource& source,
                                     const BackgroundModelOptions& options);

template <typename FrameReader>
BackgroundModel BackgroundModel::Learn(const FrameReader& frames, int camera_index,
                                       const BackgroundModelSource& source,
                                       const BackgroundModelOptions& options) {
  return LearnBackgroundModel([&](int frame) { return frames.Read(camera_index, frame); }, source,
                              options);
}

}  // namespace obscura
