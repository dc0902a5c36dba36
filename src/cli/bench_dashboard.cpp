// `droidlet bench dashboard [--steps N] [--probes N] [--browser PATH] [--json]`: how fast agent
// events reach a browser, and what a connected browser costs the agent loop.
//
// Latency: the agent thread broadcasts a probe in pump() like any event; the page (opened with
// ?bench=1 in headless Chromium) echoes it over its WebSocket and the server's IO thread stamps
// the echo: the round trip bounds event → browser delivery from above. Baseline in the same run:
// the same probes echoed by a plain WebSocket client in this process (no browser).
// Loop rate: the voxel agent given the same chats, stepped flat out for N steps, once with no
// browser and once with the browser connected.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <utility>  // Boost 1.74 Asio uses std::exchange without including it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/core/agent.hpp"
#include "droidlet/dashboard/dashboard_app.hpp"

namespace droidlet::cli {

namespace {

using json = nlohmann::json;
using steady = std::chrono::steady_clock;

// Probe send and echo times, shared by the agent thread (send) and the IO thread (echo).
struct Probes {
  std::mutex mutex;
  std::vector<steady::time_point> sent;
  std::vector<double> rtt_ms;
  void echo(std::size_t seq) {
    auto now = steady::now();
    std::lock_guard lock(mutex);
    if (seq < sent.size()) rtt_ms.push_back(std::chrono::duration<double, std::milli>(now - sent[seq]).count());
  }
};

std::unique_ptr<dashboard::DashboardApp> make_app(const std::shared_ptr<Probes>& probes) {
  dashboard::DashboardConfig cfg;
  cfg.port = 0;
  auto app = std::make_unique<dashboard::DashboardApp>(dashboard::DashboardAppOptions{}, cfg);
  app->server().add_io_message_handler("bench_echo", [probes](const json& m) -> json {
    if (m.contains("seq") && m["seq"].is_number_unsigned()) probes->echo(m["seq"].get<std::size_t>());
    return nullptr;
  });
  app->start();
  return app;
}

// Steps at 20 steps/s until `done` or `seconds` passed; true when `done` held.
bool step_until(dashboard::DashboardApp& app, const std::function<bool()>& done, double seconds) {
  auto end = steady::now() + std::chrono::duration_cast<steady::duration>(std::chrono::duration<double>(seconds));
  while (steady::now() < end) {
    if (done()) return true;
    app.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

// The same workload for every loop-rate run: a build, then questions, then idling.
double loop_rate(dashboard::DashboardApp& app, std::uint64_t steps) {
  Agent& a = app.agent();
  const char* chats[] = {"build a red cube", "how many cubes are there", "that is a chair", "go left 3"};
  auto t0 = steady::now();
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (i % (steps / 4 + 1) == 0) a.push_chat(Chat{"you", chats[(i / (steps / 4 + 1)) % 4], a.now(), a.step_count(), std::nullopt});
    app.step();
  }
  return static_cast<double>(steps) / std::chrono::duration<double>(steady::now() - t0).count();
}

// Sends `n` probes, one per agent step at 20 steps/s, and waits (bounded) for their echoes.
void run_probes(dashboard::DashboardApp& app, Probes& probes, std::size_t n) {
  {
    std::lock_guard lock(probes.mutex);
    probes.sent.clear();
    probes.rtt_ms.clear();
  }
  for (std::size_t i = 0; i < n; ++i) {
    {
      std::lock_guard lock(probes.mutex);
      probes.sent.push_back(steady::now());
    }
    app.server().broadcast({{"type", "bench"}, {"seq", i}});
    app.step();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  step_until(app, [&] {
    std::lock_guard lock(probes.mutex);
    return probes.rtt_ms.size() >= n;
  }, 5);
}

struct Stats {
  double median = 0, p99 = 0;
  std::size_t n = 0;
};

Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(static_cast<double>(v.size()) * 0.99))];
  return s;
}

// A plain WebSocket client on its own thread that answers every probe.
class EchoClient {
 public:
  explicit EchoClient(int port) {
    namespace beast = boost::beast;
    ws_.next_layer().connect({boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)});
    ws_.handshake("127.0.0.1", "/ws");
    thread_ = std::thread([this] {
      beast::flat_buffer buf;
      beast::error_code ec;
      while (!stop_) {
        buf.consume(buf.size());
        ws_.read(buf, ec);
        if (ec) break;
        auto m = json::parse(beast::buffers_to_string(buf.data()), nullptr, false);
        if (m.is_object() && m.value("type", "") == "bench") {
          std::string reply = json{{"type", "bench_echo"}, {"seq", m["seq"]}}.dump();
          ws_.write(boost::asio::buffer(reply), ec);
          if (ec) break;
        }
      }
    });
  }
  ~EchoClient() {
    stop_ = true;
    boost::system::error_code ec;
    ws_.next_layer().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
    ws_.next_layer().close(ec);
    thread_.join();
  }

 private:
  boost::asio::io_context ioc_;
  boost::beast::websocket::stream<boost::asio::ip::tcp::socket> ws_{ioc_};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Headless Chromium on `url`, killed (by its pid) when this goes away.
class Browser {
 public:
  Browser(const std::string& chromium, const std::string& url) {
    // One profile per browser: a second Chromium on a profile in use hands its URL to the first.
    static int count = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("droidlet-bench-chromium-" + std::to_string(getpid()) + "-" + std::to_string(++count));
    std::filesystem::create_directories(dir_);
    std::string profile = "--user-data-dir=" + dir_.string();
    pid_ = fork();
    if (pid_ == 0) {
      int devnull = open("/dev/null", O_WRONLY);
      if (devnull >= 0) dup2(devnull, 2), dup2(devnull, 1);
      execl(chromium.c_str(), chromium.c_str(), "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
            "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--disable-background-timer-throttling", "--disable-renderer-backgrounding", profile.c_str(), url.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Browser() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  std::filesystem::path dir_;
};

std::string find_chromium(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* e = std::getenv("DROIDLET_CHROMIUM")) return e;
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (access(p, X_OK) == 0) return p;
  return "";
}

}  // namespace

int bench_dashboard(const std::vector<std::string>& args) {
  std::uint64_t steps = 20000;  // at ~35,000 steps/s, shorter runs measure start-up noise
  std::size_t probes_n = 200;
  bool as_json = false;
  std::string chromium_flag;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    try {
      if (a == "--json") as_json = true;
      else if (a == "--steps" && i + 1 < args.size()) steps = std::stoull(args[++i]);
      else if (a == "--probes" && i + 1 < args.size()) probes_n = std::stoull(args[++i]);
      else if (a == "--browser" && i + 1 < args.size()) chromium_flag = args[++i];
      else return usage_error("bench dashboard: unknown argument '" + a + "' (--steps N, --probes N, --browser PATH, --json)");
    } catch (const std::logic_error&) {
      return usage_error("bench dashboard: " + a + " needs a number");
    }
  }
  if (steps < 8 || probes_n < 1) return usage_error("bench dashboard: --steps must be >= 8 and --probes >= 1");
  auto probes = std::make_shared<Probes>();

  // Loop rate with nobody connected.
  double rate_alone = 0;
  {
    auto app = make_app(probes);
    rate_alone = loop_rate(*app, steps);
  }

  // Baseline latency: a plain WebSocket client echoes the probes.
  Stats base;
  {
    auto app = make_app(probes);
    EchoClient client(app->server().port());
    step_until(*app, [&] { return app->server().client_count() > 0; }, 10);
    run_probes(*app, *probes, probes_n);
    base = stats(probes->rtt_ms);
  }

  // The browser: latency of the page's echo, then the loop rate with the page connected.
  Stats browser;
  double rate_browser = 0;
  std::string note;
  std::string chromium = find_chromium(chromium_flag);
  if (chromium.empty()) {
    note = "no chromium found (--browser PATH or DROIDLET_CHROMIUM)";
  } else {
    auto app = make_app(probes);
    Browser b(chromium, app->url() + "?bench=1");
    if (!b.started() || !step_until(*app, [&] { return app->server().client_count() > 0; }, 60)) {
      note = "the browser did not connect within 60 s";
    } else {
      step_until(*app, [] { return false; }, 1.0);  // let the page settle
      run_probes(*app, *probes, probes_n);
      browser = stats(probes->rtt_ms);
      auto fresh = make_app(probes);  // same workload as the run without a browser
      Browser b2(chromium, fresh->url() + "?bench=1");
      if (step_until(*fresh, [&] { return fresh->server().client_count() > 0; }, 60))
        rate_browser = loop_rate(*fresh, steps);
      else
        note = "the second browser did not connect within 60 s";
    }
  }
  const double slowdown = rate_alone > 0 && rate_browser > 0 ? 100.0 * (1.0 - rate_browser / rate_alone) : 0;

  if (as_json) {
    json j = {{"bench", "dashboard"},
              {"probes", probes_n},
              {"steps", steps},
              {"browser_rtt_median_ms", browser.n ? json(browser.median) : json()},
              {"browser_rtt_p99_ms", browser.n ? json(browser.p99) : json()},
              {"browser_echoes", browser.n},
              {"baseline_rtt_median_ms", base.median},
              {"baseline_rtt_p99_ms", base.p99},
              {"baseline_echoes", base.n},
              {"steps_per_s_no_browser", rate_alone},
              {"steps_per_s_with_browser", rate_browser > 0 ? json(rate_browser) : json()},
              {"slowdown_percent", rate_browser > 0 ? json(slowdown) : json()}};
    if (!note.empty()) j["note"] = note;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("dashboard bench: voxel agent on 127.0.0.1, %zu probes, %llu steps per loop-rate run\n\n", probes_n,
              static_cast<unsigned long long>(steps));
  std::printf("%-44s %14s %22s\n", "", "browser page", "plain WS client (base)");
  std::printf("%-44s %11.2f ms %19.2f ms\n", "event -> echo round trip, median", browser.median, base.median);
  std::printf("%-44s %11.2f ms %19.2f ms\n", "event -> echo round trip, p99", browser.p99, base.p99);
  std::printf("%-44s %14zu %22zu\n", "echoes received", browser.n, base.n);
  std::printf("\n%-44s %14s %22s\n", "", "browser open", "no browser (base)");
  std::printf("%-44s %14.0f %22.0f\n", "agent loop, steps/s (flat out)", rate_browser, rate_alone);
  std::printf("%-44s %13.1f%%\n", "slower with the browser", slowdown);
  if (!note.empty()) std::printf("\nnote: %s\n", note.c_str());
  return 0;
}

}  // namespace droidlet::cli
