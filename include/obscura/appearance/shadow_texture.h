// SPDX-License-Identifier: Apache-2.0
/// @file shadow_texture.h
/// @brief Texture consistency of a shadow (or relit) explanation: a cast shadow dims the
/// background but keeps its texture; a grey shirt or dark trousers that happen to be a darker (or
/// brighter) copy of the background's colour do not carry the background's texture.
///
/// Per pixel, over a (2r + 1)² window, the normalized cross-correlation of the frame's luminance
/// Y = B + G + R with the background mean's luminance:
///   ncc = cov(Y, Y_B) / sqrt(var(Y) var(Y_B)).
/// Under a shadow of attenuation α and luminance noise variance N (the background model's
/// variance summed over channels), E ncc ≈ 1 / sqrt(1 + N / (α² var(Y_B))): at var(Y_B) >= 4 N
/// and α >= 0.5 that is >= 0.7, while an object unrelated to the background gives ncc ≈ 0
/// (+- 1/(2r + 1)). The test is only made where the background is textured, var(Y_B) >=
/// `texture_min_snr` · N (on a flat background the texture cannot tell; the shadow term is kept).
/// A pixel whose background is textured and whose ncc < `texture_min_ncc` may not be explained
/// by the shadow or relit branch. Cost: six box filters per frame and view.
///
/// Known limit: within r pixels of a shadow's edge the window holds both sides, the step in α
/// lowers the correlation, and those pixels keep only the plain Gaussian (a thin band).
#pragma once

#include <opencv2/core.hpp>

namespace obscura {

class BackgroundModel;
struct ShadowModelOptions;

/// CV_8UC1, 255 where the frame's texture contradicts the background's (the shadow and relit
/// branches are refused there), 0 elsewhere; only the rows/spans of the model's footprint are
/// meaningful.
cv::Mat ShadowTextureMismatch(const cv::Mat& bgr, const BackgroundModel& background, const ShadowModelOptions& options);

}  // namespace obscura
