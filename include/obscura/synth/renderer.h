// SPDX-License-Identifier: Apache-2.0
/// @file renderer.h
/// @brief Ray casting of analytic scenes: colour radiance, visible labels and true silhouettes.
///
/// Design: one primary ray per pixel centre, through the camera's exact (distorted) pixel ray
/// (Camera::PixelRay, tabulated once per camera), so that rendered images and ground-truth masks
/// share the calibration's projection to floating-point accuracy. The world is a ground plane
/// z = 0 with paving texture, a textured far cylinder (buildings) and sky, static occluders
/// (unions of primitives) and bodies (unions of capsules with labels). Shading is Lambertian:
/// albedo * (ambient + sun * max(0, n.l) * visibility), where visibility comes from a shadow
/// ray towards the sun tested against occluders and bodies, so people cast shadows on the ground
/// and on occluders. Per pixel the renderer also writes
///   visible_label:    label of the body hit by the primary ray (0 if none: occluders hide bodies),
///   silhouette_label: label of the front-most body along the ray ignoring occluders.
/// The visible and silhouette labels come from one trace of the people along the pixel ray: the
/// nearest person is the silhouette label, and it is visible if it is nearer than the static hit.
/// Rows are rendered in parallel with TBB; each pixel depends only on its own ray, so the result
/// does not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "obscura/core/camera.h"
#include "obscura/synth/primitive.h"
#include "obscura/synth/walker.h"

namespace obscura::synth {

struct Occluder {
  std::string name;
  std::vector<Primitive> parts;
  Aabb bounds;
  Eigen::Vector3d albedo = Eigen::Vector3d::Constant(0.5);  // linear RGB
};

/// A labelled dynamic object (a posed person) with its clothing colours (linear RGB).
struct Body {
  int label = 1;
  std::vector<BodyCapsule> capsules;
  Aabb bounds;
  Eigen::Vector2d heading = Eigen::Vector2d::UnitX();
  Eigen::Vector3d shirt = Eigen::Vector3d(0.6, 0.2, 0.2);
  Eigen::Vector3d trousers = Eigen::Vector3d(0.1, 0.12, 0.25);
  Eigen::Vector3d skin = Eigen::Vector3d(0.75, 0.55, 0.42);
  Eigen::Vector3d hair = Eigen::Vector3d(0.08, 0.06, 0.04);
};

struct Lighting {
  Eigen::Vector3d to_sun = Eigen::Vector3d(0.5, 0.3, 0.8).normalized();  // unit, world
  double sun_intensity = 1.6;
  double ambient = 0.45;
  // Passing clouds (LightSpec): direct light *= 1 - clouds * CloudCover(x - offset) (0: clear sky).
  double clouds = 0.0;
  double cloud_size_m = 8.0;
  Eigen::Vector2d cloud_offset_m = Eigen::Vector2d::Zero();  // how far the cloud field has drifted
};

struct WorldScene {
  std::vector<Occluder> occluders;
  std::vector<Body> bodies;
  Lighting light;
  double far_radius_m = 40.0;
  double far_height_m = 14.0;
  double ground_tile_m = 0.6;
  std::uint32_t texture_seed = 1;  // procedural textures (ground, buildings, stone, cloth)
};

/// Per-pixel unit ray directions of a camera, row-major, world frame.
struct CameraRays {
  Eigen::Vector3d origin_in_world = Eigen::Vector3d::Zero();
  int width = 0, height = 0;
  std::vector<Eigen::Vector3f> direction_in_world;
};
/// Tabulates Camera::PixelRay at every pixel centre (in parallel).
CameraRays ComputeCameraRays(const Camera& camera);

struct RenderOptions {
  bool color = true;    // false: labels only (no shading, no shadow rays)
  bool shadows = true;  // cast shadow rays towards the sun
};

struct RenderedView {
  cv::Mat radiance_rgb;      // CV_32FC3, linear RGB (R, G, B order), empty if !color
  cv::Mat visible_label;     // CV_8UC1
  cv::Mat silhouette_label;  // CV_8UC1
  std::uint64_t rays = 0;    // rays traced this call: one per pixel (people, and the static world
                             // if not cached) plus one per shadow ray
};

/// The frame-invariant part of a view: the first hit of each pixel ray against the static world
/// (ground, far facades, sky, occluders) with its distance, albedo and normal. Static geometry
/// and textures do not move, so this G-buffer is computed once per camera; each frame then only
/// traces the people along the same rays (up to the static distance) and the shadow rays (the
/// sun moves, so shadows are recomputed every frame).
struct StaticLayer {
  enum Kind : std::uint8_t { kSky = 0, kFar = 1, kSurface = 2 };  // surface: ground or occluder
  std::vector<float> t;                      // distance along the unit ray; +inf for the sky
  std::vector<Eigen::Vector3f> albedo;       // linear RGB; for the sky its radiance
  std::vector<Eigen::Vector3f> normal;       // unit, world
  std::vector<std::uint8_t> kind;
  std::vector<std::int16_t> occluder;        // occluder index or -1
};
StaticLayer ComputeStaticLayer(const CameraRays& rays, const WorldScene& scene);

/// Renders one view. `static_layer` must come from ComputeStaticLayer for the same rays and the
/// same static world (scene.occluders, far background, ground); scene.bodies and scene.light may
/// change from call to call.
RenderedView RenderView(const CameraRays& rays, const StaticLayer& static_layer, const WorldScene& scene,
                        const RenderOptions& options = {});
/// Convenience: computes the static layer, then renders.
RenderedView RenderView(const CameraRays& rays, const WorldScene& scene, const RenderOptions& options = {});

/// Builds the renderer's occluder (with bounds) from parts.
Occluder MakeOccluder(const std::string& name, const std::vector<Primitive>& parts, const Eigen::Vector3d& albedo);
/// Builds a body from a pose.
Body MakeBody(int label, const PersonPose& pose);

}  // namespace obscura::synth
