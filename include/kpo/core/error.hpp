/// @file
/// The library's exception types and the cold helper that throws them.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace kpo {

/// Base of every "bad input" error kpo throws: malformed data at an API boundary (a P-data
/// column, a move parameter, an image, a joint vector). The message names what is wrong
/// and where (column, pixel, joint). Catch this to catch all of kpo's input errors.
class invalid_input : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A P-data (signed Gauss code of an open rope) that breaks the P-data rules
/// (docs/topology.md#p-data): not an involution, a fixed point, two uppers at one crossing, rows of
/// different lengths, a non-number …
class invalid_pdata : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

/// K-data (the geometric state of a rope, docs/geometry.md) that breaks its invariants: a
/// point of the wrong kind, a passage whose partner is not its partner's, a chain that does not
/// start or end at its points, a direction that is not a unit vector, a non-finite coordinate.
/// Names the point or segment.
class invalid_kdata : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

/// A movement primitive whose parameters do not fit the state it is applied to (segment out
/// of range, no R3 triangle there, R3 sign rule broken), or a move text that does not parse.
class invalid_move : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

/// An image, mask or camera model the vision pipeline cannot use, or a frame whose rope it
/// cannot read (no rope, two ropes, a junction that is not a crossing); names the pixel.
class invalid_image : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

/// A joint vector, pose or kinematic model that is malformed (NaN, wrong joint count,
/// out-of-limit joint); names the joint.
class invalid_kinematics : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

/// A plan step, robot-level parameter, robot command or workcell that cannot be turned into a
/// motion as given (step out of range, a step that is not a Cross move, a degenerate path, a
/// malformed command); names the step, command or point.
class invalid_command : public invalid_input {
 public:
  using invalid_input::invalid_input;
};

namespace detail {
/// Throws `E(msg)`. Kept out of line and cold so that validation fast paths stay small.
template <class E>
[[noreturn, gnu::cold, gnu::noinline]] void raise(std::string msg) {
  throw E(std::move(msg));
}
}  // namespace detail

}  // namespace kpo
