// Core types: AgentContext (what hooks receive), Chat, Observation, and images as numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <cstring>

#include "common.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/core/types.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/memory.hpp"

namespace droidlet::python {

namespace {

py::dtype dtype_of(PixelType type) {
  switch (type) {
    case PixelType::kU8: return py::dtype::of<std::uint8_t>();
    case PixelType::kU16: return py::dtype::of<std::uint16_t>();
    case PixelType::kI32: return py::dtype::of<std::int32_t>();
    case PixelType::kF32: return py::dtype::of<float>();
  }
  return py::dtype::of<std::uint8_t>();
}

}  // namespace

/// An image as a numpy array of shape (height, width[, channels]) sharing the pixels (no copy):
/// the array's base owns a copy of the image's shared_ptr, so the pixels outlive the agent step.
py::object image_to_numpy(const Image& image) {
  if (image.empty()) return py::none();
  auto* owner = new std::shared_ptr<std::vector<std::uint8_t>>(image.data);
  py::capsule base(owner, [](void* p) { delete static_cast<std::shared_ptr<std::vector<std::uint8_t>>*>(p); });
  const auto elem = static_cast<py::ssize_t>(pixel_type_size(image.type));
  std::vector<py::ssize_t> shape{image.height, image.width};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(image.stride()), elem * image.channels};
  if (image.channels > 1) {
    shape.push_back(image.channels);
    strides.push_back(elem);
  }
  py::array out(dtype_of(image.type), shape, strides, image.data->data(), base);
  // The pixels are shared with C++ readers: hand Python a read-only view.
  py::detail::array_proxy(out.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return std::move(out);
}

/// A numpy array (H x W or H x W x C of uint8, uint16, int32 or float32) as an Image (copied).
Image image_from_numpy(const py::array& array) {
  PixelType type;
  if (array.dtype().is(py::dtype::of<std::uint8_t>())) type = PixelType::kU8;
  else if (array.dtype().is(py::dtype::of<std::uint16_t>())) type = PixelType::kU16;
  else if (array.dtype().is(py::dtype::of<std::int32_t>())) type = PixelType::kI32;
  else if (array.dtype().is(py::dtype::of<float>())) type = PixelType::kF32;
  else throw ConfigError("image", "unsupported dtype " + std::string(py::str(array.dtype())) +
                                      "; use uint8, uint16, int32 or float32");
  if (array.ndim() != 2 && array.ndim() != 3)
    throw ConfigError("image", "expected a 2-D or 3-D array, got " + std::to_string(array.ndim()) + " dimensions");
  auto c = py::array::ensure(array, py::array::c_style);
  int h = static_cast<int>(c.shape(0)), w = static_cast<int>(c.shape(1));
  int ch = c.ndim() == 3 ? static_cast<int>(c.shape(2)) : 1;
  Image img = Image::make(w, h, ch, type);
  std::memcpy(img.data->data(), c.data(), img.data->size());
  return img;
}

void init_core(py::module_& m) {
  py::class_<Chat>(m, "Chat", "A line of chat")
      .def(py::init([](std::string speaker, std::string text) {
             Chat c;
             c.speaker = std::move(speaker);
             c.text = std::move(text);
             return c;
           }),
           py::arg("speaker"), py::arg("text"))
      .def_readwrite("speaker", &Chat::speaker)
      .def_readwrite("text", &Chat::text)
      .def_readonly("time", &Chat::time)
      .def_readonly("step", &Chat::step)
      .def("__repr__", [](const Chat& c) { return "<Chat " + c.speaker + ": " + c.text + ">"; });

  py::class_<SelfState>(m, "SelfState", "The agent's own pose")
      .def(py::init<>())
      .def_readwrite("position", &SelfState::position)
      .def_readwrite("yaw", &SelfState::yaw)
      .def_readwrite("pitch", &SelfState::pitch)
      .def_readwrite("pan", &SelfState::pan)
      .def_readwrite("tilt", &SelfState::tilt)
      .def_readwrite("holding", &SelfState::holding);

  py::class_<CameraIntrinsics>(m, "CameraIntrinsics", "Pinhole intrinsics in pixels")
      .def(py::init([](double fx, double fy, double cx, double cy, int width, int height) {
             return CameraIntrinsics{fx, fy, cx, cy, width, height};
           }),
           py::arg("fx") = 0.0, py::arg("fy") = 0.0, py::arg("cx") = 0.0, py::arg("cy") = 0.0, py::arg("width") = 0,
           py::arg("height") = 0)
      .def_readwrite("fx", &CameraIntrinsics::fx)
      .def_readwrite("fy", &CameraIntrinsics::fy)
      .def_readwrite("cx", &CameraIntrinsics::cx)
      .def_readwrite("cy", &CameraIntrinsics::cy)
      .def_readwrite("width", &CameraIntrinsics::width)
      .def_readwrite("height", &CameraIntrinsics::height);

  // Images as in Observation: read-only numpy views without copies; assigning copies.
  py::class_<RgbdFrame>(m, "RgbdFrame", "One camera frame: RGB, metric depth, instance ids, intrinsics, pose")
      .def(py::init([](const py::object& rgb, const py::object& depth) {
             RgbdFrame f;
             if (!rgb.is_none()) f.rgb = image_from_numpy(rgb.cast<py::array>());
             if (!depth.is_none()) f.depth = image_from_numpy(depth.cast<py::array>());
             return f;
           }),
           py::arg("rgb") = py::none(), py::arg("depth") = py::none())
      .def_property(
          "rgb", [](const RgbdFrame& f) { return image_to_numpy(f.rgb); },
          [](RgbdFrame& f, const py::array& a) { f.rgb = image_from_numpy(a); }, "H x W x 3 uint8, or None")
      .def_property(
          "depth", [](const RgbdFrame& f) { return image_to_numpy(f.depth); },
          [](RgbdFrame& f, const py::array& a) { f.depth = image_from_numpy(a); }, "H x W float32 metres, or None")
      .def_property(
          "segmentation", [](const RgbdFrame& f) { return image_to_numpy(f.segmentation); },
          [](RgbdFrame& f, const py::array& a) { f.segmentation = image_from_numpy(a); },
          "H x W int32 instance ids, or None")
      .def_readwrite("intrinsics", &RgbdFrame::intrinsics)
      .def_property(
          "world_from_camera", [](const RgbdFrame& f) { return Eigen::Matrix4d(f.world_from_camera.matrix()); },
          [](RgbdFrame& f, const Eigen::Matrix4d& m4) { f.world_from_camera.matrix() = m4; },
          "4 x 4 camera pose in the world (camera x right, y down, z forward)");

  py::class_<Observation>(m, "Observation", "What the body sensed this step")
      .def(py::init<>())
      .def_readwrite("frame_id", &Observation::frame_id)
      .def_readwrite("time", &Observation::time)
      .def_readwrite("self", &Observation::self)
      .def_property(
          "extra", [](const Observation& o) { return from_json(o.extra); },
          [](Observation& o, const py::object& v) { o.extra = to_json(v, "extra"); })
      .def_property_readonly("has_rgbd", [](const Observation& o) { return o.rgbd.has_value(); })
      .def_property(
          "rgbd", [](const Observation& o) { return o.rgbd; },
          [](Observation& o, std::optional<RgbdFrame> f) { o.rgbd = std::move(f); }, "The camera frame (a copy sharing pixels), or None")
      .def_property(
          "rgb", [](const Observation& o) { return o.rgbd ? image_to_numpy(o.rgbd->rgb) : py::none(); },
          [](Observation& o, const py::array& a) {
            if (!o.rgbd) o.rgbd.emplace();
            o.rgbd->rgb = image_from_numpy(a);
          },
          "RGB image, H x W x 3 uint8 (read-only view without copy), or None")
      .def_property(
          "depth", [](const Observation& o) { return o.rgbd ? image_to_numpy(o.rgbd->depth) : py::none(); },
          [](Observation& o, const py::array& a) {
            if (!o.rgbd) o.rgbd.emplace();
            o.rgbd->depth = image_from_numpy(a);
          },
          "Depth in metres, H x W float32 (read-only view without copy), or None");

  // Hooks get the context by reference: valid only during the hook call.
  py::class_<AgentContext>(m, "AgentContext", "What a hook can reach: memory, scheduler, clock")
      .def_property_readonly("step", &AgentContext::step)
      .def_property_readonly("now", &AgentContext::now)
      .def_property_readonly("has_memory", &AgentContext::has_memory)
      .def_property_readonly(
          "memory", [](const AgentContext& c) { return &c.memory(); }, py::return_value_policy::reference)
      .def_property_readonly("has_mover", &AgentContext::has_mover)
      .def_property_readonly(
          "mover", [](const AgentContext& c) { return &c.mover(); }, py::return_value_policy::reference,
          "The body (facets through mover.base(), .camera(), .arm(), .voxel())")
      .def("say", &AgentContext::say, py::arg("text"))
      .def("report_error", &AgentContext::report_error, py::arg("component"), py::arg("message"));
}

}  // namespace droidlet::python
