// A user's program on droidlet::dashboard: the voxel agent with its dashboard on a free loopback
// port, started, stepped and stopped.
#include <cstdio>
#include <droidlet/dashboard/dashboard_app.hpp>
#include <droidlet/runtime/agent.hpp>

int main() {
  using namespace droidlet;
  dashboard::DashboardConfig config;
  config.port = 0;  // any free port on 127.0.0.1
  dashboard::DashboardApp app(dashboard::DashboardAppOptions{}, config);
  app.start();
  std::string url = app.url();
  for (int i = 0; i < 3; ++i) app.step();
  std::uint64_t steps = app.agent().step_count();
  app.stop();
  bool ok = url.rfind("http://127.0.0.1:", 0) == 0 && steps == 3;
  std::printf("%s (served at %s, %llu steps)\n", ok ? "consumer ok" : "consumer FAILED",
              url.c_str(), static_cast<unsigned long long>(steps));
  return ok ? 0 : 1;
}
