#pragma once
// Commits voxel perception to memory: block changes become connected block objects (tags merge
// when objects join; an object goes when its last block goes), players/mobs/attention/self.
// A build's blocks (claimed in the VoxelBuildLedger) join only blocks of the same build, so every
// build stays its own object with its own name, colour and tags, however it touches others.
#include <cstdint>
#include <memory>
#include <unordered_map>

#include "droidlet/agents/voxel_tasks.hpp"

#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::agents {

/// The voxel agent's one memory writer.
class VoxelMemoryWriter : public perception::OutputWriter {
 public:
  /// `ground_top`: blocks at or below it that are plain ground do not make objects.
  /// `ledger`: which build placed which cell (none: every touching block joins one object).
  explicit VoxelMemoryWriter(int ground_top, std::shared_ptr<VoxelBuildLedger> ledger = nullptr)
      : ground_top_(ground_top), ledger_(std::move(ledger)) {}
  /// Indexes the cells of an existing voxel object (scenario objects).
  void adopt(memory::Memory& m, memory::NodeId object);
  /// Applies one block change and writes the objects it touched.
  void apply_change(memory::Memory& m, const Eigen::Vector3i& cell, const std::string& before,
                    const std::string& after, bool agent_placed);
  /// Applies one block change, keeping the objects it touches until flush() (for batches:
  /// seeding a world's blocks, one step's changes).
  /// `build` is the build that placed it (0: none); it joins only objects of that same build.
  void change(memory::Memory& m, const Eigen::Vector3i& cell, const std::string& before, const std::string& after,
              bool agent_placed, std::uint64_t build = 0);
  /// Writes every object changed since the last flush.
  void flush(memory::Memory& m);
  /// The object owning `cell`, or 0.
  memory::NodeId owner(const Eigen::Vector3i& cell) const;

 protected:
  void on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) override;

 private:
  struct CellHash {
    std::size_t operator()(const Eigen::Vector3i& c) const noexcept {
      return (static_cast<std::size_t>(c.x() + 1024) * 73856093u) ^ (static_cast<std::size_t>(c.y() + 1024) * 19349663u) ^
             (static_cast<std::size_t>(c.z() + 1024) * 83492791u);
    }
  };
  struct Seen {
    memory::NodeId id = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Constant(1e300);
    double yaw = 1e300, pitch = 1e300;
  };
  memory::VoxelObjectNode* pending(memory::Memory& m, memory::NodeId id);
  void drop(memory::Memory& m, memory::NodeId id);
  int ground_top_;
  std::shared_ptr<VoxelBuildLedger> ledger_;
  std::unordered_map<memory::NodeId, std::uint64_t> build_of_;  // objects a build made → that build
  std::unordered_map<memory::NodeId, memory::VoxelObjectNode> pending_;  // changed, not yet written
  std::unordered_map<Eigen::Vector3i, memory::NodeId, CellHash> owner_;
  std::unordered_map<std::string, Seen> players_;
  std::unordered_map<std::int64_t, Seen> mobs_;
  std::unordered_map<std::string, Eigen::Vector3d> attention_;
  Seen self_;
};

}  // namespace droidlet::agents
