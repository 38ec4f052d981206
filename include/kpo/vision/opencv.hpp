/// @file
/// Zero-copy adapters between OpenCV's `cv::Mat` and kpo's `image_view`, so a program that
/// already holds its camera images in OpenCV passes them to the pipeline without copying.
///
/// Needs OpenCV (core); not included by `kpo/vision.hpp` or `kpo/kpo.hpp`. Channel order is
/// kept as it is: OpenCV's images are usually BGR, the pipeline's RGB views are R, G, B — use
/// `cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB)` first, or the copying `rgb_image_from_bgr`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <type_traits>

#include "kpo/core/error.hpp"
#include "kpo/vision/frame.hpp"
#include "kpo/vision/image.hpp"

namespace kpo {

namespace detail {
template <class T>
constexpr int cv_depth_of() {
  using V = std::remove_const_t<T>;
  static_assert(std::is_same_v<V, std::uint8_t> || std::is_same_v<V, std::uint16_t>,
                "kpo images have 8-bit or 16-bit unsigned samples");
  return std::is_same_v<V, std::uint8_t> ? CV_8U : CV_16U;
}
template <class = void>
inline const char* cv_depth_name(int depth) {
  switch (depth) {
    case CV_8U:
      return "8U";
    case CV_8S:
      return "8S";
    case CV_16U:
      return "16U";
    case CV_16S:
      return "16S";
    case CV_32S:
      return "32S";
    case CV_32F:
      return "32F";
    case CV_64F:
      return "64F";
    default:
      return "?";
  }
}
}  // namespace detail

/// A view of a `cv::Mat`'s pixels, sharing its buffer (no copy): width = cols, height = rows,
/// channels = channels(), stride = step[0] / elemSize1() elements. Works for ROIs and other
/// non-continuous matrices. `T` is `std::uint8_t` or `std::uint16_t`, `const` for read-only
/// access. The view is valid while the matrix's buffer lives. An empty matrix gives an empty
/// view.
/// @throws invalid_image if the matrix is not 2-D, its depth does not match `T` (e.g. a CV_32F
/// matrix viewed as 8-bit), it has more than 4 channels, or its row step is not a whole number
/// of samples.
template <class T>
[[nodiscard]] image_view<T> as_image_view(const cv::Mat& m) {
  if (m.empty()) return {};
  if (m.dims != 2)
    detail::raise<invalid_image>("cv::Mat: " + std::to_string(m.dims) +
                                 "-dimensional matrix, expected a 2-D image");
  constexpr int want = detail::cv_depth_of<T>();
  if (m.depth() != want)
    detail::raise<invalid_image>(std::string("cv::Mat: depth CV_") +
                                 detail::cv_depth_name(m.depth()) + ", expected CV_" +
                                 detail::cv_depth_name(want));
  if (m.channels() < 1 || m.channels() > 4)
    detail::raise<invalid_image>("cv::Mat: " + std::to_string(m.channels()) +
                                 " channels, expected 1..4");
  const std::size_t e1 = m.elemSize1();
  if (m.step[0] % e1 != 0 || m.step[1] != m.elemSize())
    detail::raise<invalid_image>("cv::Mat: row step of " + std::to_string(m.step[0]) +
                                 " bytes is not a whole number of samples");
  using V = std::remove_const_t<T>;
  return image_view<T>(reinterpret_cast<T*>(const_cast<V*>(m.ptr<V>(0))), m.cols, m.rows,
                       m.channels(), static_cast<std::ptrdiff_t>(m.step[0] / e1));
}

/// A `cv::Mat` header over a view's pixels (no copy; the matrix does not own them): type
/// CV_8UC(channels) or CV_16UC(channels), step = stride · sizeof(T). For a read-only view the
/// matrix must not be written. An empty view gives an empty matrix.
template <class T>
[[nodiscard]] cv::Mat as_mat(const image_view<T>& v) {
  if (v.empty()) return {};
  using V = std::remove_const_t<T>;
  return cv::Mat(v.height(), v.width(), CV_MAKETYPE(detail::cv_depth_of<T>(), v.channels()),
                 static_cast<void*>(const_cast<V*>(v.data())),
                 static_cast<std::size_t>(v.stride()) * sizeof(V));
}

/// A frame over two matrices: an 8-bit 3-channel RGB image (R, G, B order — convert BGR first)
/// and a 16-bit 1-channel height image, sharing their buffers.
/// @throws invalid_image as `as_image_view` and `validate_frame` (size or channel mismatch).
template <class = void>
[[nodiscard]] inline frame_view as_frame_view(const cv::Mat& rgb, const cv::Mat& height) {
  frame_view f{as_image_view<const std::uint8_t>(rgb), as_image_view<const std::uint16_t>(height)};
  validate_frame(f);
  return f;
}

/// A copy of an 8-bit BGR or BGRA matrix (OpenCV's usual order) as an RGB image (alpha
/// dropped).
/// @throws invalid_image unless the matrix is 8-bit with 3 or 4 channels.
template <class = void>
[[nodiscard]] inline image_u8 rgb_image_from_bgr(const cv::Mat& bgr) {
  const view_u8 v = as_image_view<const std::uint8_t>(bgr);
  if (v.channels() != 3 && v.channels() != 4)
    detail::raise<invalid_image>("cv::Mat: " + std::to_string(v.channels()) +
                                 " channels, expected BGR (3) or BGRA (4)");
  image_u8 out(v.width(), v.height(), 3);
  for (int y = 0; y < v.height(); ++y)
    for (int x = 0; x < v.width(); ++x) {
      out(x, y, 0) = v(x, y, 2);
      out(x, y, 1) = v(x, y, 1);
      out(x, y, 2) = v(x, y, 0);
    }
  return out;
}

}  // namespace kpo
