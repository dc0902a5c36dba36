#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/perception/gestures.hpp"
#include "droidlet/perception/memory_writer.hpp"
#include "droidlet/perception/perception.hpp"
#include "droidlet/runtime/agent.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
ObjectPercept dog_at(double x, double z) {
  ObjectPercept p;
  p.label = "dog";
  p.position = {x, 0, z};
  p.tags = {"dog"};
  return p;
}
}  // namespace

TEST_CASE(
    "memory writer: 100 noisy views of 5 objects become 5 nodes, a carried one moves, never "
    "multiplies") {
  Agent agent;
  auto mem = std::make_shared<memory::SqliteMemory>();
  agent.set_memory(mem);
  MemoryWriter::Config c;
  c.dedup = true;
  MemoryWriter w(c);
  for (int view = 0; view < 100; ++view) {
    PerceptionOutput out;
    for (int k = 0; k < 5; ++k) {
      const double jitter = 0.1 * std::sin(view * 1.7 + k);  // partial views move the centroid
      out.objects.push_back(dog_at(2.0 * k + jitter, 3.0 - jitter));
    }
    w.commit(agent.context(), out);
  }
  CHECK(mem->nodes_of_kind(memory::NodeKind::kDetectedObject).size() == 5);
  CHECK(w.objects_created() == 5);
  PerceptionOutput held;
  held.objects.push_back(dog_at(0.5, 0.5));
  held.objects.back().tags = {"_held"};
  w.commit(agent.context(), held);
  CHECK(mem->nodes_of_kind(memory::NodeKind::kDetectedObject).size() == 5);
}

TEST_CASE("memory writer: keyed by source id without dedup, people and the agent's pose") {
  Agent agent;
  auto mem = std::make_shared<memory::SqliteMemory>();
  agent.set_memory(mem);
  MemoryWriter w(MemoryWriter::Config{});
  PerceptionOutput out;
  auto a = dog_at(1, 1);
  a.source_id = 7;
  auto b = dog_at(1.05, 1);  // as near as can be, but another source id: another dog
  b.source_id = 8;
  out.objects = {a, b};
  EntityState bob;
  bob.kind = "human";
  bob.name = "bob";
  bob.position = {2, 0, 2};
  bob.look_target = Eigen::Vector3d(1, 0.5, 1);
  out.entities.push_back(bob);
  out.self = SelfState{};
  out.self->position = {0.5, 0, 0.25};
  w.commit(agent.context(), out);
  w.commit(agent.context(), out);
  CHECK(mem->nodes_of_kind(memory::NodeKind::kDetectedObject).size() == 2);
  CHECK(mem->player_by_name("bob") != 0);
  CHECK(mem->get_node(mem->self_id())->position->x() == Approx(0.5));
}

TEST_CASE("memory writer: registered with strict config") {
  auto reg = ComponentRegistry::with_builtins();
  perception::register_components(reg);
  CHECK_THROWS_WITH(
      Agent::from_json(
          reg,
          nlohmann::json::parse(
              R"({"perception_writer": {"type": "perception/memory_writer", "config": {"max_distance": -1}}})")),
      Catch::Contains("perception_writer.config.max_distance"));
  CHECK_THROWS_WITH(
      Agent::from_json(
          reg,
          nlohmann::json::parse(
              R"({"perception_writer": {"type": "perception/memory_writer", "config": {"dedupe": true}}})")),
      Catch::Contains("perception_writer.config.dedupe"));
}

TEST_CASE(
    "memory writer: a face's embedding carries the name people gave it to its next sighting "
    "elsewhere") {
  Agent agent;
  auto mem = std::make_shared<memory::SqliteMemory>();
  agent.set_memory(mem);
  MemoryWriter::Config c;
  c.dedup = true;
  MemoryWriter w(c);
  auto person = [](double x, std::vector<float> face) {
    ObjectPercept p;
    p.label = "person";
    p.position = {x, 0, 2};
    p.tags = {"person"};
    p.feature = std::move(face);
    return p;
  };
  const std::vector<float> mary = {1, 0.1f, 0}, bob = {0, 1, 0.2f};
  PerceptionOutput first;
  first.objects = {person(0, mary)};
  w.commit(agent.context(), first);
  const auto ids = mem->nodes_of_kind(memory::NodeKind::kDetectedObject);
  REQUIRE(ids.size() == 1);
  mem->tag(ids[0], "mary");  // "the person is mary"
  PerceptionOutput later;    // 5 m away: another node, but the same face
  later.objects = {person(5, {0.98f, 0.12f, 0.01f}), person(-5, bob)};
  w.commit(agent.context(), later);
  int marys = 0, persons = 0;
  for (auto id : mem->nodes_of_kind(memory::NodeKind::kDetectedObject)) {
    const auto tags = mem->tags_of(id);
    marys += std::count(tags.begin(), tags.end(), "mary");
    persons += std::count(tags.begin(), tags.end(), "person");
  }
  CHECK(persons == 3);
  CHECK(marys == 2);  // the first node and the one with her face; not bob
}

namespace {
// A person seen at (0, 0, 2), box (100, 50)-(200, 400), with arms hanging or the right hand up.
PerceptionOutput person_with_pose(bool hand_up, bool pointing_ray = false) {
  PerceptionOutput out;
  ObjectPercept p;
  p.label = "person";
  p.position = {0, 0, 2};
  p.box = Box2{100, 50, 200, 400};
  p.tags = {"person", "human"};
  out.objects.push_back(p);
  HumanPosePercept pose;
  auto set = [&](int i, float x, float y) { pose.keypoints.row(i) << x, y, 0.9f; };
  set(kLeftShoulder, 170, 110), set(kRightShoulder, 130, 110);
  set(kLeftHip, 165, 230), set(kRightHip, 135, 230);
  set(kLeftElbow, 175, 170), set(kLeftWrist, 178, 225);
  if (hand_up)
    set(kRightElbow, 120, 80), set(kRightWrist, 118, 40);
  else
    set(kRightElbow, 125, 170), set(kRightWrist, 122, 225);
  pose.box = Box2{102, 52, 198, 398};
  pose.position = p.position;
  out.poses.push_back(pose);
  if (pointing_ray) {
    out.poses[0].keypoints.row(kLeftElbow) << 215, 112, 0.9f;
    out.poses[0].keypoints.row(kLeftWrist) << 260, 114, 0.9f;
    out.extra["pointing"]["0"] = {{"from", {0.4, 1.3, 2.0}}, {"direction", {1.0, 0.0, 0.0}}};
  }
  return out;
}
}  // namespace

TEST_CASE(
    "memory writer: a person's keypoints become their pose node, a raised hand tags them waving "
    "until it drops") {
  Agent agent;
  auto mem = std::make_shared<memory::SqliteMemory>();
  agent.set_memory(mem);
  MemoryWriter::Config c;
  c.dedup = true;
  MemoryWriter w(c);
  w.commit(agent.context(), person_with_pose(true));
  const auto people = mem->nodes_with_tag("person");
  REQUIRE(people.size() == 1);
  const auto poses = mem->nodes_of_kind(memory::NodeKind::kHumanPose);
  REQUIRE(poses.size() == 1);
  CHECK(mem->has_tag(people[0], "waving"));
  CHECK(mem->has_tag(poses[0], "waving"));
  CHECK(mem->nodes_with_tag("waving").size() ==
        2);  // "is anyone waving": the person (and their pose)
  const auto pose = memory::HumanPoseNode::from_node(*mem->get_node(poses[0]));
  CHECK(pose.keypoints(kRightWrist, 1) == Approx(40));
  CHECK(pose.track_id == static_cast<std::int64_t>(people[0]));
  // The same person, hand down: one pose node still, updated, and no longer waving.
  w.commit(agent.context(), person_with_pose(false));
  CHECK(mem->nodes_of_kind(memory::NodeKind::kHumanPose).size() == 1);
  CHECK_FALSE(mem->has_tag(people[0], "waving"));
  CHECK(memory::HumanPoseNode::from_node(*mem->get_node(poses[0])).keypoints(kRightWrist, 1) ==
        Approx(225));
  // An arm held out with a lifted ray: pointing, and the person attends where it points.
  w.commit(agent.context(), person_with_pose(false, true));
  CHECK(mem->has_tag(people[0], "pointing"));
  const auto att = mem->attention_of(people[0]);
  REQUIRE(att);
  const auto a = memory::AttentionNode::from_node(*mem->get_node(att));
  CHECK(a.how == "point");
  CHECK(a.target.x() == Approx(2.4));
  // A pose whose box matches no person of its output is not written.
  auto orphan = person_with_pose(true);
  orphan.objects.clear();
  w.commit(agent.context(), orphan);
  CHECK(mem->nodes_of_kind(memory::NodeKind::kHumanPose).size() == 1);
}
