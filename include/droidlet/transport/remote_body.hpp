#pragma once
/// @file A simulated robot body in another process (`droidlet robot-server --body sim`), driven
/// over DDS: the agent's high-level body commands (move, turn, look, point, grasp, drop, stop)
/// go out as droidlet_msgs Step requests on `droidlet/body/request` and each is answered on
/// `droidlet/body/reply` with the commands' states and the body's pose. One "step" request per
/// agent step advances the server's world by one step and brings back that step's observation
/// and the world state a scenario report needs, so a run is deterministic (lock-step) and the
/// agent never reads the server's world in-process.

#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "droidlet/core/observation.hpp"
#include "droidlet/lowlevel/body_link.hpp"
#include "droidlet/lowlevel/explorer.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet::transport {

/// The ROS topic the agent sends body requests on (droidlet_msgs Step, JSON in `command`).
inline constexpr const char* kBodyRequestTopic = "/droidlet/body/request";
/// The ROS topic the body answers on (droidlet_msgs StepDone, JSON in `status`).
inline constexpr const char* kBodyReplyTopic = "/droidlet/body/reply";

/// An Observation as JSON for the wire; doubles keep every bit (NaN and infinities as strings).
nlohmann::json observation_to_json(const Observation& observation);
/// The Observation of observation_to_json(); throws ParseError naming the JSON path on bad input.
Observation observation_from_json(const nlohmann::json& j);
/// A double for the wire: a number, or "nan" / "inf" / "-inf", which JSON numbers cannot hold.
nlohmann::json wire_double(double v);
/// The double of wire_double(); throws ParseError naming `path` for anything else.
double wire_double(const nlohmann::json& j, const std::string& path);

/// The agent's side of a body served by `droidlet robot-server --lockstep --body sim`.
class RemoteRobotBody : public lowlevel::LowLevelMover,
                        public lowlevel::BaseFacet,
                        public lowlevel::CameraFacet,
                        public lowlevel::ArmFacet,
                        public lowlevel::BodyLink,
                        public lowlevel::Explorer {
 public:
  /// Options.
  struct Config {
    ParticipantConfig participant;  ///< where the server is
    double timeout = 10;            ///< seconds one request may take before the body counts as lost
    double connect_timeout = 30;  ///< seconds to wait for the server at start (it may load a mesh)
  };

  /// Joins the DDS domain; connect() then finds the server.
  explicit RemoteRobotBody(Config config);
  ~RemoteRobotBody() override;

  /// Waits for the server and asks for its body's state; returns the server's hello (the world's
  /// human names under "humans", its perception mode under "perception"). Throws Error saying
  /// what did not answer.
  nlohmann::json connect();
  /// One world step at agent time `now` (call it once per agent step, before perception): the
  /// server advances its running commands and its world, and answers with the step's observation.
  void step(double now);
  /// Applies a scenario event to the server's world (`{"speaker", "move_to", "look_at"}`).
  void world_event(const nlohmann::json& event);
  /// Asks the server for its world's report object (RobotWorld::report_json there); asked for
  /// when wanted, not carried on every step, to keep the step answers small.
  nlohmann::json world_report();
  /// True once a request went unanswered: every later call throws at once, saying so.
  bool lost() const noexcept { return lost_; }
  /// lowlevel::BodyLink: !lost().
  bool link_up() const override { return !lost_; }
  /// lowlevel::BodyLink: the request that went unanswered.
  std::string link_down_reason() const override { return lost_reason_; }
  /// Requests sent so far (steps included).
  std::uint64_t requests() const noexcept { return seq_; }

  lowlevel::BaseFacet* base() override { return this; }
  lowlevel::CameraFacet* camera() override { return this; }
  lowlevel::ArmFacet* arm() override { return this; }

  // lowlevel::BaseFacet (each call is one request answered before it returns)
  /// Planned move on the server's map.
  lowlevel::MoveHandle move_absolute(const Pose2& target) override;
  /// Planned move with speed and timeout.
  lowlevel::MoveHandle move_absolute(const Pose2& target,
                                     const lowlevel::CommandOptions& options) override;
  /// Move to a free spot next to `target`.
  lowlevel::MoveHandle move_near(const Pose2& target, double within = -1) override;
  /// Straight-line relative move.
  lowlevel::MoveHandle move_relative(double forward, double left, double dyaw) override;
  /// Turn in place.
  lowlevel::MoveHandle turn(double dyaw) override;
  /// The base pose of the last answer.
  Pose2 base_state() const override { return base_; }

  /// lowlevel::Explorer: the server's body explores its map.
  lowlevel::MoveHandle explore() override;

  // lowlevel::CameraFacet
  /// Points the camera at a world point.
  lowlevel::MoveHandle look_at(const Eigen::Vector3d& target) override;
  /// Sets pan and tilt.
  lowlevel::MoveHandle set_pan_tilt(double pan, double tilt) override;
  /// Pan of the last answer.
  double pan() const override { return pan_; }
  /// Tilt of the last answer.
  double tilt() const override { return tilt_; }
  /// The frame of the last step's observation, if it had one.
  std::optional<RgbdFrame> get_rgb_depth() override;

  // lowlevel::ArmFacet
  /// Points the arm.
  lowlevel::MoveHandle point_at(const Eigen::Vector3d& target) override;
  /// Grasps at a point.
  lowlevel::MoveHandle grasp(const Eigen::Vector3d& target) override;
  /// Puts the held object down.
  lowlevel::MoveHandle drop() override;
  /// What the gripper held at the last answer.
  std::string holding() const override { return holding_; }

 protected:
  lowlevel::CommandState on_poll(lowlevel::MoveHandle handle) const override;
  void on_stop() override;
  Observation on_observe(AgentContext& ctx) override;

 private:
  nlohmann::json call(nlohmann::json request, double timeout);
  lowlevel::MoveHandle command(nlohmann::json request);
  void absorb(nlohmann::json& reply);

  struct Wire;
  Config config_;
  std::unique_ptr<Wire> wire_;
  std::uint64_t seq_ = 0;
  bool lost_ = false;
  std::string lost_reason_;
  std::map<std::uint64_t, lowlevel::CommandState> states_;
  Pose2 base_;
  double pan_ = 0, tilt_ = 0;
  std::string holding_;
  Observation observation_;
  nlohmann::json last_observation_ =
      nlohmann::json::object();  // parts a step answer leaves out are unchanged
};

}  // namespace droidlet::transport
