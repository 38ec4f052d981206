/// @file
/// `mujoco_top_camera`: the simulated top camera over a `mujoco_world`, an `ImageSource`
/// (vision/concepts.hpp) that renders the rope's centreline with `rope_renderer` (RGB + height,
/// noise as configured) once the arms are out of view (docs/simulation.md).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/sim/mujoco/world.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/concepts.hpp"
#include "kpo/vision/frame.hpp"

namespace kpo {

/// Settings of `mujoco_top_camera`. Default: 1 mm per pixel over x ∈ [0.25, 0.95] m,
/// y ∈ [−0.45, 0.45] m (the work area with 0.1 m to spare), heights in 0.1 mm units: write
/// `camera` with kpo/io/json.hpp's `to_json` for the camera file the vision pipeline reads.
struct mujoco_camera_config {
  camera cam = camera(0.001, Eigen::Vector2d(0.25, 0.45), 0.0001);
  render_config render = default_render();
  std::uint64_t seed = 0;  ///< frame i's noise comes from (seed, i) only
  std::size_t frames = std::numeric_limits<std::size_t>::max();  ///< then `next()` is nullopt

  [[nodiscard]] static render_config default_render() {
    render_config r;
    r.width = 700;
    r.height = 900;
    return r;
  }
};

/// A model of `ImageSource` over a world (which must outlive it). `next()` renders the rope as
/// it is now; it refuses (throws) while an arm is inside the camera's view, since the real
/// camera would see the arm instead of the rope: the executor moves the arms out first.
class mujoco_top_camera {
 public:
  using frame_type = kpo::frame;

  /// @throws invalid_input for a bad render configuration.
  mujoco_top_camera(const mujoco_world& world, const mujoco_camera_config& cfg = {})
      : world_(&world), cfg_(cfg), renderer_(cfg.cam, cfg.render) {}

  /// The next frame, or nullopt after `frames` frames.
  /// @throws invalid_input naming the arm link in view (see `occlusion`).
  std::optional<frame_type> next() {
    if (index_ >= cfg_.frames) return std::nullopt;
    if (const auto o = occlusion()) detail::raise<invalid_input>("mujoco_top_camera: " + *o);
    render_now();
    return last_.image;
  }

  /// Renders the rope as it is now whatever the arms do (for pictures and debugging) and
  /// counts it as a frame. The result is `last_render()`.
  const rendered_frame& render_now() {
    const std::uint64_t s =
        splitmix64(cfg_.seed ^ (0x9e3779b97f4a7c15ull * (index_ + 1)));
    centreline_.points = world_->centreline();
    centreline_.tangents.clear();
    centreline_.radius = world_->config().rope.radius();
    centreline_.spacing = 0;
    renderer_.render(centreline_, s, last_, ws_);
    ++index_;
    return last_;
  }

  /// Why the view is blocked: the first arm part (link capsule or hand) whose top-down
  /// footprint overlaps the image, or nullopt when both arms are out of view.
  [[nodiscard]] std::optional<std::string> occlusion() const {
    if (!world_->has_arms()) return std::nullopt;
    const camera& c = cfg_.cam;
    const double w = cfg_.render.width, h = cfg_.render.height;
    const auto in_view = [&](const Eigen::Vector3d& p, double r) {
      // The footprint of a ball of radius r: its centre within r (in pixels) of the image.
      const Eigen::Vector2d px = c.to_pixel(p.head<2>());
      const double rp = r / c.meters_per_pixel();
      return px.x() > -rp && px.x() < w - 1 + rp && px.y() > -rp && px.y() < h - 1 + rp;
    };
    for (arm_id a : {arm_id::main, arm_id::helper}) {
      const mujoco_arm_config& ac =
          a == arm_id::main ? world_->config().main : world_->config().helper;
      const auto frames = world_->kinematics(a).chain().frames(world_->joints(a));
      const double radius =
          std::max({ac.radius_base, ac.radius_upper, ac.radius_fore, ac.radius_wrist});
      for (std::size_t i = 0; i + 1 < frames.size(); ++i)
        for (int k = 0; k <= 10; ++k) {
          const Eigen::Vector3d p =
              frames[i].translation() +
              (frames[i + 1].translation() - frames[i].translation()) * (k / 10.0);
          if (in_view(p, radius))
            return ac.name + " arm link " + std::to_string(i + 1) + " is in view at (" +
                   std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                   std::to_string(p.z()) + ")";
        }
      const Eigen::Vector3d tcp = world_->tool_pose(a).translation();
      if (in_view(tcp, ac.gripper.open_width))
        return ac.name + " hand is in view at (" + std::to_string(tcp.x()) + ", " +
               std::to_string(tcp.y()) + ", " + std::to_string(tcp.z()) + ")";
    }
    return std::nullopt;
  }

  /// The camera model of the frames (orthographic, table frame): the camera file's content.
  [[nodiscard]] const camera& camera_model() const noexcept { return cfg_.cam; }
  /// The last frame with its exact rope and hole masks. Precondition: a frame was rendered.
  [[nodiscard]] const rendered_frame& last_render() const noexcept { return last_; }
  /// The centreline the last frame shows (table frame).
  [[nodiscard]] const rope_centreline& last_centreline() const noexcept { return centreline_; }
  /// An empty-table frame with the same texture (for background subtraction).
  [[nodiscard]] kpo::frame background(std::uint64_t noise_seed = 0) const {
    return renderer_.render_background(noise_seed);
  }

 private:
  const mujoco_world* world_;
  mujoco_camera_config cfg_;
  rope_renderer renderer_;
  rendered_frame last_;
  render_workspace ws_;
  rope_centreline centreline_;
  std::size_t index_ = 0;
};

static_assert(ImageSource<mujoco_top_camera>);

}  // namespace kpo
