// `droidlet perception-worker --module TYPE`: a registered perception module in its own process
// (another machine, a GPU box), on the frames an agent's transport/remote_perception module sends
// over DDS; each frame's output goes back as one JSON String, or the reason it failed.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/perception/tracking.hpp"
#include "droidlet/transport/remote_body.hpp"
#include "droidlet/transport/remote_perception.hpp"
#include "droidlet/transport/transport.hpp"

namespace droidlet::cli {

int cmd_perception_worker(const std::vector<std::string>& args);
extern const char* const kPerceptionWorkerUsage;

const char* const kPerceptionWorkerUsage =
    "usage: droidlet perception-worker --module TYPE [--config JSON] [--id ID] [--domain N] "
    "[--peer HOST]...\n"
    "                                  [--max-frames N] [--max-seconds S]\n"
    "  runs the perception module TYPE (`droidlet components` lists them; e.g. "
    "perception/colour_blobs)\n"
    "  on the frames of an agent's transport/remote_perception module whose `module` is ID "
    "(default\n"
    "  remote): topics droidlet/perception/ID/{color,depth,segmentation,meta} in, .../result "
    "out.\n";

namespace {

namespace msg = transport::msg;

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

// A wire image as the library's image (copied: the message buffer is reused for the next frame).
Image to_image(const msg::Image& m, const char* topic) {
  int channels = 0;
  PixelType type = PixelType::kU8;
  if (m.encoding == "rgb8")
    channels = 3;
  else if (m.encoding == "32FC1")
    channels = 1, type = PixelType::kF32;
  else if (m.encoding == "32SC1")
    channels = 1, type = PixelType::kI32;
  else
    throw ParseError(std::string(topic) + ": encoding '" + m.encoding +
                     "' (rgb8, 32FC1 or 32SC1 expected)");
  if (m.width == 0 || m.height == 0 || m.width > 8192 || m.height > 8192)
    throw ParseError(std::string(topic) + ": bad image size");
  Image im = Image::make(static_cast<int>(m.width), static_cast<int>(m.height), channels, type);
  if (m.step != im.stride() || m.data.size() != im.stride() * m.height)
    throw ParseError(std::string(topic) + ": step " + std::to_string(m.step) + " and " +
                     std::to_string(m.data.size()) + " bytes do not fit " +
                     std::to_string(m.width) + "x" + std::to_string(m.height) + " " + m.encoding);
  std::copy(m.data.begin(), m.data.end(), im.data->begin());
  return im;
}

}  // namespace

int cmd_perception_worker(const std::vector<std::string>& args) {
  std::string type, id = "remote";
  nlohmann::json config = nlohmann::json::object();
  transport::ParticipantConfig pc;
  std::vector<std::string> peers;
  long max_frames = 0;
  double max_seconds = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&] { return flag_value(args, i, ""); };
    try {
      if (a == "--help" || a == "-h") {
        std::fputs(kPerceptionWorkerUsage, stdout);
        return 0;
      } else if (a == "--module")
        type = value();
      else if (a == "--id")
        id = value();
      else if (a == "--config") {
        config = nlohmann::json::parse(value(), nullptr, false);
        if (!config.is_object())
          return usage_error("perception-worker: --config must be a JSON object");
      } else if (a == "--domain")
        pc.domain = std::stoi(value());
      else if (a == "--peer")
        peers.push_back(value());
      else if (a == "--max-frames")
        max_frames = std::stol(value());
      else if (a == "--max-seconds")
        max_seconds = std::stod(value());
      else
        return usage_error("perception-worker: unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      return usage_error("perception-worker: " + a + " needs a number");
    }
  }
  if (type.empty())
    return usage_error(
        "perception-worker: --module TYPE is required (droidlet components lists the types)");
  if (pc.domain < 0 || pc.domain > 232)
    return usage_error("perception-worker: --domain must be 0..232");
  if (!peers.empty()) pc.peers = peers;
  std::unique_ptr<perception::PerceptionModule> module;
  const ComponentRegistry registry = full_registry();
  try {
    transport::perception_topic(id, "result");
    ComponentArgs ca;
    ca.name = "worker";
    ca.registry = &registry;
    ca.logger = Logger("perception-worker");
    module = perception::make_inner_module({{"type", type}, {"config", config}}, ca, "module");
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "droidlet perception-worker: %s\n", e.what());
    return 2;
  }
  transport::Participant participant(pc);
  transport::Subscriber<msg::String> meta_in(participant, transport::perception_topic(id, "meta"));
  transport::Subscriber<msg::Image> color_in(participant, transport::perception_topic(id, "color"));
  transport::Subscriber<msg::Image> depth_in(participant, transport::perception_topic(id, "depth"));
  transport::Subscriber<msg::Image> seg_in(participant,
                                           transport::perception_topic(id, "segmentation"));
  transport::Publisher<msg::String> result_out(participant,
                                               transport::perception_topic(id, "result"));
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::fprintf(stderr, "droidlet perception-worker: %s as '%s' on DDS domain %d\n", type.c_str(),
               id.c_str(), pc.domain);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  msg::String meta_msg;
  msg::Image color_msg, depth_msg, seg_msg;  // reused
  long frames = 0;
  // The image of frame `fid` on `sub`: older ones are skipped, a newer one means it was lost.
  auto image_of = [&](transport::Subscriber<msg::Image>& sub, msg::Image& m, const std::string& fid,
                      const char* topic) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    if (m.header.frame_id == fid) return;  // taken while looking for an earlier frame
    while (std::chrono::steady_clock::now() < deadline) {
      if (!sub.take(m)) {
        sub.wait(0.05);
        continue;
      }
      if (m.header.frame_id == fid) return;
      if (std::stoull(m.header.frame_id) > std::stoull(fid)) break;
    }
    throw ParseError(std::string(topic) + ": frame " + fid + " did not arrive");
  };
  while (!g_stop && (max_seconds <= 0 || elapsed() < max_seconds) &&
         (max_frames <= 0 || frames < max_frames)) {
    if (!meta_in.wait(0.1) || !meta_in.take(meta_msg)) continue;
    nlohmann::json reply;
    std::uint64_t fid = 0;
    try {
      const auto meta = nlohmann::json::parse(meta_msg.data);
      fid = meta.at("frame_id").get<std::uint64_t>();
      reply["frame_id"] = fid;
      Observation obs = transport::observation_from_json(meta.at("observation"));
      RgbdFrame f;
      const std::string sfid = std::to_string(fid);
      image_of(color_in, color_msg, sfid, "color");
      f.rgb = to_image(color_msg, "color");
      if (meta.at("depth").get<bool>()) {
        image_of(depth_in, depth_msg, sfid, "depth");
        f.depth = to_image(depth_msg, "depth");
      }
      if (meta.at("segmentation").get<bool>()) {
        image_of(seg_in, seg_msg, sfid, "segmentation");
        f.segmentation = to_image(seg_msg, "segmentation");
      }
      const auto& k = meta.at("intrinsics");
      f.intrinsics = {transport::wire_double(k.at(0), "intrinsics[0]"),
                      transport::wire_double(k.at(1), "intrinsics[1]"),
                      transport::wire_double(k.at(2), "intrinsics[2]"),
                      transport::wire_double(k.at(3), "intrinsics[3]"),
                      k.at(4).get<int>(),
                      k.at(5).get<int>()};
      const auto& w = meta.at("world_from_camera");
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          f.world_from_camera.matrix()(r, c) = transport::wire_double(
              w.at(static_cast<std::size_t>(r * 4 + c)), "world_from_camera");
      obs.rgbd = std::move(f);
      perception::PerceptionContext ctx{obs, nullptr,
                                        transport::wire_double(meta.at("time"), "time"),
                                        meta.at("step").get<std::uint64_t>()};
      auto out = module->perceive(ctx);
      if (!out.ok()) {
        reply["error"] = out.error().message;
      } else {
        out->frame_id = fid;
        out->source = module->name();
        reply = transport::perception_output_to_json(*out);
      }
    } catch (
        const std::exception& e) {  // a bad frame is answered with the reason; the worker goes on
      reply = {{"frame_id", fid}, {"error", e.what()}};
    }
    msg::String s;
    s.data = reply.dump();
    result_out.write(s);
    ++frames;
  }
  std::fprintf(stderr, "droidlet perception-worker: %ld frames\n", frames);
  return 0;
}

}  // namespace droidlet::cli
