/// @file
/// Policy concepts of the vision layer: `FrameLike` and `ImageSource`
/// (docs/architecture.md#policies).
#pragma once

#include <concepts>
#include <optional>
#include <utility>

#include "kpo/vision/frame.hpp"

namespace kpo {

/// A frame type the pipeline can read: `std::as_const(f).view()` yields something convertible
/// to `frame_view` (an RGB view and a height view of the same size). Models: `kpo::frame`.
template <class F>
concept FrameLike = requires(const F& f) {
  { f.view() } -> std::convertible_to<frame_view>;
};

/// A source of frames, the vision layer's input policy (docs/concepts/image-source.md): a camera
/// driver, a recorded demonstration, or the renderer of `kpo/sim/synthetic_source.hpp`.
///
/// Requirements: a nested `frame_type` modelling `FrameLike`, and `s.next()` returning
/// `std::optional<frame_type>`: the next frame, or `std::nullopt` once the source is exhausted.
/// `next()` may block (a camera) and may throw a `kpo::invalid_input` for a frame it cannot
/// deliver. Models: `kpo::synthetic_source`.
template <class S>
concept ImageSource = requires(S& s) {
  typename S::frame_type;
  requires FrameLike<typename S::frame_type>;
  { s.next() } -> std::same_as<std::optional<typename S::frame_type>>;
};

}  // namespace kpo
