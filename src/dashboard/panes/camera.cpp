// Camera pane (robot agents): every few steps a frame from the agent's camera is rendered at a
// small size, encoded as PNG (RGB and a false-colour depth), and announced with a `frame`
// message carrying what perception wrote into memory (detected objects, human poses, attention
// points; never the simulator's ground truth) and the pose; the browser fetches the images over HTTP.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <mutex>

#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/sim/renderer.hpp"
#include "droidlet/sim/robot_world.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {

struct CameraState {
  sim::Renderer renderer;
  std::uint64_t frame_id = 0;
  std::mutex depth_mutex;
  std::string depth_png;
  explicit CameraState(sim::RenderOptions o) : renderer(o) {}
};

std::string encode_png(const cv::Mat& m) {
  std::vector<unsigned char> buf;
  cv::imencode(".png", m, buf);
  return std::string(buf.begin(), buf.end());
}

// The box around `corners` in pixels, or null when the object is behind the camera or off screen.
json project_box(const RgbdFrame& f, const std::vector<Eigen::Vector3d>& corners) {
  const Eigen::Isometry3d cam_from_world = f.world_from_camera.inverse();
  const auto& k = f.intrinsics;
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& p : corners) {
    Eigen::Vector3d c = cam_from_world * p;
    if (c.z() < 0.05) return nullptr;
    double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
    x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
  }
  x0 = std::max(x0, 0.0), y0 = std::max(y0, 0.0);
  x1 = std::min(x1, static_cast<double>(k.width)), y1 = std::min(y1, static_cast<double>(k.height));
  if (x1 <= x0 || y1 <= y0) return nullptr;
  return {std::round(x0), std::round(y0), std::round(x1), std::round(y1)};
}

std::vector<Eigen::Vector3d> box_corners(const Eigen::AlignedBox3d& b) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < 8; ++i)
    out.push_back({(i & 1) ? b.max().x() : b.min().x(), (i & 2) ? b.max().y() : b.min().y(),
                   (i & 4) ? b.max().z() : b.min().z()});
  return out;
}

// The point `p` in pixels, or null when it is behind the camera or off screen.
json project_point(const RgbdFrame& f, const Eigen::Vector3d& p) {
  Eigen::Vector3d c = f.world_from_camera.inverse() * p;
  if (c.z() < 0.05) return nullptr;
  const auto& k = f.intrinsics;
  double u = k.fx * c.x() / c.z() + k.cx, v = k.fy * c.y() / c.z() + k.cy;
  if (u < 0 || v < 0 || u > k.width || v > k.height) return nullptr;
  return {std::round(u), std::round(v)};
}

// Keypoints a pose module put in memory (image coordinates of the camera's frames), recent ones only.
void add_pose_nodes(const memory::Memory& mem, double now, json& out) {
  for (auto id : mem.nodes_of_kind(memory::NodeKind::kHumanPose)) {
    auto n = mem.get_node(id);
    if (!n || n->vec.size() < 3 || now - n->updated_time > 2.0) continue;
    const auto pose = memory::HumanPoseNode::from_node(*n);
    json kp = json::array();
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (Eigen::Index r = 0; r < pose.keypoints.rows(); ++r) {
      const double x = pose.keypoints(r, 0), y = pose.keypoints(r, 1), score = pose.keypoints(r, 2);
      kp.push_back({x, y, score});
      if (score > 0.2) x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
    }
    if (x1 < x0) continue;
    out.push_back({{"id", id}, {"kind", "human_pose"}, {"label", "human_pose"}, {"box", {x0, y0, x1, y1}},
                   {"keypoints", kp}});
  }
}

// What perception wrote into memory, placed in the image: detected-object nodes (their stored
// bounds projected), human-pose nodes (their stored keypoints) and attention nodes (the attended
// point: a look, a point or a laser dot). Each entry names the memory kind that holds it; nothing
// comes from the simulator, so a person no pose module saw has no keypoints and no face here.
json detections(const memory::Memory& mem, const RgbdFrame& f, double now) {
  json out = json::array();
  for (auto id : mem.nodes_of_kind(memory::NodeKind::kDetectedObject)) {
    auto n = mem.get_node(id);
    if (!n || !n->position) continue;
    Eigen::AlignedBox3d b = n->bounds && !n->bounds->isEmpty()
                                ? *n->bounds
                                : Eigen::AlignedBox3d(*n->position - Eigen::Vector3d(0.1, 0, 0.1),
                                                      *n->position + Eigen::Vector3d(0.1, 0.2, 0.1));
    json box = project_box(f, box_corners(b));
    if (box.is_null()) continue;
    out.push_back({{"id", id}, {"kind", "detected_object"}, {"label", "detected_object: " + n->name}, {"box", box}});
  }
  add_pose_nodes(mem, now, out);
  for (auto id : mem.nodes_of_kind(memory::NodeKind::kAttention)) {
    auto n = mem.get_node(id);
    if (!n) continue;
    const auto a = memory::AttentionNode::from_node(*n);
    json point = project_point(f, a.target);
    if (point.is_null()) continue;
    std::string who;
    if (auto attender = mem.get_node(a.attender)) who = attender->name;
    out.push_back({{"id", id}, {"kind", "attention"}, {"how", a.how},
                   {"label", "attention: " + a.how + (who.empty() ? "" : " of " + who)}, {"point", point}});
  }
  return out;
}

// The depth image's false colours span 0..kDepthMaxM metres.
constexpr double kDepthMaxM = 8.0;

// False colour of a depth image (metres), the map the colour bar below shows.
cv::Mat depth_colours(const cv::Mat& metres) {
  cv::Mat d8, colour;
  metres.convertTo(d8, CV_8U, 255.0 / kDepthMaxM);
  cv::applyColorMap(d8, colour, cv::COLORMAP_VIRIDIS);
  return colour;
}

// The depth image's colour bar, near (0 m) on the left: made with the same map as the images,
// so what the page shows as the scale is what coloured the pixels.
std::string depth_scale_png() {
  cv::Mat ramp(12, 256, CV_32FC1);
  for (int c = 0; c < ramp.cols; ++c) ramp.col(c).setTo(kDepthMaxM * c / (ramp.cols - 1));
  return encode_png(depth_colours(ramp));
}

}  // namespace

void install_camera_pane(PaneContext& ctx) {
  sim::RobotWorld* world = ctx.robot_world;
  if (!world) return;
  sim::RenderOptions o;
  o.width = 320;
  o.height = 240;
  o.threads = 1;
  auto state = std::make_shared<CameraState>(o);
  DashboardServer* server = &ctx.server;
  Agent* agent = &ctx.agent;
  ctx.server.add_pump_hook([state, world, server, agent] {
    if (server->client_count() == 0) return;
    RgbdFrame f = state->renderer.render(*world);
    if (f.rgb.empty()) return;
    cv::Mat rgb(f.rgb.height, f.rgb.width, CV_8UC3, f.rgb.data->data());
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    server->set_frame_png(encode_png(bgr));
    if (!f.depth.empty()) {
      cv::Mat depth(f.depth.height, f.depth.width, CV_32FC1, f.depth.data->data());
      std::string png = encode_png(depth_colours(depth));
      std::lock_guard lock(state->depth_mutex);
      state->depth_png = std::move(png);
    }
    const auto& a = world->agent();
    json msg = {{"type", "frame"},
                {"id", ++state->frame_id},
                {"width", f.rgb.width},
                {"height", f.rgb.height},
                {"depth_scale", {{"min", 0.0}, {"max", kDepthMaxM}, {"unit", "m"}}},
                {"pose", {{"x", a.base.x}, {"z", a.base.z}, {"yaw", a.base.yaw}, {"pan", a.pan}, {"tilt", a.tilt}}},
                {"detections", agent->memory() ? detections(*agent->memory(), f, agent->now()) : json::array()}};
    server->broadcast(std::move(msg));
  }, kFrameUpdateMs);
  ctx.server.add_route("GET", "/api/frame.png", [server](const HttpRequest&) {
    std::string png = server->latest_frame_png();
    if (png.empty()) return json_response({{"error", "no frame yet"}}, 404);
    return HttpResponse{200, "image/png", std::move(png)};
  });
  ctx.server.add_route("GET", "/api/depth.png", [state](const HttpRequest&) {
    std::lock_guard lock(state->depth_mutex);
    if (state->depth_png.empty()) return json_response({{"error", "no frame yet"}}, 404);
    return HttpResponse{200, "image/png", state->depth_png};
  });
  ctx.server.add_route("GET", "/api/depth_scale.png", [scale = depth_scale_png()](const HttpRequest&) {
    return HttpResponse{200, "image/png", scale};
  });
  ctx.snapshot_part("camera", [] { return json(true); });
}

}  // namespace droidlet::dashboard
