#pragma once
/// @file Memory: the agent's model of the world, the only channel between perception and the
/// controller. This header is the interface; SqliteMemory implements it.

#include <cstdint>
#include <string>

namespace droidlet {
class AgentContext;
}

namespace droidlet::memory {

/// Id of a memory node; 0 means none.
using NodeId = std::int64_t;

/// The agent's memory. Reads are const; writes happen on the agent thread only.
class Memory {
 public:
  virtual ~Memory() = default;
  Memory() = default;
  Memory(const Memory&) = delete;
  Memory& operator=(const Memory&) = delete;

  /// Housekeeping once per agent step (forgetting policies, bounded archives).
  void housekeeping(AgentContext& ctx) { on_housekeeping(ctx); }

 protected:
  /// Default: nothing to do.
  virtual void on_housekeeping(AgentContext& ctx) {}
};

}  // namespace droidlet::memory
