#include <catch2/catch.hpp>

#include "agents/voxel_writer.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

using namespace droidlet;
using V = Eigen::Vector3i;

// Each build is its own object (issue 22): touching builds used to fuse into one object with
// every name, colour and tag of both ("what colour is the cube" → "red, gray").
namespace {
struct Rig {
  memory::SqliteMemory memory;
  std::shared_ptr<agents::VoxelBuildLedger> ledger = std::make_shared<agents::VoxelBuildLedger>();
  agents::VoxelMemoryWriter writer{62, ledger};
  // Places a block as build `build` would: claim, then the change the body reports.
  void place(const V& c, const std::string& block, std::uint64_t build) {
    if (build) ledger->claim(c, build);
    writer.change(memory, c, "air", block, build != 0, build ? ledger->take(c) : 0);
    writer.flush(memory);
  }
  std::vector<std::string> colours(memory::NodeId id) const {
    std::vector<std::string> out;
    for (const auto& t :
         memory.get_triples({memory::TripleTerm::of(id), std::string("has_colour"), std::nullopt}))
      out.push_back(t.object.text);
    return out;
  }
};
}  // namespace

TEST_CASE("touching builds stay separate objects with their own colours",
          "[agents][voxel_writer]") {
  Rig r;
  for (int y = 63; y <= 64; ++y) r.place(V(0, y, 0), "red wool", 7);
  for (int y = 63; y <= 64; ++y) r.place(V(1, y, 0), "blue wool", 8);  // touches the first build
  const memory::NodeId red = r.writer.owner(V(0, 63, 0)), blue = r.writer.owner(V(1, 63, 0));
  REQUIRE(red != 0);
  REQUIRE(blue != 0);
  CHECK(red != blue);
  CHECK(r.writer.owner(V(0, 64, 0)) == red);  // one build's blocks are one object
  CHECK(r.colours(red) == std::vector<std::string>{"red"});
  CHECK(r.colours(blue) == std::vector<std::string>{"blue"});
  CHECK(r.memory.nodes_of_kind(memory::NodeKind::kVoxelObject).size() == 2);
}

TEST_CASE("a later build does not inherit an earlier object's tags", "[agents][voxel_writer]") {
  Rig r;
  r.place(V(0, 63, 0), "stone", 0);  // a player's house
  const memory::NodeId house = r.writer.owner(V(0, 63, 0));
  r.memory.tag(house, "house");
  r.place(V(0, 64, 0), "red wool", 3);  // a tower built on top of it
  const memory::NodeId tower = r.writer.owner(V(0, 64, 0));
  CHECK(tower != house);
  CHECK_FALSE(r.memory.has_tag(tower, "house"));
  CHECK(r.memory.has_tag(house, "house"));
}

TEST_CASE("blocks nobody built still join what they touch, builds excepted",
          "[agents][voxel_writer]") {
  Rig r;
  r.place(V(0, 63, 0), "gold", 0);
  r.place(V(2, 63, 0), "gold", 0);
  CHECK(r.writer.owner(V(0, 63, 0)) != r.writer.owner(V(2, 63, 0)));
  r.place(V(1, 63, 0), "gold", 0);  // a player bridges the two: one object, as before
  CHECK(r.writer.owner(V(0, 63, 0)) == r.writer.owner(V(2, 63, 0)));
  r.place(V(3, 63, 0), "iron", 5);
  r.place(V(4, 63, 0), "iron", 0);  // a player's block beside a build joins neither build
  CHECK(r.writer.owner(V(3, 63, 0)) != r.writer.owner(V(2, 63, 0)));
  CHECK(r.writer.owner(V(4, 63, 0)) != r.writer.owner(V(3, 63, 0)));
}

TEST_CASE("a build's parts that do not touch are its connected components",
          "[agents][voxel_writer]") {
  Rig r;
  r.place(V(0, 63, 0), "gold", 9);
  r.place(V(5, 63, 0), "gold", 9);
  CHECK(r.writer.owner(V(0, 63, 0)) != r.writer.owner(V(5, 63, 0)));
  r.place(V(-1, 63, 0), "gold", 9);
  CHECK(r.writer.owner(V(-1, 63, 0)) == r.writer.owner(V(0, 63, 0)));
  CHECK(r.ledger->pending() == 0);  // every claim was taken
}
