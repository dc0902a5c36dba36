// ScriptedPerception, CapturingLogSink and the testing kit's registrations.
#include <algorithm>

#include "droidlet/core/config.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"
#include "droidlet/testing/fake_mover.hpp"
#include "droidlet/testing/scripted_perception.hpp"

namespace droidlet::testing {

CapturingLogSink::CapturingLogSink(LogLevel level) {
  previous_ = set_log_sink([this](const LogRecord& r) {
    std::lock_guard lock(mutex_);
    records_.push_back(r);
  });
  set_log_level("", level);
}

CapturingLogSink::~CapturingLogSink() {
  set_log_sink(std::move(previous_));
  set_log_level("", LogLevel::kWarn);
}

std::vector<LogRecord> CapturingLogSink::records() const {
  std::lock_guard lock(mutex_);
  return records_;
}

bool CapturingLogSink::contains(const std::string& text) const {
  std::lock_guard lock(mutex_);
  return std::any_of(records_.begin(), records_.end(),
                     [&](const LogRecord& r) { return r.message.find(text) != std::string::npos; });
}

void CapturingLogSink::clear() {
  std::lock_guard lock(mutex_);
  records_.clear();
}

void ScriptedPerception::Config::load(ConfigReader& r) {
  r.get("every", every).get("script", script);
  if (!script.is_array()) throw ConfigError(json_path(r.path(), "script"), "expected array");
}

ScriptedPerception::ScriptedPerception(std::string name,
                                       std::map<std::uint64_t, perception::PerceptionOutput> script)
    : PerceptionModule(std::move(name)), script_(std::move(script)) {}

namespace {
Eigen::Vector3d read_point(const nlohmann::json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw ConfigError(path, "expected 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
}  // namespace

ScriptedPerception::ScriptedPerception(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name, PerceptionModule::Config{config.every}) {
  for (std::size_t i = 0; i < config.script.size(); ++i) {
    const std::string p = json_path(json_path(args.json_path, "script"), i);
    ConfigReader r(config.script[i], p);
    std::uint64_t step = 0;
    nlohmann::json objects = nlohmann::json::array(), entities = nlohmann::json::array();
    r.require("step", step).get("objects", objects).get("entities", entities);
    r.finish();
    perception::PerceptionOutput out;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const std::string op = json_path(json_path(p, "objects"), k);
      ConfigReader o(objects[k], op);
      perception::ObjectPercept obj;
      nlohmann::json pos = nlohmann::json::array({0, 0, 0});
      o.require("label", obj.label).get("position", pos).get("colour", obj.colour).get("tags", obj.tags);
      o.finish();
      obj.position = read_point(pos, json_path(op, "position"));
      out.objects.push_back(std::move(obj));
    }
    for (std::size_t k = 0; k < entities.size(); ++k) {
      const std::string ep = json_path(json_path(p, "entities"), k);
      ConfigReader o(entities[k], ep);
      EntityState e;
      nlohmann::json pos = nlohmann::json::array({0, 0, 0});
      o.require("kind", e.kind).require("name", e.name).get("position", pos);
      o.finish();
      e.position = read_point(pos, json_path(ep, "position"));
      out.entities.push_back(std::move(e));
    }
    script_[step] = std::move(out);
  }
}

perception::PerceptionOutput ScriptedPerception::on_perceive(const perception::PerceptionContext& ctx) {
  ran_at_.push_back(ctx.step);
  auto it = script_.find(ctx.step);
  if (it == script_.end()) return {};
  return it->second;
}

void register_components(ComponentRegistry& registry) {
  registry.of<lowlevel::LowLevelMover>("mover")
      .add<FakeMover>("testing/fake_mover", "A body for tests: records commands, completes them on the clock",
                      {"fake"});
  registry.of<perception::PerceptionModule>("perception module")
      .add<ScriptedPerception>("testing/scripted_perception", "Returns canned outputs at given steps",
                               {"fake"});
}

}  // namespace droidlet::testing
