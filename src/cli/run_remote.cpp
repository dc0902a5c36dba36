// The child robot-server of `droidlet run --body remote` and the link to it: the child is this
// very program, started with the scenario's file, and stopped (SIGTERM, then SIGKILL) when the
// run ends; it also ends when this process dies (PR_SET_PDEATHSIG).
#include "cli/run_remote.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "droidlet/agents/robot_agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/transport/remote_body.hpp"

namespace droidlet::cli {

namespace {

class ChildServer {
 public:
  ChildServer(const std::string& file, int domain, bool habitat) {
    std::vector<std::string> args = {"droidlet", "robot-server", "--world",
                                     file,       "--lockstep",   "--body",
                                     "sim",      "--domain",     std::to_string(domain)};
    if (habitat) args.push_back("--habitat");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw Error("run --body remote: cannot start robot-server (fork failed)");
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(1);  // the parent is already gone
      ::execv("/proc/self/exe", argv.data());
      std::perror("droidlet run --body remote: exec robot-server");
      ::_exit(127);
    }
  }
  ~ChildServer() {
    if (pid_ <= 0 || exited_) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {  // 2 s, then it is killed
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  ChildServer(const ChildServer&) = delete;
  ChildServer& operator=(const ChildServer&) = delete;
  // True while the child runs; once it ended, `status` says how.
  bool running(std::string& status) {
    if (exited_) {
      status = status_;
      return false;
    }
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) != pid_) return true;
    exited_ = true;
    status = status_ = WIFEXITED(st) ? "exited with status " + std::to_string(WEXITSTATUS(st))
                                     : "was killed by signal " + std::to_string(WTERMSIG(st));
    return false;
  }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  std::string status_;  // how it ended
};

class ChildLink : public agents::RemoteRobotLink {
 public:
  ChildLink(const RemoteRunOptions& o, bool habitat)
      : child_(o.scenario_file, o.domain, habitat),
        body_(std::make_shared<transport::RemoteRobotBody>(config(o))) {
    // Connect in short tries, so a child that failed (bad world) is reported at once.
    const auto start = std::chrono::steady_clock::now();
    std::string status;
    for (;;) {
      if (!child_.running(status))
        throw ConfigError(
            "world", "the robot-server for this scenario " + status + " (its message is above)");
      try {
        hello_ = body_->connect();
        break;
      } catch (const Error& e) {
        if (std::string(e.what()).find("did not answer") == std::string::npos)
          throw ConfigError("world", e.what());
        if (std::chrono::steady_clock::now() - start > std::chrono::seconds(60))
          throw Error(std::string("run --body remote: ") + e.what());
      }
    }
  }
  std::shared_ptr<lowlevel::LowLevelMover> body() override { return body_; }
  std::vector<std::string> humans() const override {
    return hello_.at("humans").get<std::vector<std::string>>();
  }
  void step(double now) override {
    std::string status;
    if (!body_->lost() && !child_.running(status))
      throw Error("remote body: the robot-server " + status);
    body_->step(now);
  }
  void event(const std::string& speaker, const std::optional<Eigen::Vector3d>& move_to,
             const std::optional<Eigen::Vector3d>& look_at) override {
    nlohmann::json e = {{"speaker", speaker}};
    if (move_to) e["move_to"] = {move_to->x(), move_to->y(), move_to->z()};
    if (look_at) e["look_at"] = {look_at->x(), look_at->y(), look_at->z()};
    body_->world_event(e);
  }
  nlohmann::json world_report() const override { return body_->world_report(); }

 private:
  static transport::RemoteRobotBody::Config config(const RemoteRunOptions& o) {
    transport::RemoteRobotBody::Config c;
    c.participant.domain = o.domain;
    c.timeout = o.timeout;
    c.connect_timeout = 1;
    return c;
  }
  ChildServer child_;
  std::shared_ptr<transport::RemoteRobotBody> body_;
  nlohmann::json hello_;
};

}  // namespace

std::unique_ptr<agents::RemoteRobotLink> start_remote_robot(const RemoteRunOptions& options,
                                                            bool habitat) {
  RemoteRunOptions o = options;
  if (o.domain < 0) o.domain = 1 + static_cast<int>(::getpid() % 200);
  return std::make_unique<ChildLink>(o, habitat);
}

void use_remote_robot_body(scenario::BackendRegistry& backends, const RemoteRunOptions& options) {
  agents::register_remote_robot_backends(backends,
                                         [options](const scenario::Scenario&, bool habitat) {
                                           return start_remote_robot(options, habitat);
                                         });
}

}  // namespace droidlet::cli
