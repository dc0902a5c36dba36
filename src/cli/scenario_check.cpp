// The expect-file check language of the scenario tests (docs/scenarios.md), evaluated in C++ so
// `droidlet run FILE --check` needs nothing but the program.
#include "cli/scenario_check.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace droidlet::cli {
namespace {

using nlohmann::json;
using Cell = std::array<int, 3>;
using Vec = std::array<double, 3>;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string norm_block(const json& b) {
  if (b.is_null()) return "air";
  std::istringstream in(lower(b.is_string() ? b.get<std::string>() : b.dump()));
  std::string w, out;
  while (in >> w) out += (out.empty() ? "" : " ") + w;
  return out;
}

bool block_matches(const std::string& name, const json& pattern) {
  if (pattern.is_array()) {
    for (const auto& p : pattern)
      if (block_matches(name, p)) return true;
    return false;
  }
  return fnmatch(norm_block(pattern).c_str(), norm_block(name).c_str(), 0) == 0;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
std::string fmt(const Vec& p) {
  return "[" + fmt(p[0]) + ", " + fmt(p[1]) + ", " + fmt(p[2]) + "]";
}

Vec vec(const json& p) {
  return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()};
}
Cell cell(const json& p) { return {p.at(0).get<int>(), p.at(1).get<int>(), p.at(2).get<int>()}; }

std::vector<Cell> cells_of(const json& e) {
  if (e.contains("at")) return {cell(e["at"])};
  Cell a = cell(e.at("from")), b = cell(e.at("to")), lo, hi;
  for (int i = 0; i < 3; ++i) lo[i] = std::min(a[i], b[i]), hi[i] = std::max(a[i], b[i]);
  std::vector<Cell> out;
  for (int x = lo[0]; x <= hi[0]; ++x)
    for (int y = lo[1]; y <= hi[1]; ++y)
      for (int z = lo[2]; z <= hi[2]; ++z) out.push_back({x, y, z});
  return out;
}

double dist(const Vec& a, const Vec& b, const std::string& metric) {
  if (metric == "xz") return std::hypot(a[0] - b[0], a[2] - b[2]);
  if (metric == "manhattan_xz") return std::abs(a[0] - b[0]) + std::abs(a[2] - b[2]);
  if (metric == "chebyshev")
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])});
  if (metric != "euclidean") throw std::invalid_argument("unknown metric '" + metric + "'");
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

double wrap_angle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

// What the checks read: the scenario's start, the report's end.
struct Ctx {
  const json& scn;
  const json& rep;
  bool voxel;
  int top = 62;
  std::string ground_block = "dirt", surface = "grass";
  std::map<Cell, std::string> init_cells, blocks;
  std::map<Cell, std::pair<std::string, std::string>> changes;

  Ctx(const json& s, const json& r) : scn(s), rep(r), voxel(s.value("agent", "voxel") == "voxel") {
    for (const char* k : {"world", "chats", "steps", "finished"})
      if (!r.contains(k)) throw std::invalid_argument(std::string("the report has no '") + k + "'");
    if (!voxel) return;
    const json world = s.value("world", json::object());
    if (world.contains("ground")) {
      const auto& g = world["ground"];
      top = g.value("top", 62);
      ground_block = norm_block(g.value("block", json("dirt")));
      surface = norm_block(g.value("surface", json(ground_block)));
    }
    auto add = [&](const json& list) {
      for (const auto& e : list)
        for (const auto& c : cells_of(e)) init_cells[c] = norm_block(e.at("block"));
    };
    add(world.value("blocks", json::array()));
    for (const auto& o : world.value("objects", json::array()))
      add(o.value("blocks", json::array()));
    for (const auto& ch : r["world"].value("changes", json::array()))
      changes[cell(ch.at("at"))] = {norm_block(ch.at("before")), norm_block(ch.at("after"))};
    for (const auto& b : r["world"].value("blocks", json::array()))
      if (cell(b.at("at"))[1] > top) blocks[cell(b.at("at"))] = norm_block(b.at("block"));
  }
  std::string initial_cell(const Cell& c) const {
    if (auto it = init_cells.find(c); it != init_cells.end()) return it->second;
    return c[1] > top ? "air" : c[1] == top ? surface : ground_block;
  }
  std::string final_cell(const Cell& c) const {
    if (auto it = changes.find(c); it != changes.end()) return it->second.second;
    if (c[1] > top) {
      auto it = blocks.find(c);
      return it == blocks.end() ? "air" : it->second;
    }
    return initial_cell(c);
  }
  const json& agent() const { return rep["world"].at("agent"); }
  json start_agent() const {
    json a = voxel ? json{{"at", {0, 63, 0}}, {"yaw", 0.0}}
                   : json{{"at", {0.0, 0.0, 0.0}}, {"yaw", 0.0}};
    a.update(scn.value("world", json::object()).value("agent", json::object()));
    return a;
  }
  std::vector<Vec> positions(const json& ent) const {
    if (ent.is_array()) return {vec(ent)};
    const std::string e = ent.get<std::string>();
    if (e == "agent") return {vec(agent().at("at"))};
    if (e == "agent_start") return {vec(start_agent().at("at"))};
    const auto colon = e.find(':');
    if (colon == std::string::npos) throw std::invalid_argument("unknown entity '" + e + "'");
    const std::string kind = e.substr(0, colon), name = lower(e.substr(colon + 1));
    static const std::map<std::string, std::pair<const char*, const char*>> kLists = {
        {"player", {"players", "name"}},
        {"human", {"humans", "name"}},
        {"mob", {"mobs", "type"}},
        {"object", {"objects", "name"}}};
    auto it = kLists.find(kind);
    if (it == kLists.end()) throw std::invalid_argument("unknown entity '" + e + "'");
    std::vector<Vec> out;
    for (const auto& x : rep["world"].value(it->second.first, json::array()))
      if (lower(x.value(it->second.second, std::string())) == name) out.push_back(vec(x.at("at")));
    return out;
  }
  // Index into the report's chats of event k's chat, or nullopt when it never fired.
  std::optional<std::size_t> event_chat_index(int k) const {
    const json events = scn.value("events", json::array());
    if (k < 0 || k >= static_cast<int>(events.size()))
      throw std::invalid_argument("event " + std::to_string(k) + " does not exist");
    if (!events[k].contains("chat"))
      throw std::invalid_argument("event " + std::to_string(k) + " has no chat");
    int ordinal = 0;
    for (int i = 0; i < k; ++i) ordinal += events[i].contains("chat") ? 1 : 0;
    int seen = 0;
    const auto& chats = rep["chats"];
    for (std::size_t i = 0; i < chats.size(); ++i)
      if (chats[i].value("speaker", "") != "agent" && seen++ == ordinal) return i;
    return std::nullopt;
  }
  int last_chat_event() const {
    int last = -1;
    const json events = scn.value("events", json::array());
    for (int i = 0; i < static_cast<int>(events.size()); ++i)
      if (events[i].contains("chat")) last = i;
    return last;
  }
};

CheckResult pass() { return {true, ""}; }
CheckResult failed(std::string why) { return {false, std::move(why)}; }

CheckResult compare_count(long n, const json& chk, const std::string& what) {
  if (!chk.contains("equals") && !chk.contains("min") && !chk.contains("max"))
    throw std::invalid_argument(chk.value("check", "") + " needs equals, min or max");
  if (chk.contains("equals") && n != chk["equals"].get<long>())
    return failed(what + " is " + std::to_string(n) + ", expected " + chk["equals"].dump());
  if (chk.contains("min") && n < chk["min"].get<long>())
    return failed(what + " is " + std::to_string(n) + ", expected at least " + chk["min"].dump());
  if (chk.contains("max") && n > chk["max"].get<long>())
    return failed(what + " is " + std::to_string(n) + ", expected at most " + chk["max"].dump());
  return pass();
}

CheckResult check_said(const Ctx& ctx, const json& chk) {
  std::vector<std::string> texts;
  std::string desc = "anywhere";
  const auto& chats = ctx.rep["chats"];
  if (chk.value("anywhere", false)) {
    for (const auto& c : chats)
      if (c.value("speaker", "") == "agent") texts.push_back(c.value("text", ""));
  } else {
    const int after = chk.value("after_event", ctx.last_chat_event());
    if (after < 0) throw std::invalid_argument("said: the scenario has no chat event");
    auto i0 = ctx.event_chat_index(after);
    if (!i0) return failed("event " + std::to_string(after) + " never fired");
    std::size_t i1 = chats.size();
    desc = "after event " + std::to_string(after);
    if (chk.contains("before_event")) {
      if (auto j = ctx.event_chat_index(chk["before_event"].get<int>())) i1 = *j;
      desc += " and before event " + chk["before_event"].dump();
    }
    for (std::size_t i = *i0 + 1; i < i1; ++i)
      if (chats[i].value("speaker", "") == "agent") texts.push_back(chats[i].value("text", ""));
  }
  std::string shown;
  for (std::size_t i = 0; i < texts.size() && i < 4; ++i)
    shown += (i ? "; '" : "'") + texts[i] + "'";
  if (shown.empty()) shown = "nothing";
  if (chk.contains("min_count") && static_cast<long>(texts.size()) < chk["min_count"].get<long>())
    return failed("the agent said " + std::to_string(texts.size()) + " thing(s) " + desc +
                  ", expected at least " + chk["min_count"].dump());
  auto any = [&](auto pred) { return std::any_of(texts.begin(), texts.end(), pred); };
  if (chk.contains("contains")) {
    const std::string want = lower(chk["contains"].get<std::string>());
    if (!any([&](const std::string& t) { return lower(t).find(want) != std::string::npos; }))
      return failed("no agent chat " + desc + " contains '" + want + "' (it said: " + shown + ")");
  }
  if (chk.contains("not_contains")) {
    const std::string bad = lower(chk["not_contains"].get<std::string>());
    for (const auto& t : texts)
      if (lower(t).find(bad) != std::string::npos)
        return failed("an agent chat " + desc + " contains '" + bad + "': '" + t + "'");
  }
  if (chk.contains("matches")) {
    std::regex re(chk["matches"].get<std::string>(), std::regex::icase | std::regex::ECMAScript);
    if (!any([&](const std::string& t) { return std::regex_search(t, re); }))
      return failed("no agent chat " + desc + " matches /" + chk["matches"].get<std::string>() +
                    "/ (it said: " + shown + ")");
  }
  if (chk.contains("not_matches")) {
    std::regex re(chk["not_matches"].get<std::string>(),
                  std::regex::icase | std::regex::ECMAScript);
    for (const auto& t : texts)
      if (std::regex_search(t, re))
        return failed("an agent chat " + desc + " matches /" +
                      chk["not_matches"].get<std::string>() + "/: '" + t + "'");
  }
  auto numbers = [](const std::string& t) {
    static const std::regex kNum(R"(-?\d+(?:\.\d+)?)");
    std::vector<double> out;
    for (auto it = std::sregex_iterator(t.begin(), t.end(), kNum); it != std::sregex_iterator();
         ++it)
      out.push_back(std::stod(it->str()));
    return out;
  };
  if (chk.contains("number")) {
    const double want = chk["number"].get<double>();
    if (!any([&](const std::string& t) {
          auto ns = numbers(t);
          return std::any_of(ns.begin(), ns.end(),
                             [&](double v) { return std::abs(v - want) < 1e-6; });
        }))
      return failed("no agent chat " + desc + " mentions the number " + fmt(want) +
                    " (it said: " + shown + ")");
  }
  if (chk.contains("point_near")) {
    auto ps = ctx.positions(chk["point_near"]);
    if (ps.empty()) return failed(chk["point_near"].dump() + " is not in the report");
    const double max = chk.value("max", 1.0);
    bool ok = false;
    for (const auto& t : texts) {
      auto ns = numbers(t);
      for (std::size_t i = 0; i + 2 < ns.size(); ++i)
        if (dist({ns[i], ns[i + 1], ns[i + 2]}, ps[0], "euclidean") <= max + 1e-9) ok = true;
    }
    if (!ok)
      return failed("no agent chat " + desc + " names a point within " + fmt(max) + " of " +
                    fmt(ps[0]) + " (it said: " + shown + ")");
  }
  return pass();
}

bool task_matches(const json& t, const json& chk) {
  json names = chk.at("name").is_array() ? chk["name"] : json::array({chk["name"]});
  const std::string tname = lower(t.value("name", ""));
  if (std::none_of(names.begin(), names.end(), [&](const json& n) {
        return tname.find(lower(n.get<std::string>())) != std::string::npos;
      }))
    return false;
  if (chk.contains("status")) {
    json sts = chk["status"].is_array() ? chk["status"] : json::array({chk["status"]});
    const std::string st = lower(t.value("status", ""));
    if (std::none_of(sts.begin(), sts.end(),
                     [&](const json& s) { return lower(s.get<std::string>()) == st; }))
      return false;
  }
  return true;
}

CheckResult check_one(const Ctx& ctx, const json& chk) {
  const std::string kind = chk.value("check", "");
  auto voxel_only = [&] {
    if (!ctx.voxel) throw std::invalid_argument(kind + " is a voxel check");
  };
  if (kind == "finished")
    return ctx.rep["finished"] == true ? pass()
                                       : failed("the run did not finish (max_steps reached after " +
                                                ctx.rep["steps"].dump() + " steps)");
  if (kind == "no_errors") {
    const json errs = ctx.rep.value("errors", json::array());
    return errs.empty() ? pass() : failed("report errors: " + errs.dump());
  }
  if (kind == "distance") {
    const std::string metric = chk.value("metric", "euclidean");
    auto pa = ctx.positions(chk.at("a")), pb = ctx.positions(chk.at("b"));
    if (pa.empty()) return failed(chk["a"].dump() + " is not in the report");
    if (pb.empty()) return failed(chk["b"].dump() + " is not in the report");
    double d = 1e300;
    for (const auto& x : pa)
      for (const auto& y : pb) d = std::min(d, dist(x, y, metric));
    if (!chk.contains("max") && !chk.contains("min"))
      throw std::invalid_argument("distance needs max or min");
    if (chk.contains("max") && !(d <= chk["max"].get<double>() + 1e-9))
      return failed(chk["a"].dump() + " at " + fmt(pa[0]) + " is " + fmt(d) + " from " +
                    chk["b"].dump() + " at " + fmt(pb[0]) + " (" + metric + "), expected at most " +
                    fmt(chk["max"].get<double>()));
    if (chk.contains("min") && !(d >= chk["min"].get<double>() - 1e-9))
      return failed(chk["a"].dump() + " is " + fmt(d) + " from " + chk["b"].dump() + " (" + metric +
                    "), expected at least " + fmt(chk["min"].get<double>()));
    return pass();
  }
  if (kind == "yaw") {
    if (!ctx.agent().contains("yaw")) return failed("the report has no agent yaw");
    const double yaw = ctx.agent()["yaw"].get<double>(), tol = chk.value("tolerance", 0.01);
    if (chk.contains("turned_by")) {
      const double start = ctx.start_agent().value("yaw", 0.0);
      if (std::abs(wrap_angle(yaw - start - chk["turned_by"].get<double>())) > tol)
        return failed("yaw went from " + fmt(start) + " to " + fmt(yaw) + "; expected a turn of " +
                      fmt(chk["turned_by"].get<double>()));
    }
    if (chk.contains("equals") && std::abs(wrap_angle(yaw - chk["equals"].get<double>())) > tol)
      return failed("yaw is " + fmt(yaw) + ", expected " + fmt(chk["equals"].get<double>()));
    return pass();
  }
  if (kind == "holding") {
    std::string h = ctx.agent().contains("holding") && ctx.agent()["holding"].is_string()
                        ? ctx.agent()["holding"].get<std::string>()
                        : "";
    if (h == "none" || h == "nothing") h.clear();
    if (chk.at("name").is_null())
      return h.empty() ? pass() : failed("the agent still holds '" + h + "'");
    return !h.empty() && lower(h) == lower(chk["name"].get<std::string>())
               ? pass()
               : failed("the agent holds '" + h + "', expected " + chk["name"].dump());
  }
  if (kind == "cells") {
    voxel_only();
    int bad = 0;
    std::string example;
    for (const auto& c : cells_of(chk)) {
      const std::string b = ctx.final_cell(c);
      if (block_matches(b, chk.at("block"))) continue;
      if (bad++ == 0)
        example = fmt(Vec{double(c[0]), double(c[1]), double(c[2])}) + " is '" + b + "'";
    }
    return bad == 0 ? pass()
                    : failed(std::to_string(bad) + " cell(s) are not " + chk["block"].dump() +
                             ", e.g. " + example);
  }
  if (kind == "changed_count") {
    voxel_only();
    return compare_count(static_cast<long>(ctx.changes.size()), chk, "the number of changed cells");
  }
  if (kind == "changed_layers") {
    voxel_only();
    std::set<int> ys;
    for (const auto& [c, ba] : ctx.changes) ys.insert(c[1]);
    return compare_count(static_cast<long>(ys.size()), chk,
                         "the number of distinct heights (y) among changed cells");
  }
  if (kind == "changed_blocks") {
    voxel_only();
    if (!chk.contains("after") && !chk.contains("before"))
      throw std::invalid_argument("changed_blocks needs after or before");
    for (const auto& [c, ba] : ctx.changes) {
      const std::string at = fmt(Vec{double(c[0]), double(c[1]), double(c[2])});
      if (chk.contains("after") && !block_matches(ba.second, chk["after"]))
        return failed(at + " became '" + ba.second + "', expected " + chk["after"].dump());
      if (chk.contains("before") && !block_matches(ba.first, chk["before"]))
        return failed(at + " changed from '" + ba.first + "', expected only changes of " +
                      chk["before"].dump());
    }
    return pass();
  }
  if (kind == "changed_bbox") {
    voxel_only();
    if (ctx.changes.empty()) return failed("nothing changed");
    Cell lo = ctx.changes.begin()->first, hi = lo;
    for (const auto& [c, ba] : ctx.changes)
      for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], c[i]), hi[i] = std::max(hi[i], c[i]);
    std::vector<int> dims = {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
    const std::string span =
        std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
    if (chk.contains("dims")) {
      std::vector<int> want = chk["dims"].get<std::vector<int>>(), got = dims;
      std::sort(want.begin(), want.end());
      std::sort(got.begin(), got.end());
      if (want != got)
        return failed("the changed cells span " + span + ", expected " + chk["dims"].dump() +
                      " (in any order)");
    }
    if (chk.value("equal_dims", false) && !(dims[0] == dims[1] && dims[1] == dims[2]))
      return failed("the changed cells span " + span + ", not a cube");
    if (chk.value("solid", false) &&
        static_cast<std::size_t>(dims[0] * dims[1] * dims[2]) != ctx.changes.size())
      return failed("the " + std::to_string(ctx.changes.size()) +
                    " changed cells do not fill their " + span + " bounding box");
    return pass();
  }
  if (kind == "changed_near") {
    voxel_only();
    const std::string metric = chk.value("metric", "chebyshev");
    const Vec p = ctx.positions(chk.at("point")).at(0);
    for (const auto& [c, ba] : ctx.changes) {
      const Vec v{double(c[0]), double(c[1]), double(c[2])};
      if (const double d = dist(v, p, metric); d > chk.at("max").get<double>() + 1e-9)
        return failed("changed cell " + fmt(v) + " is " + fmt(d) + " from " + fmt(p) + " (" +
                      metric + "), expected at most " + fmt(chk["max"].get<double>()));
    }
    return pass();
  }
  if (kind == "block_count") {
    voxel_only();
    long n = 0;
    for (const auto& [c, b] : ctx.blocks) n += block_matches(b, chk.at("block")) ? 1 : 0;
    return compare_count(n, chk,
                         "the number of " + chk["block"].dump() + " blocks above the ground");
  }
  if (kind == "mob_count") {
    long n = 0;
    const std::string type = lower(chk.at("type").get<std::string>());
    for (const auto& m : ctx.rep["world"].value("mobs", json::array()))
      n += lower(m.value("type", "")) == type ? 1 : 0;
    return compare_count(n, chk, "the number of " + type + " mobs");
  }
  if (kind == "said") return check_said(ctx, chk);
  if (kind == "task") {
    const json tasks = ctx.rep.value("tasks", json::array());
    const bool found = std::any_of(tasks.begin(), tasks.end(),
                                   [&](const json& t) { return task_matches(t, chk); });
    if (chk.value("absent", false)) return found ? failed("a task matches " + chk.dump()) : pass();
    return found ? pass()
                 : failed("no task matches name " + chk["name"].dump() +
                          (chk.contains("status") ? " and status " + chk["status"].dump()
                                                  : std::string()));
  }
  if (kind == "any_of") {
    std::string why;
    for (const auto& sub : chk.at("checks")) {
      auto r = check_one(ctx, sub);
      if (r.ok) return pass();
      why += (why.empty() ? "" : "; ") + r.message;
    }
    return failed("none held: " + why);
  }
  if (kind == "count_of") {
    long n = 0;
    for (const auto& sub : chk.at("checks")) n += check_one(ctx, sub).ok ? 1 : 0;
    return compare_count(n, chk, "the number of passing sub-checks");
  }
  if (kind == "in_box") {
    const json what = chk.value("what", json("agent"));
    auto ps = ctx.positions(what);
    if (ps.empty()) return failed(what.dump() + " is not in the report");
    for (int i = 0; i < 3; ++i) {
      const json& lo = chk.at("from").at(i);
      const json& hi = chk.at("to").at(i);
      if ((!lo.is_null() && ps[0][i] < lo.get<double>() - 1e-9) ||
          (!hi.is_null() && ps[0][i] > hi.get<double>() + 1e-9))
        return failed(what.dump() + " at " + fmt(ps[0]) + " is outside the box " +
                      chk["from"].dump() + ".." + chk["to"].dump());
    }
    return pass();
  }
  if (kind == "moved") {
    const json what = chk.value("what", json("agent"));
    auto ps = ctx.positions(what);
    if (ps.empty()) return failed(what.dump() + " is not in the report");
    const Vec p = ps[0], from = vec(chk.at("from"));
    const double dx = p[0] - from[0], dz = p[2] - from[2], n = std::hypot(dx, dz);
    if (n < chk.value("min_distance", 1e-6))
      return failed("moved only " + fmt(n) + " from " + fmt(from) + " (horizontally)");
    if (chk.contains("direction")) {
      const double wx = chk["direction"].at(0).get<double>(),
                   wz = chk["direction"].at(2).get<double>();
      const double cos = (dx * wx + dz * wz) / (n * std::hypot(wx, wz)),
                   min_cos = chk.value("min_cos", 0.8);
      if (cos < min_cos)
        return failed("moved from " + fmt(from) + " to " + fmt(p) + ": direction cosine " +
                      fmt(cos) + ", expected at least " + fmt(min_cos));
    }
    return pass();
  }
  if (kind == "facing") {
    if (!ctx.agent().contains("yaw")) return failed("the report has no agent yaw");
    const double yaw = ctx.agent()["yaw"].get<double>() +
                       (ctx.agent().contains("pan") && ctx.agent()["pan"].is_number()
                            ? ctx.agent()["pan"].get<double>()
                            : 0.0);
    auto ts = ctx.positions(chk.at("target"));
    if (ts.empty()) return failed(chk["target"].dump() + " is not in the report");
    const Vec p = vec(ctx.agent().at("at"));
    const double dx = ts[0][0] - p[0], dz = ts[0][2] - p[2];
    if (std::hypot(dx, dz) < 1e-9) return failed("the agent stands on the target");
    const double err = std::abs(wrap_angle(yaw - std::atan2(dx, dz)));
    if (err > chk.at("max_angle").get<double>() + 1e-9)
      return failed("the agent looks " + fmt(err) + " rad away from " + chk["target"].dump() +
                    " (allowed " + fmt(chk["max_angle"].get<double>()) + ")");
    return pass();
  }
  if (kind == "memory_object") {
    const json ros =
        ctx.rep.value("memory", json::object()).value("reference_objects", json::array());
    bool found = false;
    for (const auto& ro : ros) {
      if (!ro.is_object()) continue;
      if (chk.contains("tag")) {
        bool has = false;
        for (const auto& t : ro.value("tags", json::array()))
          has = has || (t.is_string() &&
                        lower(t.get<std::string>()) == lower(chk["tag"].get<std::string>()));
        if (!has) continue;
      }
      if (chk.contains("name") &&
          lower(ro.value("name", "")) != lower(chk["name"].get<std::string>()))
        continue;
      if (chk.contains("near")) {
        if (!ro.contains("at") || ro["at"].is_null()) continue;
        if (dist(vec(ro["at"]), ctx.positions(chk["near"]).at(0), "euclidean") >
            chk.value("max", 2.0) + 1e-9)
          continue;
      }
      found = true;
    }
    if (chk.value("absent", false))
      return found ? failed("memory has a reference object matching " + chk.dump()) : pass();
    return found ? pass() : failed("memory has no reference object matching " + chk.dump());
  }
  if (kind == "elapsed") {
    const int k = chk.value("after_event", 0);
    auto i = ctx.event_chat_index(k);
    if (!i) return failed("event " + std::to_string(k) + " never fired");
    const double dt = ctx.scn.value("dt", 0.1);
    const double t =
        (ctx.rep["steps"].get<double>() - ctx.rep["chats"][*i].at("step").get<double>()) * dt;
    if (chk.contains("min") && t < chk["min"].get<double>() - 1e-9)
      return failed("the run ended " + fmt(t) + " s after event " + std::to_string(k) +
                    ", expected at least " + fmt(chk["min"].get<double>()) + " s");
    if (chk.contains("max") && t > chk["max"].get<double>() + 1e-9)
      return failed("the run ended " + fmt(t) + " s after event " + std::to_string(k) +
                    ", expected at most " + fmt(chk["max"].get<double>()) + " s");
    return pass();
  }
  if (kind == "changed_shape") {
    voxel_only();
    // Same blocks in the same orientation, anywhere: compare both sets relative to their corner.
    auto relative = [](const std::vector<std::pair<Cell, std::string>>& pairs) {
      std::set<std::pair<Cell, std::string>> out;
      if (pairs.empty()) return out;
      Cell lo = pairs[0].first;
      for (const auto& [c, b] : pairs)
        for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], c[i]);
      for (const auto& [c, b] : pairs)
        out.insert({Cell{c[0] - lo[0], c[1] - lo[1], c[2] - lo[2]}, b});
      return out;
    };
    std::vector<std::pair<Cell, std::string>> want, got;
    for (const auto& e : chk.at("blocks"))
      for (const auto& c : cells_of(e)) want.push_back({c, norm_block(e.at("block"))});
    for (const auto& [c, ba] : ctx.changes) got.push_back({c, ba.second});
    if (relative(got) == relative(want)) return pass();
    return failed("the " + std::to_string(got.size()) + " changed cells do not form the expected " +
                  std::to_string(want.size()) +
                  "-block shape (same blocks, same orientation, any position)");
  }
  if (kind == "changed_centroid") {
    voxel_only();
    if (ctx.changes.empty()) return failed("nothing changed");
    Vec cen{0, 0, 0};
    for (const auto& [c, ba] : ctx.changes)
      for (int i = 0; i < 3; ++i) cen[i] += c[i] / static_cast<double>(ctx.changes.size());
    if (chk.contains("near")) {
      const Vec p = ctx.positions(chk["near"]).at(0);
      const double d = dist(cen, p, chk.value("metric", "euclidean"));
      if (d > chk.at("max").get<double>() + 1e-9)
        return failed("the changed cells are centred at " + fmt(cen) + ", " + fmt(d) + " from " +
                      fmt(p) + " (max " + fmt(chk["max"].get<double>()) + ")");
    }
    if (chk.contains("from")) {
      const Vec s = vec(chk["from"]);
      const double dx = cen[0] - s[0], dz = cen[2] - s[2], n = std::hypot(dx, dz);
      const double wx = chk.at("direction").at(0).get<double>(),
                   wz = chk["direction"].at(2).get<double>();
      if (n < 1e-9) return failed("the changed cells are centred on " + fmt(s));
      const double cos = (dx * wx + dz * wz) / (n * std::hypot(wx, wz)),
                   min_cos = chk.value("min_cos", 0.5);
      if (cos < min_cos)
        return failed("the changed cells are centred at " + fmt(cen) + "; seen from " + fmt(s) +
                      " their direction has cosine " + fmt(cos) + " (min " + fmt(min_cos) + ")");
    }
    return pass();
  }
  return failed("check '" + kind +
                "' is not known to droidlet run --check (not evaluated; use the shared checker)");
}

}  // namespace

CheckResult evaluate_check(const json& scenario, const json& report, const json& check) {
  try {
    Ctx ctx(scenario, report);
    return check_one(ctx, check);
  } catch (const std::exception& e) {
    return failed(std::string("cannot evaluate: ") + e.what());
  }
}

int print_checks(std::FILE* out, const json& scenario, const json& report, const json& expect) {
  if (!expect.is_object() || !expect.contains("checks") || !expect["checks"].is_array()) {
    std::fprintf(out, "FAIL the expect file has no \"checks\" list\n");
    return 1;
  }
  int failures = 0, i = 0;
  for (const auto& chk : expect["checks"]) {
    CheckResult r = evaluate_check(scenario, report, chk);
    failures += r.ok ? 0 : 1;
    std::fprintf(out, "%s checks[%d] %s%s%s\n", r.ok ? "PASS" : "FAIL", i++,
                 chk.value("check", "?").c_str(), r.ok ? "" : ": ", r.message.c_str());
  }
  std::fprintf(out, "%d of %zu checks passed\n",
               static_cast<int>(expect["checks"].size()) - failures, expect["checks"].size());
  return failures;
}

}  // namespace droidlet::cli
