// Recording: JSON lines for everything but pixels, PNG for colour, raw files for depth/ids.
#include "droidlet/perception/recording.hpp"

#include <opencv2/imgcodecs.hpp>

#include <fstream>

#include "perception/cv_util.hpp"

namespace droidlet::perception {
namespace fs = std::filesystem;

namespace {
nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d vec(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

void write_raw(const fs::path& p, const Image& img) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(img.data->data()), static_cast<std::streamsize>(img.stride() * img.height));
  if (!out) throw Error("recorder: cannot write " + p.string());
}
Image read_raw(const fs::path& p, int w, int h, PixelType t) {
  Image img = Image::make(w, h, 1, t);
  std::ifstream in(p, std::ios::binary);
  in.read(reinterpret_cast<char*>(img.data->data()), static_cast<std::streamsize>(img.stride() * h));
  if (!in) throw ParseError("replayer: " + p.string() + " is missing or shorter than " + std::to_string(w) + "x" + std::to_string(h));
  return img;
}
}  // namespace

nlohmann::json observation_to_json(const Observation& o) {
  nlohmann::json j = {{"frame_id", o.frame_id}, {"time", o.time}, {"extra", o.extra}};
  nlohmann::json ents = nlohmann::json::array();
  for (const auto& e : o.entities) {
    nlohmann::json x = {{"kind", e.kind}, {"name", e.name}, {"eid", e.eid}, {"position", vec(e.position)}, {"yaw", e.yaw}, {"pitch", e.pitch}};
    if (e.look_target) x["look_target"] = vec(*e.look_target);
    ents.push_back(x);
  }
  j["entities"] = ents;
  nlohmann::json vc = nlohmann::json::array();
  for (const auto& v : o.voxel_changes)
    vc.push_back({{"cell", {v.cell.x(), v.cell.y(), v.cell.z()}}, {"before", v.before}, {"after", v.after}, {"cause", v.cause}});
  j["voxel_changes"] = vc;
  if (o.self)
    j["self"] = {{"position", vec(o.self->position)}, {"yaw", o.self->yaw}, {"pitch", o.self->pitch},
                 {"pan", o.self->pan}, {"tilt", o.self->tilt}, {"holding", o.self->holding}};
  if (o.rgbd) {
    const auto& f = *o.rgbd;
    const auto& k = f.intrinsics;
    Eigen::Matrix4d m = f.world_from_camera.matrix();
    nlohmann::json pose = nlohmann::json::array();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) pose.push_back(m(r, c));
    j["rgbd"] = {{"intrinsics", {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width}, {"height", k.height}}},
                 {"world_from_camera", pose},
                 {"rgb", f.rgb.empty() ? nlohmann::json() : nlohmann::json({f.rgb.width, f.rgb.height})},
                 {"depth", f.depth.empty() ? nlohmann::json() : nlohmann::json({f.depth.width, f.depth.height})},
                 {"segmentation", f.segmentation.empty() ? nlohmann::json() : nlohmann::json({f.segmentation.width, f.segmentation.height})}};
  }
  return j;
}

Recorder::Recorder(fs::path dir) : dir_(std::move(dir)) { fs::create_directories(dir_ / "frames"); }

void Recorder::write(const Observation& o) {
  std::string stem = std::to_string(o.frame_id);
  if (o.rgbd) {
    const auto& f = *o.rgbd;
    if (!f.rgb.empty() && !cv::imwrite((dir_ / "frames" / (stem + ".rgb.png")).string(), detail::to_bgr(f.rgb, "recorder")))
      throw Error("recorder: cannot write the RGB image of frame " + stem);
    if (!f.depth.empty()) {
      if (f.depth.type != PixelType::kF32 || f.depth.channels != 1) throw ParseError("recorder: depth must be F32 x 1");
      write_raw(dir_ / "frames" / (stem + ".depth.f32"), f.depth);
    }
    if (!f.segmentation.empty()) {
      if (f.segmentation.type != PixelType::kI32 || f.segmentation.channels != 1) throw ParseError("recorder: segmentation must be I32 x 1");
      write_raw(dir_ / "frames" / (stem + ".seg.i32"), f.segmentation);
    }
  }
  std::ofstream idx(dir_ / "index.jsonl", std::ios::app);
  idx << observation_to_json(o).dump() << "\n";
  if (!idx) throw Error("recorder: cannot append to " + (dir_ / "index.jsonl").string());
  ++written_;
}

Replayer::Replayer(fs::path dir) : dir_(std::move(dir)) {
  std::ifstream in(dir_ / "index.jsonl");
  if (!in) throw NotFoundError("replayer: no recording in " + dir_.string() + " (index.jsonl missing)");
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      index_.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      throw ParseError("replayer: index.jsonl line " + std::to_string(n) + ": " + e.what());
    }
  }
}

Observation Replayer::read(std::size_t i) const {
  if (i >= index_.size()) throw LogicError("replayer: frame " + std::to_string(i) + " of " + std::to_string(index_.size()));
  const auto& j = index_[i];
  try {
    Observation o;
    o.frame_id = j.at("frame_id").get<std::uint64_t>();
    o.time = j.at("time").get<double>();
    o.extra = j.value("extra", nlohmann::json::object());
    for (const auto& e : j.at("entities")) {
      EntityState s{e.at("kind"), e.at("name"), e.at("eid"), vec(e.at("position")), e.at("yaw"), e.at("pitch"), std::nullopt};
      if (e.contains("look_target")) s.look_target = vec(e["look_target"]);
      o.entities.push_back(s);
    }
    for (const auto& v : j.at("voxel_changes"))
      o.voxel_changes.push_back({Eigen::Vector3i(v["cell"][0], v["cell"][1], v["cell"][2]), v["before"], v["after"], v["cause"]});
    if (j.contains("self")) {
      const auto& s = j["self"];
      o.self = SelfState{vec(s["position"]), s["yaw"], s["pitch"], s["pan"], s["tilt"], s["holding"]};
    }
    if (j.contains("rgbd")) {
      const auto& r = j["rgbd"];
      RgbdFrame f;
      const auto& k = r["intrinsics"];
      f.intrinsics = {k["fx"], k["fy"], k["cx"], k["cy"], k["width"], k["height"]};
      Eigen::Matrix4d m;
      for (int a = 0; a < 16; ++a) m(a / 4, a % 4) = r["world_from_camera"][a].get<double>();
      f.world_from_camera.matrix() = m;
      std::string stem = std::to_string(o.frame_id);
      if (!r["rgb"].is_null()) f.rgb = detail::read_image((dir_ / "frames" / (stem + ".rgb.png")).string());
      if (!r["depth"].is_null()) f.depth = read_raw(dir_ / "frames" / (stem + ".depth.f32"), r["depth"][0], r["depth"][1], PixelType::kF32);
      if (!r["segmentation"].is_null())
        f.segmentation = read_raw(dir_ / "frames" / (stem + ".seg.i32"), r["segmentation"][0], r["segmentation"][1], PixelType::kI32);
      o.rgbd = std::move(f);
    }
    return o;
  } catch (const nlohmann::json::exception& e) {
    throw ParseError("replayer: frame " + std::to_string(i) + " of " + dir_.string() + ": " + e.what());
  }
}

void Replayer::run(const std::vector<PerceptionModule*>& modules,
                   const std::function<void(const Observation&, const PerceptionOutput&)>& on_output) const {
  for (std::size_t i = 0; i < size(); ++i) {
    Observation o = read(i);
    PerceptionContext ctx{o, nullptr, o.time, i};
    for (auto* m : modules) {
      if (!m->due(i)) continue;
      auto r = m->perceive(ctx);
      if (!r) throw ComponentError(m->name(), r.error().message);
      on_output(o, r.value());
    }
  }
}

}  // namespace droidlet::perception
