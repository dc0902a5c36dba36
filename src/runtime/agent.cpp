// The agent loop: perceive → controller → tasks → clock, with every hook isolated so one
// failing component is recorded and the loop goes on.
#include "droidlet/runtime/agent.hpp"

#include <chrono>
#include <algorithm>
#include <deque>
#include <unordered_map>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/perception/perception_module.hpp"
#include "droidlet/task/task_scheduler.hpp"

namespace droidlet::runtime {

struct Agent::Impl {
  AgentConfig config;
  Logger logger;
  std::shared_ptr<Clock> clock = std::make_shared<SimulatedClock>(0.1);
  std::shared_ptr<memory::Memory> memory;
  std::shared_ptr<lowlevel::LowLevelMover> mover;
  std::vector<std::pair<std::string, std::function<void()>>> world_steps;
  std::shared_ptr<Controller> controller;
  std::vector<std::shared_ptr<perception::PerceptionModule>> perception;
  std::shared_ptr<perception::OutputWriter> writer;
  std::unordered_map<std::type_index, std::shared_ptr<void>> services;
  task::TaskScheduler tasks;
  EventBus events;
  std::mt19937_64 rng;
  std::deque<Chat> inbound;
  std::vector<Chat> said;
  std::vector<AgentError> errors;  // bounded: see record_error
  std::uint64_t errors_dropped = 0;
  // A perception module failing step after step is backed off: after kBackoffAfter failures in a
  // row it is skipped for 1, 2, 4 ... (at most kMaxBackoff) steps, so a broken module costs
  // neither the loop's time nor the log's space.
  struct Backoff {
    std::uint32_t failures = 0;
    std::uint64_t skip_until = 0;
  };
  std::unordered_map<const perception::PerceptionModule*, Backoff> backoff;
  PhaseTimes times;
  std::uint64_t step = 0;
  AgentContext ctx;
};

void AgentConfig::load(ConfigReader& r) {
  r.get("name", name).get("seed", seed).get("rethrow_errors", rethrow_errors);
}

}  // namespace droidlet::runtime

// ---------------------------------------------------------------------------------------------
// AgentContext: declared in core, defined here, where the Agent it talks to is complete.

namespace droidlet {

memory::Memory& AgentContext::memory() const {
  if (!memory_) throw LogicError("this agent has no memory");
  return *memory_;
}

lowlevel::LowLevelMover& AgentContext::mover() const {
  if (!mover_) throw LogicError("this agent has no mover");
  return *mover_;
}

void AgentContext::publish(EventKind kind, const std::string& source, nlohmann::json data) const {
  if (events_->size() == 0) return;
  events_->publish(AgentEvent{kind, source, std::move(data), clock_->now(), step_});
}

void AgentContext::say(const std::string& text) const { agent_->say(text); }

void AgentContext::report_error(const std::string& component, const std::string& message) const {
  agent_->record_error(component, message);
}

}  // namespace droidlet

namespace droidlet::runtime {

// ---------------------------------------------------------------------------------------------
// Agent

Agent::Agent(AgentConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->config = std::move(config);
  impl_->logger = Logger("agent." + impl_->config.name);
  impl_->rng.seed(impl_->config.seed);
  auto& c = impl_->ctx;
  c.agent_ = this;
  c.tasks_ = &impl_->tasks;
  c.clock_ = impl_->clock.get();
  c.events_ = &impl_->events;
  c.logger_ = &impl_->logger;
  c.rng_ = &impl_->rng;
  c.services_ = &impl_->services;
}

Agent::~Agent() {
  // The body's last call; never let it escape a destructor.
  if (impl_ && impl_->mover) {
    try {
      impl_->mover->shutdown();
    } catch (const std::exception& e) {
      impl_->logger.error("mover shutdown failed: {}", e.what());
    }
  }
}

void Agent::set_clock(std::shared_ptr<Clock> clock) {
  if (!clock) throw LogicError("Agent::set_clock: null clock");
  impl_->clock = std::move(clock);
  impl_->ctx.clock_ = impl_->clock.get();
}

void Agent::set_memory(std::shared_ptr<memory::Memory> memory) {
  impl_->memory = std::move(memory);
  impl_->ctx.memory_ = impl_->memory.get();
}

void Agent::set_mover(std::shared_ptr<lowlevel::LowLevelMover> mover) {
  auto& I = *impl_;
  const bool rethrow = I.config.rethrow_errors;
  if (I.mover && I.mover != mover) {
    auto old = I.mover;
    try {
      old->deactivate(context());
    } catch (const std::exception& e) {
      if (rethrow) throw;
      record_error("mover", std::string("deactivate: ") + e.what());
    }
  }
  const bool fresh = mover && mover != I.mover;
  I.mover = std::move(mover);
  I.ctx.mover_ = I.mover.get();
  if (fresh) {
    try {
      I.mover->activate(context());
    } catch (const std::exception& e) {
      if (rethrow) throw;
      record_error("mover", std::string("activate: ") + e.what());
    }
  }
}

void Agent::add_world_step(std::string name, std::function<void()> step) {
  if (!step) throw LogicError("Agent::add_world_step: empty function");
  impl_->world_steps.emplace_back(std::move(name), std::move(step));
}

void Agent::set_controller(std::shared_ptr<Controller> controller) {
  impl_->controller = std::move(controller);
  impl_->ctx.controller_ = impl_->controller.get();
}

void Agent::add_perception(std::shared_ptr<perception::PerceptionModule> module) {
  if (!module) throw LogicError("Agent::add_perception: null module");
  impl_->perception.push_back(std::move(module));
}

void Agent::set_perception_writer(std::shared_ptr<perception::OutputWriter> writer) {
  impl_->writer = std::move(writer);
}

void Agent::add_observer(std::shared_ptr<AgentObserver> observer) {
  impl_->events.add(std::move(observer));
}

void Agent::provide_raw(std::type_index type, std::shared_ptr<void> service) {
  impl_->services[type] = std::move(service);
}

memory::Memory* Agent::memory() const noexcept { return impl_->memory.get(); }
lowlevel::LowLevelMover* Agent::mover() const noexcept { return impl_->mover.get(); }
Controller* Agent::controller() const noexcept { return impl_->controller.get(); }
task::TaskScheduler& Agent::tasks() { return impl_->tasks; }
const task::TaskScheduler& Agent::tasks() const { return impl_->tasks; }
std::vector<std::shared_ptr<perception::PerceptionModule>> Agent::perception() const {
  return impl_->perception;
}
const Clock& Agent::clock() const { return *impl_->clock; }
const EventBus& Agent::events() const { return impl_->events; }
const AgentConfig& Agent::config() const { return impl_->config; }
std::uint64_t Agent::step_count() const noexcept { return impl_->step; }
double Agent::now() const { return impl_->clock->now(); }
const std::vector<AgentError>& Agent::errors() const { return impl_->errors; }
std::uint64_t Agent::errors_dropped() const { return impl_->errors_dropped; }
const PhaseTimes& Agent::phase_times() const { return impl_->times; }
const std::vector<Chat>& Agent::said() const { return impl_->said; }

AgentContext& Agent::context() {
  impl_->ctx.step_ = impl_->step;
  return impl_->ctx;
}

void Agent::push_chat(Chat chat) {
  chat.time = now();
  chat.step = impl_->step;
  impl_->inbound.push_back(std::move(chat));
}

void Agent::record_error(const std::string& component, const std::string& message) {
  auto& I = *impl_;
  std::string kept = message.size() > kMaxErrorMessage ? message.substr(0, kMaxErrorMessage) + " [...]" : message;
  // The same failure again (the latest one of this component): counted, not stored again.
  for (auto it = I.errors.rbegin(); it != I.errors.rend(); ++it) {
    if (it->component != component) continue;
    if (it->message == kept) {
      ++it->count;
      it->last_step = I.step;
      // Logged and published at 1, 2, 4, 8 ... repeats only: a module failing every step must
      // not flood the log or the dashboard.
      if ((it->count & (it->count - 1)) == 0) {
        I.logger.error("{} failed again ({} times since step {}): {}", component, it->count, it->step, message);
        I.ctx.publish(EventKind::kComponentError, component,
                      {{"component", component}, {"message", kept}, {"count", it->count}});
      }
      return;
    }
    break;
  }
  if (I.errors.size() >= kMaxErrors) {
    I.errors.erase(I.errors.begin());
    ++I.errors_dropped;
  }
  I.errors.push_back({I.step, component, kept, 1, I.step});
  I.logger.error("{} failed: {}", component, message);
  I.ctx.publish(EventKind::kComponentError, component, {{"component", component}, {"message", kept}});
}

void Agent::say(const std::string& text) {
  auto& I = *impl_;
  I.said.push_back(Chat{kAgentSpeaker, text, now(), I.step, std::nullopt});
  if (I.mover) {
    try {
      I.mover->say(text);
    } catch (const std::exception& e) {
      record_error("mover", e.what());
    }
  }
  I.ctx.publish(EventKind::kChatOut, "agent", {{"speaker", kAgentSpeaker}, {"text", text}});
}

namespace {
// Runs one hook; a throw is recorded against `component` (or rethrown in debug mode).
template <class F>
bool guarded(Agent& agent, bool rethrow, const std::string& component, F&& fn) {
  try {
    fn();
    return true;
  } catch (const std::exception& e) {
    if (rethrow) throw;
    agent.record_error(component, e.what());
    return false;
  }
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void Agent::step() {
  auto& I = *impl_;
  const bool rethrow = I.config.rethrow_errors;
  AgentContext& ctx = context();
  auto t0 = std::chrono::steady_clock::now();

  // the world this process simulates moves on (its bodies' queued commands take effect)
  for (auto& [name, fn] : I.world_steps) guarded(*this, rethrow, name, fn);

  // perceive
  Observation obs;
  obs.frame_id = I.step;
  obs.time = now();
  if (I.mover) guarded(*this, rethrow, "mover", [&] { obs = I.mover->observe(ctx); });
  if (!I.perception.empty()) {
    perception::PerceptionContext pctx{obs, I.memory.get(), now(), I.step};
    for (auto& module : I.perception) {
      auto& back = I.backoff[module.get()];
      if (I.step < back.skip_until || !module->due(I.step)) continue;
      auto out = module->perceive(pctx);
      if (!out.ok()) {
        if (rethrow) throw ComponentError(module->name(), out.error().message);
        record_error(module->name(), out.error().message);
        constexpr std::uint32_t kBackoffAfter = 3, kMaxShift = 8;  // at most 256 steps
        if (++back.failures >= kBackoffAfter)
          back.skip_until = I.step + 1 + (std::uint64_t{1} << std::min(back.failures - kBackoffAfter, kMaxShift));
        continue;
      }
      back.failures = 0;
      if (I.writer && !out->empty())
        guarded(*this, rethrow, "perception_writer", [&] { I.writer->commit(ctx, *out); });
    }
  }
  if (I.memory) guarded(*this, rethrow, "memory", [&] { I.memory->housekeeping(ctx); });
  auto t1 = std::chrono::steady_clock::now();
  I.times.perceive += std::chrono::duration<double>(t1 - t0).count();

  // controller: every queued chat, in order
  std::vector<Chat> incoming(std::make_move_iterator(I.inbound.begin()),
                             std::make_move_iterator(I.inbound.end()));
  I.inbound.clear();
  for (const auto& c : incoming)
    ctx.publish(EventKind::kChatIn, "agent", {{"speaker", c.speaker}, {"text", c.text}});
  if (I.controller)
    guarded(*this, rethrow, "controller", [&] { I.controller->step(ctx, std::move(incoming)); });
  auto t2 = std::chrono::steady_clock::now();
  I.times.controller += std::chrono::duration<double>(t2 - t1).count();

  // tasks
  guarded(*this, rethrow, "task_scheduler", [&] { I.tasks.step(ctx); });
  I.times.tasks += seconds_since(t2);
  ++I.times.steps;

  // clock
  I.clock->on_step();
  ++I.step;
}

void Agent::run(std::uint64_t steps) {
  for (std::uint64_t i = 0; i < steps; ++i) step();
}

bool Agent::run_until(const std::function<bool(const Agent&)>& done, std::uint64_t max_steps) {
  for (std::uint64_t i = 0; i < max_steps; ++i) {
    if (done(*this)) return true;
    step();
  }
  return done(*this);
}

bool Agent::idle() const {
  return impl_->inbound.empty() && impl_->tasks.idle() &&
         (!impl_->controller || impl_->controller->idle());
}

// ---------------------------------------------------------------------------------------------
// from_json

namespace {
struct PartSpec {
  std::string type;
  std::string name;
  nlohmann::json config = nlohmann::json::object();
};

PartSpec read_part(const nlohmann::json& j, const std::string& path) {
  PartSpec p;
  ConfigReader r(j, path);
  r.require("type", p.type).get("name", p.name);
  if (const auto* c = r.raw("config")) p.config = *c;
  r.finish();
  if (p.name.empty()) p.name = p.type;
  return p;
}

template <class Base>
std::unique_ptr<Base> build_part(const ComponentRegistry& registry, const std::string& kind,
                                 const nlohmann::json& j, const std::string& path,
                                 const nlohmann::json& substitutions, std::uint64_t seed,
                                 const std::string& base_dir, Agent& agent) {
  PartSpec p = read_part(j, path);
  std::string type = substitute_type(substitutions, p.type);
  ComponentArgs args;
  args.type = type;
  args.name = p.name;
  args.logger = Logger(p.name);
  args.seed = seed;
  args.base_dir = base_dir;
  args.json_path = json_path(path, "config");
  args.registry = &registry;
  args.substitutions = substitutions;
  args.add_world_step = [&agent](const std::string& name, std::function<void()> step) {
    agent.add_world_step(name, std::move(step));
  };
  if (!registry.has<Base>())
    throw ConfigError(json_path(path, "type"), "unknown " + kind + " type '" + type +
                                                   "'; no " + kind + " types are registered");
  try {
    return registry.of<Base>().create(type, args, p.config, json_path(path, "type"));
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(path, "could not build " + kind + " '" + type + "': " + e.what());
  }
}
}  // namespace

std::unique_ptr<Agent> Agent::from_json(const ComponentRegistry& registry,
                                        const nlohmann::json& config,
                                        const std::string& base_dir) {
  ConfigReader top(config, "");
  AgentConfig ac;
  if (const auto* a = top.raw("agent")) ac = load_config<AgentConfig>(*a, "agent");
  nlohmann::json subs = nlohmann::json::object();
  if (const auto* s = top.raw("substitutions")) {
    if (!s->is_object()) throw ConfigError("substitutions", "expected object, got " + json_type_name(*s));
    for (const auto& [k, v] : s->items())
      if (!v.is_string()) throw ConfigError(json_path("substitutions", k), "expected string, got " + json_type_name(v));
    subs = *s;
  }
  auto agent = std::make_unique<Agent>(ac);
  std::uint64_t seed = ac.seed;

  if (const auto* c = top.raw("clock")) {
    std::string type = "simulated";
    double dt = 0.1;
    ConfigReader r(*c, "clock");
    r.get("type", type).get("dt", dt);
    r.finish();
    if (type == "simulated") {
      if (!(dt > 0)) throw ConfigError("clock.dt", "must be positive");
      agent->set_clock(std::make_shared<SimulatedClock>(dt));
    } else if (type == "steady") {
      agent->set_clock(std::make_shared<SteadyClock>());
    } else {
      throw ConfigError("clock.type", "unknown clock '" + type + "'; known: simulated, steady");
    }
  }
  if (const auto* m = top.raw("memory"))
    agent->set_memory(build_part<memory::Memory>(registry, "memory", *m, "memory", subs, seed++, base_dir, *agent));
  if (const auto* m = top.raw("mover"))
    agent->set_mover(build_part<lowlevel::LowLevelMover>(registry, "mover", *m, "mover", subs, seed++, base_dir, *agent));
  if (const auto* p = top.raw("perception")) {
    if (!p->is_array()) throw ConfigError("perception", "expected array, got " + json_type_name(*p));
    for (std::size_t i = 0; i < p->size(); ++i)
      agent->add_perception(build_part<perception::PerceptionModule>(
          registry, "perception module", (*p)[i], json_path("perception", i), subs, seed++, base_dir, *agent));
  }
  if (const auto* w = top.raw("perception_writer"))
    agent->set_perception_writer(build_part<perception::OutputWriter>(
        registry, "perception writer", *w, "perception_writer", subs, seed++, base_dir, *agent));
  if (const auto* c = top.raw("controller"))
    agent->set_controller(build_part<Controller>(registry, "controller", *c, "controller", subs, seed++, base_dir, *agent));
  top.finish();
  return agent;
}

void register_components(ComponentRegistry& registry) {
  // Name the registries of the core interfaces so error messages read well.
  registry.of<memory::Memory>("memory");
  registry.of<lowlevel::LowLevelMover>("mover");
  registry.of<perception::PerceptionModule>("perception module");
  registry.of<perception::OutputWriter>("perception writer");
  registry.of<Controller>("controller");
}

}  // namespace droidlet::runtime
