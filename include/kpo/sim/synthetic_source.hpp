/// @file
/// `synthetic_source`: an `ImageSource` (vision/concepts.hpp) of rendered random ropes with
/// their exact ground truth, for testing the vision pipeline and whatever consumes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "kpo/core/error.hpp"
#include "kpo/core/random.hpp"
#include "kpo/sim/rope_generator.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/vision/camera.hpp"
#include "kpo/vision/concepts.hpp"
#include "kpo/vision/frame.hpp"

namespace kpo {

/// Settings of a `synthetic_source`.
struct synthetic_source_config {
  rope_generator_config rope;  ///< rope shape; `rope.crossings` is drawn per frame (below)
  render_config render;        ///< image size, colours, noise, holes
  int min_crossings = 0;       ///< each frame has a uniform crossing count in [min, max]
  int max_crossings = 3;
  std::size_t frames = 1;  ///< number of frames before `next()` returns nullopt
  std::uint64_t seed = 0;  ///< frame i uses seeds derived from (seed, i) only
};

/// A model of `ImageSource`: each `next()` generates a random rope (`generate_rope`), renders it
/// (`rope_renderer`) and returns the frame; `truth()` and `last_render()` give the ground truth
/// of the frame last returned. Frame i depends only on (config, i), so sources with the same
/// config produce identical sequences.
class synthetic_source {
 public:
  using frame_type = kpo::frame;

  /// @throws invalid_input for a bad configuration (crossing range, rope or render settings).
  template <class = void>
  synthetic_source(const camera& cam, const synthetic_source_config& cfg)
      : cam_(cam), cfg_(cfg), renderer_(cam, cfg.render) {
    if (cfg.min_crossings < 0 || cfg.max_crossings < cfg.min_crossings)
      detail::raise<invalid_input>("synthetic_source_config: crossing range [" +
                                   std::to_string(cfg.min_crossings) + ", " +
                                   std::to_string(cfg.max_crossings) + "] is empty or negative");
    rope_generator_config probe = cfg.rope;
    probe.crossings = cfg.max_crossings;
    validate(probe);
  }

  /// The next frame, or nullopt after `frames` frames.
  /// @throws invalid_input if no rope with the drawn crossing count fits (see `generate_rope`).
  template <class = void>
  std::optional<frame_type> next() {
    if (index_ >= cfg_.frames) return std::nullopt;
    const std::uint64_t base = splitmix64(cfg_.seed ^ (0x632be59bd9b4e019ull * (index_ + 1)));
    random_engine pick(splitmix64(base));
    rope_generator_config rc = cfg_.rope;
    rc.crossings = pick.integer(cfg_.min_crossings, cfg_.max_crossings);
    truth_ = generate_rope(cam_, cfg_.render.width, cfg_.render.height, rc, pick.bits());
    if (!render_) render_.emplace();
    renderer_.render(truth_->centreline, pick.bits(), *render_, workspace_);
    ++index_;
    return render_->image;
  }

  /// Ground truth (centreline, crossings, K-data, P-data) of the frame last returned.
  /// Precondition: `next()` has returned a frame.
  template <class = void>
  [[nodiscard]] const generated_rope& truth() const {
    KPO_ASSERT(truth_.has_value(), "synthetic_source::truth() before the first frame");
    return *truth_;
  }
  /// The last rendered frame with its rope and hole masks. Precondition: as `truth()`.
  template <class = void>
  [[nodiscard]] const rendered_frame& last_render() const {
    KPO_ASSERT(render_.has_value(), "synthetic_source::last_render() before the first frame");
    return *render_;
  }
  /// An empty-table frame with the same texture (for background subtraction).
  template <class = void>
  [[nodiscard]] kpo::frame background(std::uint64_t noise_seed = 0) const {
    return renderer_.render_background(noise_seed);
  }
  /// How many frames have been returned.
  [[nodiscard]] std::size_t index() const noexcept { return index_; }
  [[nodiscard]] const camera& camera_model() const noexcept { return cam_; }
  [[nodiscard]] const synthetic_source_config& config() const noexcept { return cfg_; }

 private:
  camera cam_;
  synthetic_source_config cfg_;
  rope_renderer renderer_;
  std::size_t index_ = 0;
  std::optional<generated_rope> truth_;
  std::optional<rendered_frame> render_;
  render_workspace workspace_;
};

static_assert(ImageSource<synthetic_source>);

}  // namespace kpo
