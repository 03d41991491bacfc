// Where the tests find their data files: tests/data, in the repository (each folder says where its files
// came from).
#pragma once
#include <string>

namespace thicket::fixture {

inline std::string dataDir() { return THICKET_TEST_DATA_DIR; }

}  // namespace thicket::fixture
