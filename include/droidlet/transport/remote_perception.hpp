#pragma once
/// @file A perception module that runs in another process (`droidlet perception-worker --module
/// TYPE`, a GPU box later): the agent's camera frames go out as sensor_msgs/Image (colour, depth,
/// segmentation when the body has one) plus a std_msgs/String with the frame's id, time,
/// intrinsics and camera pose; the worker answers with the module's output as a std_msgs/String
/// JSON. On the agent side it behaves like a local asynchronous module: one frame in flight,
/// results handed back by frame id, frames that arrive while the worker is busy are dropped and
/// counted.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/perception/perception_output.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet {
class ComponentRegistry;
}

namespace droidlet::transport {

/// The ROS topic of part `part` ("color", "depth", "segmentation", "meta", "result") of the
/// remote module `id` ("droidlet/perception/<id>/<part>"); `id` must be a ROS name segment.
std::string perception_topic(const std::string& id, const std::string& part);

/// A module's output as JSON for the wire: objects, entities, self and extra (human poses,
/// faces, attention and voxel changes are not carried yet). Doubles keep every bit.
nlohmann::json perception_output_to_json(const perception::PerceptionOutput& output);
/// The output of perception_output_to_json(); throws ParseError naming the JSON path.
perception::PerceptionOutput perception_output_from_json(const nlohmann::json& j);

/// The agent's side of a perception module in a `droidlet perception-worker` process.
class RemotePerceptionModule : public perception::PerceptionModule {
 public:
  /// Options.
  struct Config {
    ParticipantConfig participant;  ///< where the worker is
    std::string module = "remote";  ///< the worker's id (its --id), naming the topics
    int every = 1;                  ///< submit at most every N agent steps
    double result_timeout = 5;      ///< seconds after which a frame's result counts as lost
    /// Reads the keys above (strict).
    void load(ConfigReader& r);
  };

  /// Counters since creation.
  struct Stats {
    std::uint64_t submitted = 0;  ///< frames sent to the worker
    std::uint64_t completed = 0;  ///< results received and handed to the agent
    std::uint64_t dropped = 0;    ///< frames not sent because one was in flight
    std::uint64_t lost = 0;       ///< frames whose result did not come within result_timeout
    std::uint64_t failed = 0;     ///< results that were the worker's error message
    double last_latency = 0;      ///< seconds from sending a frame to its result, last one
  };

  /// A module called `name`; joins the DDS domain at once.
  RemotePerceptionModule(std::string name, Config config);
  /// A module named by `args` (the registry's constructor).
  RemotePerceptionModule(const ComponentArgs& args, Config config);
  ~RemotePerceptionModule() override;

  /// The counters.
  const Stats& stats() const noexcept { return stats_; }
  /// The last error the worker reported ("" for none).
  const std::string& last_error() const noexcept { return last_error_; }
  /// True while a frame is in flight.
  bool busy() const noexcept { return in_flight_ != 0; }

 protected:
  /// Hands back the newest finished result (its frame_id is the frame it came from) and sends
  /// the current frame when none is in flight.
  perception::PerceptionOutput on_perceive(const perception::PerceptionContext& ctx) override;

 private:
  struct Wire;
  Config config_;
  std::unique_ptr<Wire> wire_;
  Stats stats_;
  std::string last_error_;
  std::uint64_t in_flight_ = 0;  // frame id, 0 = none
  double sent_at_ = 0;           // steady seconds
};

/// Registers "transport/remote_perception" (config: RemotePerceptionModule::Config's keys,
/// `participant` an object of ParticipantConfig's).
void register_remote_perception(ComponentRegistry& registry);

}  // namespace droidlet::transport
