// The asynchronous wrapper: one worker thread, one frame in flight, newest result wins.
#include "droidlet/perception/async_module.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <time.h>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/tracking.hpp"

namespace droidlet::perception {

void AsyncModule::Config::load(ConfigReader& r) {
  r.get("every", every).require("inner", inner).get("nice", nice).get("lockstep", lockstep);
  if (nice < 0 || nice > 19) throw ConfigError(json_path(r.path(), "nice"), "must be in [0, 19]");
}

namespace {
// CPU time of the calling thread: what a computation cost, whatever else ran on the cores.
double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
}  // namespace

struct AsyncModule::Impl {
  std::unique_ptr<PerceptionModule> inner;
  mutable std::mutex mu;
  std::condition_variable cv;
  std::optional<Observation> pending;
  double time = 0;
  std::uint64_t step = 0;
  std::chrono::steady_clock::time_point submitted;  // of the frame pending or computing
  bool running = false, stop = false, lockstep = false, settle = false;
  std::optional<AsyncResult> done;
  std::chrono::steady_clock::time_point done_submitted;
  std::uint64_t completed = 0;
  AsyncStats stats;
  std::thread worker;

  int nice = 5;
  void loop() {
    // A lower priority than the agent thread: when cores are short, the network waits, not the loop.
    if (nice > 0) (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::syscall(SYS_gettid)), nice);
    std::unique_lock lock(mu);
    for (;;) {
      cv.wait(lock, [&] { return stop || pending.has_value(); });
      if (stop) return;
      Observation obs = std::move(*pending);
      pending.reset();
      running = true;
      double t = time;
      std::uint64_t s = step;
      const auto since = submitted;
      lock.unlock();
      auto t0 = std::chrono::steady_clock::now();
      const double c0 = thread_cpu_seconds();
      PerceptionContext ctx{obs, nullptr, t, s};
      Result<PerceptionOutput> out = inner->perceive(ctx);
      const double cpu = thread_cpu_seconds() - c0;
      double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      lock.lock();
      done = AsyncResult{obs.frame_id, std::move(out), secs, cpu, 0};
      done_submitted = since;
      ++completed;
      ++stats.completed;
      stats.wall_seconds += secs;
      stats.cpu_seconds += cpu;
      running = false;
      cv.notify_all();
    }
  }
  void start() { worker = std::thread([this] { loop(); }); }
};

AsyncModule::AsyncModule(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "async" : args.name, PerceptionModule::Config{config.every}),
      impl_(std::make_unique<Impl>()) {
  impl_->inner = make_inner_module(config.inner, args, json_path(args.json_path, "inner"));
  impl_->nice = config.nice;
  impl_->lockstep = config.lockstep;
  impl_->start();
}

AsyncModule::AsyncModule(std::string name, std::unique_ptr<PerceptionModule> inner, int every, int nice)
    : PerceptionModule(std::move(name), PerceptionModule::Config{every}), impl_(std::make_unique<Impl>()) {
  if (!inner) throw LogicError("async module: inner module is null");
  if (every < 1) throw LogicError("async module: every must be at least 1");
  if (nice < 0 || nice > 19) throw LogicError("async module: nice must be in [0, 19]");
  impl_->inner = std::move(inner);
  impl_->nice = nice;
  impl_->start();
}

AsyncModule::~AsyncModule() {
  {
    std::lock_guard lock(impl_->mu);
    impl_->stop = true;
  }
  impl_->cv.notify_all();
  if (impl_->worker.joinable()) impl_->worker.join();
}

bool AsyncModule::submit(const Observation& observation, double time, std::uint64_t step) {
  std::lock_guard lock(impl_->mu);
  if (impl_->running || impl_->pending) return false;
  impl_->pending = observation;  // images share their pixels: cheap
  impl_->submitted = std::chrono::steady_clock::now();
  impl_->time = time;
  impl_->step = step;
  impl_->cv.notify_all();
  return true;
}

std::optional<AsyncResult> AsyncModule::poll() {
  std::lock_guard lock(impl_->mu);
  auto r = std::move(impl_->done);
  impl_->done.reset();
  if (r) {
    r->latency_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->done_submitted).count();
    auto& s = impl_->stats;
    ++s.delivered;
    s.latency_seconds += r->latency_seconds;
    s.max_latency_seconds = std::max(s.max_latency_seconds, r->latency_seconds);
  }
  return r;
}

void AsyncModule::set_lockstep(bool on) {
  std::lock_guard lock(impl_->mu);
  impl_->lockstep = on;
}

bool AsyncModule::lockstep() const {
  std::lock_guard lock(impl_->mu);
  return impl_->lockstep;
}

void AsyncModule::settle_next() {
  std::lock_guard lock(impl_->mu);
  impl_->settle = true;
}

void AsyncModule::wait_idle() {
  std::unique_lock lock(impl_->mu);
  impl_->cv.wait(lock, [&] { return !impl_->running && !impl_->pending; });
}

bool AsyncModule::busy() const {
  std::lock_guard lock(impl_->mu);
  return impl_->running || impl_->pending.has_value();
}

std::uint64_t AsyncModule::completed() const {
  std::lock_guard lock(impl_->mu);
  return impl_->completed;
}

AsyncStats AsyncModule::stats() const {
  std::lock_guard lock(impl_->mu);
  return impl_->stats;
}

PerceptionOutput AsyncModule::on_perceive(const PerceptionContext& ctx) {
  bool settle = false;
  {
    std::lock_guard lock(impl_->mu);
    std::swap(settle, impl_->settle);
  }
  if (lockstep() || settle) wait_idle();  // lockstep: the previous step's frame; its result is this step's
  if (settle) {
    (void)poll();  // superseded by this step's own frame
    submit(ctx.observation, ctx.time, ctx.step);
    wait_idle();
  }
  PerceptionOutput out;
  if (auto r = poll()) {
    if (!r->output) throw Error(impl_->inner->name() + " (frame " + std::to_string(r->frame_id) + "): " + r->output.error().message);
    out = std::move(r->output.value());
    out.frame_id = r->frame_id;
  }
  if (!settle) submit(ctx.observation, ctx.time, ctx.step);
  return out;
}

}  // namespace droidlet::perception
