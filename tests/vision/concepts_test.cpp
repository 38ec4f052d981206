// Compile-time tests of the vision concepts (docs/architecture.md#tests): the archetype and the
// shipped model satisfy ImageSource, plain types do not.
#include "kpo/vision/concepts.hpp"

#include <catch2/catch.hpp>
#include <optional>
#include <vector>

namespace {

// The minimal type that models ImageSource: a FrameLike frame type and next().
struct frame_archetype {
  [[nodiscard]] kpo::frame_view view() const { return {}; }
};
struct image_source_archetype {
  using frame_type = frame_archetype;
  std::optional<frame_type> next() { return std::nullopt; }
};

// Almost-models that must be rejected.
struct no_frame_type {
  std::optional<kpo::frame> next() { return std::nullopt; }
};
struct wrong_return {
  using frame_type = kpo::frame;
  kpo::frame next() { return {}; }
};
struct not_framelike_source {
  using frame_type = int;
  std::optional<int> next() { return std::nullopt; }
};
struct const_only_next {
  using frame_type = kpo::frame;
  std::optional<kpo::frame> next() && { return std::nullopt; }
};

// A model over a vector of owned frames, as a user's recorded demonstration would be.
struct recorded_source {
  using frame_type = kpo::frame;
  std::vector<kpo::frame> frames;
  std::size_t at = 0;
  std::optional<kpo::frame> next() {
    if (at == frames.size()) return std::nullopt;
    return frames[at++];
  }
};

}  // namespace

static_assert(kpo::FrameLike<kpo::frame>);
static_assert(kpo::FrameLike<frame_archetype>);
static_assert(!kpo::FrameLike<kpo::frame_view>);
static_assert(!kpo::FrameLike<int>);
static_assert(kpo::ImageSource<image_source_archetype>);
static_assert(kpo::ImageSource<recorded_source>);
static_assert(!kpo::ImageSource<no_frame_type>);
static_assert(!kpo::ImageSource<wrong_return>);
static_assert(!kpo::ImageSource<not_framelike_source>);
static_assert(!kpo::ImageSource<const_only_next>);
static_assert(!kpo::ImageSource<int>);

namespace {
template <kpo::ImageSource S>
int count_frames(S& s) {
  int n = 0;
  while (auto f = s.next()) {
    kpo::validate_frame(std::as_const(*f).view());
    ++n;
  }
  return n;
}
}  // namespace

TEST_CASE("a constrained consumer drains an ImageSource", "[vision][concepts][example]") {
  recorded_source src{{kpo::frame::blank(4, 3), kpo::frame::blank(4, 3)}};
  CHECK(count_frames(src) == 2);
  image_source_archetype arch;
  CHECK(count_frames(arch) == 0);
}
