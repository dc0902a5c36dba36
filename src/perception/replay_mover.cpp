// ReplayMover: the recording's frames, one per agent step, as what the body observes.
#include "droidlet/perception/replay_mover.hpp"

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/perception/recording.hpp"

namespace droidlet::perception {

void ReplayMover::Config::load(ConfigReader& r) {
  // `recording` has no default, but describe_config reads an empty config for the listing, so
  // its absence is the constructor's error, with the JSON path.
  r.get("recording", recording).get("loop", loop);
}

struct ReplayMover::Impl {
  Config config;
  Replayer replayer;
  std::size_t next = 0;
  bool done = false;
  Impl(Config c, const std::filesystem::path& dir) : config(std::move(c)), replayer(dir) {}
};

namespace {
std::filesystem::path resolve(const std::string& recording, const std::filesystem::path& base) {
  std::filesystem::path p(recording);
  return p.is_relative() && !base.empty() ? base / p : p;
}
}  // namespace

namespace {
const ReplayMover::Config& checked(const ReplayMover::Config& c, const ComponentArgs& args) {
  if (c.recording.empty())
    throw ConfigError(json_path(args.json_path, "recording"),
                      "required: the folder of a recording (perception/recording)");
  return c;
}
}  // namespace

ReplayMover::ReplayMover(const ComponentArgs& args, Config config)
    : impl_(
          std::make_unique<Impl>(checked(config, args), resolve(config.recording, args.base_dir))) {
  if (impl_->replayer.size() == 0)
    throw ConfigError(json_path(args.json_path, "recording"),
                      "'" + config.recording + "' holds no frames");
}

ReplayMover::ReplayMover(Config config) : ReplayMover(ComponentArgs(), std::move(config)) {}
ReplayMover::~ReplayMover() = default;
std::size_t ReplayMover::frames() const noexcept { return impl_->replayer.size(); }
std::size_t ReplayMover::position() const noexcept { return impl_->next; }
bool ReplayMover::finished() const noexcept { return impl_->done; }

lowlevel::CommandState ReplayMover::on_poll(lowlevel::MoveHandle) const {
  // It never accepts a command (no facets), so no handle is its own.
  return {lowlevel::CommandStatus::kFailed, "the replay body takes no commands"};
}

Observation ReplayMover::on_observe(AgentContext& ctx) {
  Impl& I = *impl_;
  const std::size_t n = I.replayer.size();
  const std::size_t i = std::min(I.next, n - 1);
  Observation obs = I.replayer.read(i);
  // The agent's clock and step, not the recording's: modules see one frame per step, in order.
  obs.frame_id = ctx.step();
  obs.time = ctx.now();
  obs.extra["replay_frame"] = i;
  if (I.next + 1 < n) {
    ++I.next;
  } else if (I.config.loop) {
    I.next = 0;
  } else {
    I.next = n - 1;
    I.done = true;
  }
  return obs;
}

void register_replay_mover(ComponentRegistry& registry) {
  ComponentInfo info;
  info.summary =
      "Plays a recorded RGB-D sequence (perception/recording) as the camera; takes no commands";
  info.tags = {"replay"};
  registry.of<lowlevel::LowLevelMover>("mover").add<ReplayMover>("perception/replay_mover",
                                                                 info.summary, info.tags);
}

}  // namespace droidlet::perception
