/// @file
/// Images: a non-owning strided view (`image_view`) that the whole pipeline takes, so users pass
/// their own buffers, and an owning `image` that hands out views.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "kpo/core/assert.hpp"
#include "kpo/core/error.hpp"

namespace kpo {

/// The most pixels (width × height) an owning `image` may hold: 2^26 = 67 108 864, e.g.
/// 8192 × 8192 — a 3-channel 8-bit image of that size is 192 MiB. Input that asks for more (a
/// PNG header, an image shape read from a file) is refused by name before anything is
/// allocated; see docs/limits.md.
inline constexpr std::int64_t max_image_pixels = std::int64_t{1} << 26;

/// The longest side an image may have, in pixels: 2^20.
inline constexpr int max_image_side = 1 << 20;

namespace detail {
/// Throws invalid_image (naming `what`) if a width × height image would break the limits
/// `max_image_side` and `max_image_pixels`; checked before allocating.
template <class = void>
inline void check_image_shape(std::int64_t width, std::int64_t height, const std::string& what) {
  if (width > max_image_side || height > max_image_side || width * height > max_image_pixels)
    raise<invalid_image>(what + ": " + std::to_string(width) + "x" + std::to_string(height) +
                         " pixels (" + std::to_string(width * height) +
                         ") is more than the limit of " + std::to_string(max_image_side) +
                         " pixels a side and " + std::to_string(max_image_pixels) +
                         " pixels in total");
}
}  // namespace detail

/// A non-owning view of a 2-D image of `T` (8-bit `std::uint8_t`, 16-bit `std::uint16_t`, or
/// `const` versions of them for read-only access): `width` × `height` pixels of `channels`
/// interleaved samples, rows `stride` *elements* apart (stride ≥ width·channels; an OpenCV
/// `cv::Mat` has stride = step / elemSize1). Pixel (x, y): column x, row y, y down.
///
/// Cheap to copy; never owns or frees the buffer.
template <class T>
class image_view {
  static_assert(std::is_arithmetic_v<std::remove_const_t<T>>, "image samples are numbers");

 public:
  using value_type = std::remove_const_t<T>;

  /// An empty view.
  image_view() = default;

  /// Views `data` as `width` × `height` pixels of `channels` samples, rows `stride` elements
  /// apart (0 means tightly packed: width·channels).
  /// @throws invalid_image if a size is negative, channels is not 1..4, stride is too small,
  /// or data is null for a non-empty image.
  image_view(T* data, int width, int height, int channels = 1, std::ptrdiff_t stride = 0)
      : data_(data), width_(width), height_(height), channels_(channels),
        stride_(stride == 0 ? std::ptrdiff_t{width} * channels : stride) {
    if (width < 0 || height < 0)
      detail::raise<invalid_image>("image: negative size " + std::to_string(width) + "x" +
                                   std::to_string(height));
    if (channels < 1 || channels > 4)
      detail::raise<invalid_image>("image: " + std::to_string(channels) +
                                   " channels (expected 1..4)");
    if (stride_ < std::ptrdiff_t{width} * channels)
      detail::raise<invalid_image>("image: stride " + std::to_string(stride_) +
                                   " elements is less than width*channels = " +
                                   std::to_string(width * channels));
    if (data == nullptr && width > 0 && height > 0)
      detail::raise<invalid_image>("image: null data for a " + std::to_string(width) + "x" +
                                   std::to_string(height) + " image");
  }

  /// A read-only view of a writable one.
  template <class U>
    requires(std::is_const_v<T> && std::is_same_v<const U, T>)
  image_view(const image_view<U>& o)  // NOLINT(google-explicit-constructor)
      : data_(o.data()), width_(o.width()), height_(o.height()), channels_(o.channels()),
        stride_(o.stride()) {}

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] int channels() const noexcept { return channels_; }
  /// Distance between rows, in elements.
  [[nodiscard]] std::ptrdiff_t stride() const noexcept { return stride_; }
  [[nodiscard]] T* data() const noexcept { return data_; }
  [[nodiscard]] bool empty() const noexcept { return width_ == 0 || height_ == 0; }
  /// True if (x, y) is a pixel of the image.
  template <class = void>
  [[nodiscard]] bool contains(int x, int y) const noexcept {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }

  /// Sample `c` of pixel (x, y). Precondition: `contains(x, y)`, 0 ≤ c < channels.
  template <class = void>
  [[nodiscard]] T& operator()(int x, int y, int c = 0) const noexcept {
    KPO_ASSERT(contains(x, y) && c >= 0 && c < channels_, "pixel out of range");
    return data_[std::ptrdiff_t{y} * stride_ + std::ptrdiff_t{x} * channels_ + c];
  }
  /// Pointer to the first sample of row y. Precondition: 0 ≤ y < height.
  template <class = void>
  [[nodiscard]] T* row(int y) const noexcept {
    KPO_ASSERT(y >= 0 && y < height_, "row out of range");
    return data_ + std::ptrdiff_t{y} * stride_;
  }

 private:
  T* data_ = nullptr;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::ptrdiff_t stride_ = 0;
};

/// An owning, tightly packed image of `T` samples; a regular value type.
template <class T>
class image {
  static_assert(std::is_arithmetic_v<T> && !std::is_const_v<T>, "image samples are numbers");

 public:
  using value_type = T;

  image() = default;
  /// A `width` × `height` image of `channels` samples, every sample `fill`.
  /// @throws invalid_image for a negative size, channels not in 1..4, or more pixels than
  /// `max_image_pixels` (or a side longer than `max_image_side`).
  image(int width, int height, int channels = 1, T fill = T{})
      : width_(width), height_(height), channels_(channels) {
    if (width < 0 || height < 0 || channels < 1 || channels > 4)
      detail::raise<invalid_image>("image: bad shape " + std::to_string(width) + "x" +
                                   std::to_string(height) + "x" + std::to_string(channels));
    detail::check_image_shape(width, height, "image");
    data_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                     static_cast<std::size_t>(channels),
                 fill);
  }
  /// A deep copy of a view.
  template <class U>
    requires std::is_same_v<std::remove_const_t<U>, T>
  explicit image(const image_view<U>& v) : image(v.width(), v.height(), v.channels()) {
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_ * channels_; ++x)
        data_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_ * channels_) +
              static_cast<std::size_t>(x)] = v.row(y)[x];
  }

  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] int channels() const noexcept { return channels_; }
  [[nodiscard]] bool empty() const noexcept { return width_ == 0 || height_ == 0; }
  template <class = void>
  [[nodiscard]] bool contains(int x, int y) const noexcept {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }
  [[nodiscard]] T* data() noexcept { return data_.data(); }
  [[nodiscard]] const T* data() const noexcept { return data_.data(); }

  [[nodiscard]] T& operator()(int x, int y, int c = 0) noexcept { return view()(x, y, c); }
  template <class = void>
  [[nodiscard]] const T& operator()(int x, int y, int c = 0) const noexcept {
    return view()(x, y, c);
  }

  /// A writable view of the whole image.
  template <class = void>
  [[nodiscard]] image_view<T> view() noexcept {
    return {data_.data(), width_, height_, channels_};
  }
  /// A read-only view of the whole image.
  template <class = void>
  [[nodiscard]] image_view<const T> view() const noexcept {
    return {data_.data(), width_, height_, channels_};
  }
  /// Implicit read-only view, so an `image` can be passed wherever a view is taken.
  operator image_view<const T>() const noexcept { return view(); }  // NOLINT

  friend bool operator==(const image&, const image&) = default;

 private:
  std::vector<T> data_;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
};

using image_u8 = image<std::uint8_t>;    ///< 8-bit image (mask, grey, RGB).
using image_u16 = image<std::uint16_t>;  ///< 16-bit image (height).
using view_u8 = image_view<const std::uint8_t>;    ///< read-only 8-bit view.
using view_u16 = image_view<const std::uint16_t>;  ///< read-only 16-bit view.

}  // namespace kpo
