// Where the tests find their data files, and ../shared (absent in a bare clone: those tests skip).
#pragma once
#include <filesystem>
#include <string>

namespace thicket::fixture {

inline std::string dataDir() { return THICKET_TEST_DATA_DIR; }
inline std::string sharedDir() { return THICKET_SHARED_DIR; }
inline bool haveShared() { return std::filesystem::exists(sharedDir() + "/design/physics.md"); }

}  // namespace thicket::fixture
