// `droidlet bench dashboard [--steps N] [--runs N] [--probes N] [--settle S] [--browser PATH] [--json]`: how fast agent
// events reach a browser, and what a connected browser costs the agent loop.
//
// Latency: the agent thread broadcasts a probe in pump() like any event; the page (opened with
// ?bench=1 in headless Chromium) echoes it over its WebSocket and the server's IO thread stamps
// the echo: the round trip bounds event → browser delivery from above. Baseline in the same run:
// the same probes echoed by a plain WebSocket client in this process (no browser).
// Loop rate: the voxel agent given the same chats, stepped flat out for N steps, with no browser
// and with the browser connected, interleaved; beside it where the CPU went (the agent thread's
// own time and its wait for a core, the server's IO thread, the Chromium processes).
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <time.h>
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
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/runtime/agent.hpp"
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

// --- where the CPU goes: from /proc, per thread of this process and per Chromium process --

// utime + stime (clock ticks) and the parent pid from a /proc/.../stat line; false if unreadable.
bool read_stat(const std::string& path, long& ticks, long& ppid) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return false;
  auto close = line.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos || close + 2 > line.size()) return false;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  std::vector<std::string> f;
  while (rest >> field) f.push_back(field);
  if (f.size() < 13) return false;  // f[0] is the state (field 3), utime is field 14
  ppid = std::stol(f[1]);
  ticks = std::stol(f[11]) + std::stol(f[12]);
  return true;
}

std::vector<long> numeric_entries(const std::string& dir) {
  std::vector<long> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (e->d_name[0] >= '0' && e->d_name[0] <= '9') out.push_back(std::atol(e->d_name));
    closedir(d);
  }
  return out;
}

// CPU seconds used so far by `root` and every process below it (Chromium's renderer, GPU, ...).
double tree_cpu_s(pid_t root) {
  if (root <= 0) return 0;
  std::map<long, long> parent, ticks;
  for (long pid : numeric_entries("/proc")) {
    long t = 0, pp = 0;
    if (read_stat("/proc/" + std::to_string(pid) + "/stat", t, pp)) parent[pid] = pp, ticks[pid] = t;
  }
  long sum = 0;
  for (const auto& [pid, t] : ticks) {
    for (long p = pid, hops = 0; p > 1 && hops < 64; p = parent.count(p) ? parent[p] : 0, ++hops)
      if (p == root) {
        sum += t;
        break;
      }
  }
  return static_cast<double>(sum) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Time on a CPU and time runnable but waiting for one, of one thread (its schedstat).
struct ThreadTime {
  double cpu_s = 0, wait_s = 0;
};

// This process's threads by name (the agent is "agent (main)", the server's IO thread
// "dashboard-io"); the wait time shows how much of the cores others took.
std::map<std::string, ThreadTime> thread_times() {
  std::map<std::string, ThreadTime> out;
  for (long tid : numeric_entries("/proc/self/task")) {
    std::string dir = "/proc/self/task/" + std::to_string(tid);
    double run_ns = 0, wait_ns = 0;
    std::ifstream in(dir + "/schedstat");
    if (!(in >> run_ns >> wait_ns)) continue;
    std::string name;
    std::getline(std::ifstream(dir + "/comm"), name);
    if (tid == getpid()) name = "agent (main)";
    out[name].cpu_s += run_ns * 1e-9;
    out[name].wait_s += wait_ns * 1e-9;
  }
  return out;
}

// One loop-rate run: the rate, and the CPU each party used during it.
struct LoopRun {
  double steps_per_s = 0;
  double wall_s = 0;
  double agent_cpu_s = 0;    // the agent thread
  double agent_wait_s = 0;   // the agent thread runnable but without a core
  double io_cpu_s = 0;       // the server's IO thread
  double other_cpu_s = 0;    // the agent's other threads (perception workers, ...)
  double browser_cpu_s = 0;  // every Chromium process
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

// The same workload for every loop-rate run: a build, then questions, then idling; `browser` is
// the Chromium whose processes' CPU is counted (0: none).
LoopRun loop_rate(dashboard::DashboardApp& app, std::uint64_t steps, pid_t browser) {
  Agent& a = app.agent();
  const char* chats[] = {"build a red cube", "how many cubes are there", "that is a chair", "go left 3"};
  const auto threads0 = thread_times();
  const double browser0 = tree_cpu_s(browser);
  auto t0 = steady::now();
  for (std::uint64_t i = 0; i < steps; ++i) {
    if (i % (steps / 4 + 1) == 0) a.push_chat(Chat{"you", chats[(i / (steps / 4 + 1)) % 4], a.now(), a.step_count(), std::nullopt});
    app.step();
  }
  LoopRun r;
  r.wall_s = std::chrono::duration<double>(steady::now() - t0).count();
  r.browser_cpu_s = tree_cpu_s(browser) - browser0;
  for (const auto& [name, t] : thread_times()) {
    ThreadTime before = threads0.count(name) ? threads0.at(name) : ThreadTime{};
    double used = t.cpu_s - before.cpu_s;
    if (name == "agent (main)") {
      r.agent_cpu_s = used;
      r.agent_wait_s = t.wait_s - before.wait_s;
    } else if (name == "dashboard-io") {
      r.io_cpu_s += used;
    } else {
      r.other_cpu_s += used;
    }
  }
  r.steps_per_s = static_cast<double>(steps) / r.wall_s;
  return r;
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
      // A window the size of the whole page (1400 x 2000 CSS px): every pane is on screen and drawn.
      execl(chromium.c_str(), chromium.c_str(), "--headless=new", "--window-size=1400,2000", "--no-sandbox",
            "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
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
  pid_t pid() const { return pid_; }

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
  std::uint64_t steps = 60000;  // ~1.5 s at ~40,000 steps/s: shorter runs measure start-up noise
  std::size_t runs = 3;
  double settle_s = 2.0;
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
      else if (a == "--runs" && i + 1 < args.size()) runs = std::stoull(args[++i]);
      else if (a == "--settle" && i + 1 < args.size()) settle_s = std::stod(args[++i]);
      else return usage_error("bench dashboard: unknown argument '" + a +
                              "' (--steps N, --runs N, --probes N, --settle S, --browser PATH, --json)");
    } catch (const std::logic_error&) {
      return usage_error("bench dashboard: " + a + " needs a number");
    }
  }
  if (steps < 8 || probes_n < 1 || runs < 1 || !(settle_s >= 0))
    return usage_error("bench dashboard: --steps must be >= 8, --runs and --probes >= 1, --settle >= 0");
  auto probes = std::make_shared<Probes>();

  // Baseline latency: a plain WebSocket client echoes the probes.
  Stats base;
  {
    auto app = make_app(probes);
    EchoClient client(app->server().port());
    step_until(*app, [&] { return app->server().client_count() > 0; }, 10);
    run_probes(*app, *probes, probes_n);
    base = stats(probes->rtt_ms);
  }

  // The browser's latency: the page echoes the probes.
  Stats browser;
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
    }
  }

  // Loop rate with no browser, with a plain WebSocket client (the server's share of the cost:
  // every message built and sent, nothing drawn) and with the browser, interleaved so that load
  // from elsewhere on the machine falls on all alike. Each run is a fresh app stepped at 20
  // steps/s for the settle time first (with a browser: the page's first layout and the hello's
  // drawing are start-up, not the steady cost), then flat out.
  std::vector<LoopRun> alone_runs, ws_runs, with_runs;
  for (std::size_t run = 0; run < runs; ++run) {
    {
      auto app = make_app(probes);
      step_until(*app, [] { return false; }, settle_s);
      alone_runs.push_back(loop_rate(*app, steps, 0));
    }
    {
      auto app = make_app(probes);
      EchoClient client(app->server().port());
      step_until(*app, [&] { return app->server().client_count() > 0; }, 10);
      step_until(*app, [] { return false; }, settle_s);
      ws_runs.push_back(loop_rate(*app, steps, 0));
    }
    if (!note.empty()) continue;
    auto app = make_app(probes);
    Browser b(chromium, app->url() + "?bench=1");
    if (!step_until(*app, [&] { return app->server().client_count() > 0; }, 60)) {
      note = "a browser did not connect within 60 s";
      continue;
    }
    step_until(*app, [] { return false; }, settle_s);
    with_runs.push_back(loop_rate(*app, steps, b.pid()));
  }
  // The median of each figure over the runs.
  auto median_of = [](const std::vector<LoopRun>& v, double LoopRun::*field) {
    if (v.empty()) return 0.0;
    std::vector<double> xs;
    for (const auto& r : v) xs.push_back(r.*field);
    std::sort(xs.begin(), xs.end());
    return xs[xs.size() / 2];
  };
  auto median_run = [&](const std::vector<LoopRun>& v) {
    LoopRun m;
    for (auto f : {&LoopRun::steps_per_s, &LoopRun::wall_s, &LoopRun::agent_cpu_s, &LoopRun::agent_wait_s,
                   &LoopRun::io_cpu_s, &LoopRun::other_cpu_s, &LoopRun::browser_cpu_s})
      m.*f = median_of(v, f);
    return m;
  };
  const LoopRun alone = median_run(alone_runs), plain = median_run(ws_runs), with = median_run(with_runs);
  const double rate_alone = alone.steps_per_s, rate_browser = with.steps_per_s;
  const double slowdown = rate_alone > 0 && rate_browser > 0 ? 100.0 * (1.0 - rate_browser / rate_alone) : 0;
  auto us_per_step = [&](double cpu_s) { return 1e6 * cpu_s / static_cast<double>(steps); };
  auto pct = [](double cpu_s, double wall_s) { return wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0; };
  auto rates = [](const std::vector<LoopRun>& v) {
    json out = json::array();
    for (const auto& r : v) out.push_back(r.steps_per_s);
    return out;
  };

  if (as_json) {
    auto breakdown = [&](const LoopRun& r) {
      return json{{"wall_s", r.wall_s},
                  {"agent_thread_cpu_us_per_step", us_per_step(r.agent_cpu_s)},
                  {"agent_thread_wait_us_per_step", us_per_step(r.agent_wait_s)},
                  {"io_thread_cpu_percent", pct(r.io_cpu_s, r.wall_s)},
                  {"other_threads_cpu_percent", pct(r.other_cpu_s, r.wall_s)},
                  {"browser_cpu_percent", pct(r.browser_cpu_s, r.wall_s)}};
    };
    json j = {{"bench", "dashboard"},
              {"probes", probes_n},
              {"steps", steps},
              {"runs", runs},
              {"settle_s", settle_s},
              {"browser_rtt_median_ms", browser.n ? json(browser.median) : json()},
              {"browser_rtt_p99_ms", browser.n ? json(browser.p99) : json()},
              {"browser_echoes", browser.n},
              {"baseline_rtt_median_ms", base.median},
              {"baseline_rtt_p99_ms", base.p99},
              {"baseline_echoes", base.n},
              {"steps_per_s_no_browser", rate_alone},
              {"steps_per_s_with_browser", rate_browser > 0 ? json(rate_browser) : json()},
              {"slowdown_percent", rate_browser > 0 ? json(slowdown) : json()},
              {"runs_steps_per_s_no_browser", rates(alone_runs)},
              {"runs_steps_per_s_with_browser", rates(with_runs)},
              {"steps_per_s_plain_ws_client", plain.steps_per_s},
              {"runs_steps_per_s_plain_ws_client", rates(ws_runs)},
              {"plain_ws_client", breakdown(plain)},
              {"no_browser", breakdown(alone)}};
    if (rate_browser > 0) j["with_browser"] = breakdown(with);
    if (!note.empty()) j["note"] = note;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("dashboard bench: voxel agent on 127.0.0.1, %zu probes; loop rate: median of %zu runs of %llu steps\n\n",
              probes_n, runs, static_cast<unsigned long long>(steps));
  std::printf("%-46s %14s %22s\n", "", "browser page", "plain WS client (base)");
  std::printf("%-46s %11.2f ms %19.2f ms\n", "event -> echo round trip, median", browser.median, base.median);
  std::printf("%-46s %11.2f ms %19.2f ms\n", "event -> echo round trip, p99", browser.p99, base.p99);
  std::printf("%-46s %14zu %22zu\n", "echoes received", browser.n, base.n);
  std::printf("\n%-46s %14s %16s %18s\n", "", "browser open", "plain WS client", "no browser (base)");
  auto row = [](const char* what, const char* fmt, double a, double b, double c) {
    std::printf("%-46s ", what);
    std::printf(fmt, a, b, c);
    std::printf("\n");
  };
  row("agent loop, steps/s (flat out)", "%14.0f %16.0f %18.0f", rate_browser, plain.steps_per_s, rate_alone);
  std::printf("%-46s %13.1f%% %15.1f%%\n", "slower than with no browser", slowdown,
              rate_alone > 0 ? 100.0 * (1.0 - plain.steps_per_s / rate_alone) : 0.0);
  row("  agent thread CPU, us per step", "%14.2f %16.2f %18.2f", us_per_step(with.agent_cpu_s),
      us_per_step(plain.agent_cpu_s), us_per_step(alone.agent_cpu_s));
  row("  agent thread waiting for a core, us per step", "%14.2f %16.2f %18.2f", us_per_step(with.agent_wait_s),
      us_per_step(plain.agent_wait_s), us_per_step(alone.agent_wait_s));
  row("  server IO thread CPU, % of a core", "%13.1f%% %15.1f%% %17.1f%%", pct(with.io_cpu_s, with.wall_s),
      pct(plain.io_cpu_s, plain.wall_s), pct(alone.io_cpu_s, alone.wall_s));
  row("  agent's other threads CPU, % of a core", "%13.1f%% %15.1f%% %17.1f%%", pct(with.other_cpu_s, with.wall_s),
      pct(plain.other_cpu_s, plain.wall_s), pct(alone.other_cpu_s, alone.wall_s));
  std::printf("%-46s %13.1f%% %16s %18s\n", "  Chromium processes CPU, % of a core", pct(with.browser_cpu_s, with.wall_s),
              "-", "-");
  std::printf("%-46s", "  each run, steps/s (browser / plain / none)");
  for (std::size_t i = 0; i < alone_runs.size(); ++i)
    std::printf(" %.0f/%.0f/%.0f", i < with_runs.size() ? with_runs[i].steps_per_s : 0.0,
                i < ws_runs.size() ? ws_runs[i].steps_per_s : 0.0, alone_runs[i].steps_per_s);
  std::printf("\n");
  if (!note.empty()) std::printf("\nnote: %s\n", note.c_str());
  return 0;
}

}  // namespace droidlet::cli
