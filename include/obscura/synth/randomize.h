// SPDX-License-Identifier: Apache-2.0
/// @file randomize.h
/// @brief `obscura synth <preset> --randomize SEED`: a scene of the preset's kind that the project
/// did not design (randomized clothing, imaging chain, lighting, layout and people).
///
/// The preset fixes the kind of scene (volume, camera count and image size, occluder set, number
/// and region of people); RandomizeSpec then redraws, from one std::mt19937 seeded with SEED and in
/// a fixed order (docs/synth.md "Randomized scenes" lists every range):
///   - clothing: achromatic (grey shirt, dark grey trousers), background-like (paving or occluder
///     colours) or chromatic, and the person's height;
///   - the imaging chain: per-camera gamma x 0.9-1.1, per-channel gains +-15 % that drift over time
///     (white balance), exposure, blur, noise, JPEG, lens distortion on about 1/3 of the cameras,
///     camera roll, vignetting;
///   - lighting: sun azimuth and elevation (low suns cast long sharp shadows of the occluders), its
///     drift, ambient, passing clouds;
///   - layout: each occluder moved and turned rigidly, each camera moved around its place;
///   - people: their number (preset's count -1..+2), paths, speeds, start times, whether they
///     enter from outside the volume.
/// The result depends only on (base spec, SEED): same seed, same bytes.
#pragma once

#include "obscura/synth/synth_spec.h"

namespace obscura::synth {

/// The randomized scene of `base`'s kind. `base.frames` and `base.fps` must be final (paths are
/// drawn long enough for the sequence). Sets seed = `seed` (textures and noise follow it too).
SynthSpec RandomizeSpec(const SynthSpec& base, unsigned seed);

/// Scales every camera's image size by `scale` (> 0; width and height rounded, at least 8 px):
/// smaller benchmark scenes with the same layout.
void ScaleImages(SynthSpec* spec, double scale);

}  // namespace obscura::synth
