// SPDX-License-Identifier: Apache-2.0
/// @file foreground_share.h
/// @brief Per-pixel silhouette likelihoods for the occluder model, as the "foreground share"
///        m = L_1 / (L_0 + L_1) in [0, 1], one CV_32FC1 map per view and frame.
///
/// The occluder terms (eqs. 6-9) are linear in p(I | S = 0, B) = L_0 and p(I | S = 1) = L_1, and
/// every view's common scale cancels in eq. (10), so only their ratio matters; a share in [0, 1]
/// keeps it finite even for exact 0 / 255 masks. Converters from the three inputs the pipeline
/// has: 8-bit masks, the evidence maps of appearance/silhouette_sensor.h, and log-likelihoods.
#pragma once

#include <opencv2/core.hpp>

namespace obscura {

/// m = mask / 255 (the mask value is the probability of foreground, as in the dataset contract).
cv::Mat ForegroundShareFromMask(const cv::Mat& mask8u);

/// Inverts EvidenceFromMask: an evidence map e = log 𝒫_1 - log 𝒫_∅ made with detection rate
/// `p_detect` (𝒫_1 = P_d m + (1 - P_d)(1 - m), 𝒫_∅ = (1 - P_d) m + P_d (1 - m)) gives back
/// m = (r P_d - (1 - P_d)) / ((2 P_d - 1)(1 + r)), r = exp(e), clamped to [0, 1].
cv::Mat ForegroundShareFromEvidence(const cv::Mat& evidence32f, double p_detect);

/// m = sigmoid(log L_1 - log L_0) from per-pixel log-likelihoods (both CV_32FC1).
cv::Mat ForegroundShareFromLogLikelihoods(const cv::Mat& log_l_background,
                                          const cv::Mat& log_l_object);

}  // namespace obscura
