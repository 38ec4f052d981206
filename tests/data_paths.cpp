#include "data_paths.hpp"

namespace kpo_test {
std::string test_data_dir() { return KPO_TEST_DATA_DIR; }
std::string shared_data_dir() { return KPO_SHARED_DATA_DIR; }
}  // namespace kpo_test
