// Where the tests find their data. The two folders are compiled into one small translation unit
// (data_paths.cpp) instead of every test's command line: absolute paths on a command line differ
// from clone to clone and would make every test TU miss the compiler cache.
#pragma once

#include <string>

namespace kpo_test {
/// tests/data of the source tree (committed data, always present).
std::string test_data_dir();
/// The optional shared data folder (KnotInfo's full table, real photographs); may be absent.
std::string shared_data_dir();
}  // namespace kpo_test
