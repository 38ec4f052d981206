/// @file
/// Frames: one RGB image and one 16-bit height image of the same size, as the vision pipeline
/// takes them (docs/vision-data.md#frames, docs/vision.md; thesis §5.2.1).
#pragma once

#include <string>

#include "kpo/core/error.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

/// A non-owning frame: an RGB view (3 interleaved 8-bit channels, R first) and a height view
/// (1 channel, 16-bit; value · `camera::height_scale()` = height above the table in metres,
/// 0 = table or no data), both `width` × `height` pixels with pixel (x, y) of one being pixel
/// (x, y) of the other. Users build one over their own buffers; `validate_frame` checks it.
///
/// Cheap to copy; never owns the buffers (they must outlive the view).
struct frame_view {
  view_u8 rgb;      ///< colour image, 3 channels (R, G, B)
  view_u16 height;  ///< height image, 1 channel, in units of the camera's height_scale
};

/// Checks that `f` is a usable frame: both images non-empty, `rgb` has 3 channels, `height` has
/// 1, and they have the same width and height.
/// @throws invalid_image naming the mismatch (e.g. "frame: RGB image is 640x480 but the height
/// image is 320x240"). Complexity: O(1).
template <class = void>
inline void validate_frame(const frame_view& f) {
  const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
  if (f.rgb.empty())
    detail::raise<invalid_image>("frame: the RGB image is empty (" +
                                 size(f.rgb.width(), f.rgb.height()) + ")");
  if (f.height.empty())
    detail::raise<invalid_image>("frame: the height image is empty (" +
                                 size(f.height.width(), f.height.height()) + ")");
  if (f.rgb.channels() != 3)
    detail::raise<invalid_image>("frame: the RGB image has " + std::to_string(f.rgb.channels()) +
                                 " channel(s), expected 3");
  if (f.height.channels() != 1)
    detail::raise<invalid_image>("frame: the height image has " +
                                 std::to_string(f.height.channels()) + " channels, expected 1");
  if (f.rgb.width() != f.height.width() || f.rgb.height() != f.height.height())
    detail::raise<invalid_image>("frame: the RGB image is " + size(f.rgb.width(), f.rgb.height()) +
                                 " but the height image is " +
                                 size(f.height.width(), f.height.height()));
}

/// An owning frame: an RGB image (3 channels) and a height image (1 channel, 16-bit) of the
/// same size; a regular value type. `view()` hands the pipeline a `frame_view`.
struct frame {
  image_u8 rgb;      ///< colour image, 3 channels (R, G, B)
  image_u16 height;  ///< height image, 1 channel, in units of the camera's height_scale

  /// A black frame with zero height: `width` × `height` pixels.
  /// @throws invalid_image for a negative size.
  [[nodiscard]] static frame blank(int width, int height) {
    return frame{image_u8(width, height, 3), image_u16(width, height, 1)};
  }

  /// A read-only view of both images (not validated; see `validate_frame`).
  [[nodiscard]] frame_view view() const noexcept { return {rgb.view(), height.view()}; }

  friend bool operator==(const frame&, const frame&) = default;
};

}  // namespace kpo
