// PerceptionModule driver: turns a throwing hook into a failed Result naming the module.
#include "droidlet/perception/perception_module.hpp"

#include "droidlet/core/config.hpp"

namespace droidlet::perception {

void PerceptionModule::Config::load(ConfigReader& r) {
  r.get("every", every);
  if (every < 1) throw ConfigError(json_path(r.path(), "every"), "must be at least 1");
}

PerceptionModule::PerceptionModule(std::string name) : PerceptionModule(std::move(name), Config{}) {}
PerceptionModule::PerceptionModule(std::string name, Config config)
    : name_(std::move(name)), config_(config) {}

PerceptionModule::~PerceptionModule() = default;

Result<PerceptionOutput> PerceptionModule::perceive(const PerceptionContext& ctx) {
  ++runs_;
  try {
    PerceptionOutput out = on_perceive(ctx);
    if (out.source.empty()) out.source = name_;
    if (out.frame_id == 0) out.frame_id = ctx.observation.frame_id;
    return out;
  } catch (const std::exception& e) {
    return fail(ErrorCode::kFailed, e.what());
  }
}

namespace {
// The module make_perception() returns.
class FunctionModule : public PerceptionModule {
 public:
  FunctionModule(std::string name, std::function<PerceptionOutput(const PerceptionContext&)> fn, int every)
      : PerceptionModule(std::move(name), Config{every}), fn_(std::move(fn)) {}

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override { return fn_(ctx); }

 private:
  std::function<PerceptionOutput(const PerceptionContext&)> fn_;
};
}  // namespace

std::unique_ptr<PerceptionModule> make_perception(std::string name,
                                                  std::function<PerceptionOutput(const PerceptionContext&)> fn,
                                                  int every) {
  if (!fn) throw LogicError("make_perception(" + name + "): empty function");
  if (every < 1) throw LogicError("make_perception(" + name + "): every must be >= 1");
  return std::make_unique<FunctionModule>(std::move(name), std::move(fn), every);
}

}  // namespace droidlet::perception
