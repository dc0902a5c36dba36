// Tutorial 9: memory on its own (docs/memory.md): typed nodes in and out of SqliteMemory, and a
// FILTERS query ("the cube to alice's left") run by the one query engine.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/memory/nodes.hpp>
#include <droidlet/memory/query.hpp>
#include <droidlet/memory/sqlite_memory.hpp>

using droidlet::memory::DetectedObjectNode;  // the short name the page uses

int main() {
  droidlet::memory::SqliteMemory mem;
  droidlet::memory::DetectedObjectNode cup;
  cup.label = "cup";
  cup.colour = "red";
  cup.position = {1, 0, 2};
  auto id = mem.add(cup);             // typed insert
  mem.set_position(id, {1.5, 0, 2});  // perception's hot path (set_positions: many at once)
  auto back = mem.get<DetectedObjectNode>(id);  // nullopt if absent or of another kind
  if (!back) return 1;
  std::printf("the %s %s is back at x = %.1f\n", back->colour.c_str(), back->label.c_str(),
              back->position.x());

  // Alice faces +z, so her left is +x: one cube there, one on her right.
  droidlet::memory::PlayerNode alice;
  alice.name = "alice";
  mem.add(alice);
  DetectedObjectNode left_cube, right_cube;
  left_cube.label = right_cube.label = "cube";
  left_cube.position = {3, 0, 0};
  right_cube.position = {-3, 0, 0};
  const auto left_id = mem.add(left_cube);
  mem.add(right_cube);

  auto q = droidlet::memory::parse_filters(nlohmann::json::parse(R"({
    "triples": [{"pred_text": "has_name", "obj_text": "cube"}],
    "selector": {"location": {"reference_object": {"special_reference": "SPEAKER"},
                              "relative_direction": "LEFT"}}})"));
  droidlet::memory::QueryContext ctx;
  ctx.speaker = "alice";
  auto result = mem.execute(q, ctx);  // result.ids, result.kinds, result.count, result.values
  std::printf("cubes to alice's left: %zu, the one at x = 3: %s\n", result.count,
              result.ids.size() == 1 && result.ids[0] == left_id ? "yes" : "no");
  return result.ids.size() == 1 && result.ids[0] == left_id ? 0 : 1;
}
