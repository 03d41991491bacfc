// The (3,3) pebble game (docs/analysis.md §5): the hand-checkable cases and the RigidLibrary data.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <string>
#include <unistd.h>

#include "engine/files/contact_list_io.h"
#include "engine/files/packing_io.h"
#include "engine/analysis/pebble_game.h"
#include "test_data.h"

namespace thicket {
namespace {

constexpr int L = 2, S = 1;  // bonds of a locked and of a sliding contact

RigidityResult play(int n, std::vector<RigidContact> c) { return playPebbleGame(n, c); }

TEST(PebbleGame, LockedPairIsNotRigid) {
  const RigidityResult r = play(2, {{0, 1, L}});
  EXPECT_TRUE(r.clusterSizes.empty());
  EXPECT_EQ(r.freePebbles, 4);
  EXPECT_EQ(r.redundantBonds, 0);
}

TEST(PebbleGame, LockedTriangleIsRigid) {
  const RigidityResult r = play(3, {{0, 1, L}, {1, 2, L}, {2, 0, L}});
  ASSERT_EQ(r.clusterSizes, std::vector<int>{3});
  EXPECT_EQ(r.freePebbles, 3);
  EXPECT_EQ(r.redundantBonds, 0);
  EXPECT_EQ(r.bonds, 6);
}

TEST(PebbleGame, SlidingOrMixedTrianglesAreNot) {
  EXPECT_TRUE(play(3, {{0, 1, S}, {1, 2, S}, {2, 0, S}}).clusterSizes.empty());
  const RigidityResult r = play(3, {{0, 1, L}, {1, 2, L}, {2, 0, S}});
  EXPECT_TRUE(r.clusterSizes.empty());
  EXPECT_EQ(r.freePebbles, 4);
}

TEST(PebbleGame, FrictionlessContactsCarryNoBonds) {
  const RigidityResult r = play(3, {{0, 1, 0}, {1, 2, 0}, {2, 0, 0}});
  EXPECT_EQ(r.contacts, 3);
  EXPECT_EQ(r.bonds, 0);
  EXPECT_EQ(r.freePebbles, 9);
}

TEST(PebbleGame, SquareBecomesRigidWithADiagonal) {
  const std::vector<RigidContact> square = {{0, 1, L}, {1, 2, L}, {2, 3, L}, {3, 0, L}};
  EXPECT_TRUE(play(4, square).clusterSizes.empty());
  std::vector<RigidContact> braced = square;
  braced.push_back({0, 2, L});
  const RigidityResult r = play(4, braced);
  ASSERT_EQ(r.clusterSizes, std::vector<int>{4});
  EXPECT_EQ(r.redundantBonds, 1);
  EXPECT_EQ(r.freePebbles, 3);
}

TEST(PebbleGame, TrianglesSharingADiskAreOneCluster) {
  const RigidityResult r = play(5, {{0, 1, L}, {1, 2, L}, {2, 0, L}, {2, 3, L}, {3, 4, L}, {4, 2, L}});
  ASSERT_EQ(r.clusterSizes, std::vector<int>{5});
  EXPECT_EQ(r.redundantBonds, 0);
}

TEST(PebbleGame, TrianglesJoinedByOneOrTwoBonds) {
  const std::vector<RigidContact> two = {{0, 1, L}, {1, 2, L}, {2, 0, L}, {3, 4, L}, {4, 5, L}, {5, 3, L}};
  std::vector<RigidContact> one = two;
  one.push_back({2, 3, L});
  const RigidityResult a = play(6, one);
  EXPECT_EQ(a.clusterSizes, (std::vector<int>{3, 3}));
  EXPECT_EQ(a.redundantBonds, 0);
  EXPECT_NE(a.clusterOf[0], a.clusterOf[5]);
  std::vector<RigidContact> both = one;
  both.push_back({1, 4, L});
  const RigidityResult b = play(6, both);
  EXPECT_EQ(b.clusterSizes, std::vector<int>{6});
  EXPECT_EQ(b.redundantBonds, 1);
}

TEST(PebbleGame, BondOrderDoesNotChangeTheCounts) {
  std::vector<RigidContact> c = {{0, 1, L}, {1, 2, L}, {2, 0, L}, {2, 3, L}, {3, 4, L}, {4, 2, L}, {1, 4, L}, {0, 3, S}};
  const RigidityResult a = play(5, c);
  std::reverse(c.begin(), c.end());
  const RigidityResult b = play(5, c);
  EXPECT_EQ(a.clusterSizes, b.clusterSizes);
  EXPECT_EQ(a.redundantBonds, b.redundantBonds);
  EXPECT_EQ(a.freePebbles, b.freePebbles);
}

TEST(PebbleGame, RefusesBadIndices) {
  EXPECT_THROW(play(3, {{0, 3, L}}), std::invalid_argument);
  EXPECT_THROW(play(3, {{1, 1, L}}), std::invalid_argument);
}

std::string rigidityData(const std::string& name) { return fixture::dataDir() + "/rigidlibrary/" + name; }

long lines(const std::string& path) {
  std::ifstream f(path);
  long n = 0;
  for (std::string s; std::getline(f, s);) n += !s.empty();
  return n;
}

TEST(PebbleGame, RigidLibraryLattices) {
  struct Case {
    const char *file, *maxCluster;
    int sMax, free;
  };
  for (const Case c : {Case{"DataLattice_Adjacency_list_10by10_y.txt", "DataLattice_MaxCluster__10by10_y.dat", 96, 10},
                       Case{"DataLattice_Adjacency_list_20by10_x.txt", "DataLattice_MaxCluster_20by10_x.dat", 161, 28}}) {
    const ContactList list = readContactList(rigidityData(c.file), "rigidlibrary-lattice");
    const RigidityResult r = playPebbleGame(list.particles, list.contacts);
    ASSERT_EQ(r.clusterSizes.size(), 1u) << c.file;
    EXPECT_EQ(r.sMax(), c.sMax) << c.file;
    EXPECT_EQ(r.sMax(), lines(rigidityData(c.maxCluster))) << "the published largest cluster of " << c.file;
    EXPECT_EQ(r.freePebbles, c.free) << c.file;
  }
}

TEST(PebbleGame, RigidLibrarySimulationSnapshot) {
  const ContactList list = readContactList(rigidityData("DataSim_Contact5000.dat"), "rigidlibrary-sim");
  const RigidityResult r = playPebbleGame(list.particles, list.contacts);
  EXPECT_EQ(r.particles, 1024);
  EXPECT_EQ(r.contacts, 1928);
  EXPECT_EQ(r.bonds, 3315);
  EXPECT_EQ(r.redundantBonds, 330);
  EXPECT_EQ(r.freePebbles, 87);
  EXPECT_EQ(r.clusterSizes, std::vector<int>{996});
}

TEST(ContactListIo, NamesTheBadLine) {
  const std::string path = testing::TempDir() + "/bad_contacts_" + std::to_string(getpid()) + ".txt";
  std::ofstream(path) << "1,2,0.0,1.0,0\n0,2,0.0,1.0,1\n";
  try {
    readContactList(path, "rigidlibrary-lattice");
    FAIL() << "index 0 in a 1-based file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace thicket
