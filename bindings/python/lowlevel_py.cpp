// LowLevelMover subclassable from Python, with the C++ facets (base, camera, arm, voxel
// actuator) under their C++ names: a Python body defines on_observe / on_say / on_stop / on_poll
// and the facet methods it has (turn, look_at, grasp, place_block, ...); C++ tasks calling
// mover.base()->turn() reach the Python method. Python can also call the facets of any body
// (C++ or Python) through mover.base() etc.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <array>
#include <optional>

#include "common.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/observation.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"

namespace droidlet::python {

Image image_from_numpy(const py::array& array);

namespace {

using lowlevel::ArmFacet;
using lowlevel::BaseFacet;
using lowlevel::CameraFacet;
using lowlevel::CommandState;
using lowlevel::CommandStatus;
using lowlevel::LowLevelMover;
using lowlevel::MoveHandle;
using lowlevel::MoverCapabilities;
using lowlevel::VoxelActuator;

// The methods that make a Python class have a facet. look_at and point_at are shared by two
// facets each (camera/voxel, arm/voxel), so they alone do not decide.
constexpr std::array kBaseMethods{"move_absolute", "move_relative", "turn", "base_state"};
constexpr std::array kCameraMethods{"set_pan_tilt", "pan", "tilt", "get_rgb_depth"};
constexpr std::array kArmMethods{"grasp", "drop", "holding"};
constexpr std::array kVoxelMethods{"step_to", "place_block", "remove_block", "set_look", "hold", "cell", "yaw", "pitch"};

/// A handle from what a Python command returned: a MoveHandle, a positive int, or None (the
/// body cannot do it: an invalid handle, which the calling task reports as a failure).
MoveHandle handle_from(const py::object& r, const char* method) {
  if (r.is_none()) return {};
  if (py::isinstance<MoveHandle>(r)) return r.cast<MoveHandle>();
  if (py::isinstance<py::int_>(r) && !py::isinstance<py::bool_>(r)) {
    auto id = r.cast<long long>();
    if (id < 0) throw Error(std::string("mover: ") + method + " returned a negative handle id");
    return MoveHandle{static_cast<std::uint64_t>(id)};
  }
  throw Error(std::string("mover: ") + method + " must return a droidlet.MoveHandle, an int handle id or None, got " +
              std::string(py::str(py::type::of(r).attr("__name__"))));
}

/// An RGB-D frame from what get_rgb_depth returned: None, an RgbdFrame, an Observation with a
/// frame, or an (rgb, depth) tuple of numpy arrays (depth may be None).
std::optional<RgbdFrame> frame_from(const py::object& r) {
  if (r.is_none()) return std::nullopt;
  if (py::isinstance<RgbdFrame>(r)) return r.cast<RgbdFrame>();
  if (py::isinstance<Observation>(r)) return r.cast<Observation*>()->rgbd;
  if (py::isinstance<py::tuple>(r) && py::len(r) == 2) {
    auto t = r.cast<py::tuple>();
    RgbdFrame f;
    f.rgb = image_from_numpy(t[0].cast<py::array>());
    if (!t[1].is_none()) f.depth = image_from_numpy(t[1].cast<py::array>());
    return f;
  }
  throw Error("mover: get_rgb_depth must return a droidlet.RgbdFrame, an Observation, an (rgb, depth) tuple or None, got " +
              std::string(py::str(py::type::of(r).attr("__name__"))));
}

/// Forwards the hooks and the facet methods to Python. A facet is present when the Python
/// class defines one of its own methods; a present facet's undefined method raises an Error
/// naming it (the calling task fails with that message).
class PyLowLevelMover : public LowLevelMover,
                        public BaseFacet,
                        public CameraFacet,
                        public ArmFacet,
                        public VoxelActuator {
 public:
  CommandState on_poll(MoveHandle handle) const override {
    return call_hook<LowLevelMover>(
        self(), "on_poll",
        [](const py::object& r, bool found) {
          CommandState s;
          if (!found) {
            s.status = CommandStatus::kFailed;
            s.message = "this body runs no commands";
          } else if (py::isinstance<CommandState>(r)) {
            s = r.cast<CommandState>();
          } else if (py::isinstance<py::tuple>(r) && py::len(r) == 2) {
            auto t = r.cast<py::tuple>();
            s.status = t[0].cast<CommandStatus>();
            s.message = t[1].cast<std::string>();
          } else if (!r.is_none()) {
            s.status = r.cast<CommandStatus>();
          }
          return s;
        },
        handle.id);
  }
  void on_stop() override { call_hook<LowLevelMover>(self(), "on_stop", ignore_result); }
  Observation on_observe(AgentContext& ctx) override {
    return call_hook<LowLevelMover>(
        self(), "on_observe",
        [&ctx](const py::object& r, bool found) {
          Observation o;
          if (found && !r.is_none()) {
            if (!py::isinstance<Observation>(r))
              throw Error("mover: on_observe must return a droidlet.Observation or None");
            o = r.cast<Observation>();
          }
          o.time = ctx.now();
          o.frame_id = ctx.step();
          return o;
        },
        std::ref(ctx));
  }
  void on_say(const std::string& text) override { call_hook<LowLevelMover>(self(), "on_say", ignore_result, text); }
  // Lifecycle: a Python body may define on_activate(ctx) / on_deactivate(ctx). on_shutdown is not
  // forwarded: it runs from the agent's destructor, possibly while the interpreter is going away.
  void on_activate(AgentContext& ctx) override {
    call_hook<LowLevelMover>(self(), "on_activate", ignore_result, std::ref(ctx));
  }
  void on_deactivate(AgentContext& ctx) override {
    call_hook<LowLevelMover>(self(), "on_deactivate", ignore_result, std::ref(ctx));
  }

  BaseFacet* base() override { return defines(kBaseMethods) ? this : nullptr; }
  CameraFacet* camera() override { return defines(kCameraMethods) ? this : nullptr; }
  ArmFacet* arm() override { return defines(kArmMethods) ? this : nullptr; }
  VoxelActuator* voxel() override { return defines(kVoxelMethods) ? this : nullptr; }

  // Base.
  MoveHandle move_absolute(const Pose2& target) override { return command("move_absolute", target); }
  MoveHandle move_relative(double forward, double left, double dyaw) override {
    return command("move_relative", forward, left, dyaw);
  }
  MoveHandle turn(double dyaw) override { return command("turn", dyaw); }
  Pose2 base_state() const override {
    return query("base_state", [](const py::object& r) {
      if (py::isinstance<Pose2>(r)) return r.cast<Pose2>();
      auto t = r.cast<std::array<double, 3>>();  // (x, z, yaw)
      return Pose2{t[0], t[1], t[2]};
    });
  }

  // Camera (look_at also serves the voxel facet: one Python method for both).
  MoveHandle look_at(const Eigen::Vector3d& target) override { return command("look_at", target); }
  MoveHandle set_pan_tilt(double pan, double tilt) override { return command("set_pan_tilt", pan, tilt); }
  double pan() const override { return query("pan", [](const py::object& r) { return r.cast<double>(); }); }
  double tilt() const override { return query("tilt", [](const py::object& r) { return r.cast<double>(); }); }
  std::optional<RgbdFrame> get_rgb_depth() override { return query("get_rgb_depth", frame_from, true); }

  // Arm (point_at(target) here; the voxel facet calls point_at(from_cell, to_cell)).
  MoveHandle point_at(const Eigen::Vector3d& target) override { return command("point_at", target); }
  MoveHandle grasp(const Eigen::Vector3d& target) override { return command("grasp", target); }
  MoveHandle drop() override { return command("drop"); }
  std::string holding() const override {
    return query("holding", [](const py::object& r) { return r.is_none() ? std::string() : r.cast<std::string>(); }, true);
  }

  // Voxel actuator.
  MoveHandle step_to(const Eigen::Vector3i& cell) override { return command("step_to", cell); }
  MoveHandle place_block(const Eigen::Vector3i& cell, const std::string& block) override {
    return command("place_block", cell, block);
  }
  MoveHandle remove_block(const Eigen::Vector3i& cell) override { return command("remove_block", cell); }
  MoveHandle set_look(double yaw, double pitch) override { return command("set_look", yaw, pitch); }
  MoveHandle point_at(const Eigen::Vector3i& from, const Eigen::Vector3i& to) override {
    return command("point_at", from, to);
  }
  MoveHandle hold(const std::string& item) override { return command("hold", item); }
  Eigen::Vector3i cell() const override {
    return query("cell", [](const py::object& r) { return r.cast<Eigen::Vector3i>(); });
  }
  double yaw() const override { return query("yaw", [](const py::object& r) { return r.cast<double>(); }); }
  double pitch() const override { return query("pitch", [](const py::object& r) { return r.cast<double>(); }); }

 private:
  // The pointer pybind11 registered the Python instance under.
  const LowLevelMover* self() const { return static_cast<const LowLevelMover*>(this); }

  template <std::size_t N>
  bool defines(const std::array<const char*, N>& names) const {
    py::gil_scoped_acquire gil;
    for (const char* n : names)
      if (py::get_override(self(), n)) return true;
    return false;
  }

  template <class... Args>
  MoveHandle command(const char* method, Args&&... args) {
    return call_hook<LowLevelMover>(
        self(), method,
        [method](const py::object& r, bool found) {
          if (!found) throw Error(std::string("mover: the Python body does not define ") + method);
          return handle_from(r, method);
        },
        std::forward<Args>(args)...);
  }

  // A getter; `none_ok` passes None to `conv` instead of failing.
  template <class Conv>
  auto query(const char* method, Conv conv, bool none_ok = false) const -> decltype(conv(py::object())) {
    return call_hook<LowLevelMover>(self(), method, [method, &conv, none_ok](const py::object& r, bool found) {
      if (!found) throw Error(std::string("mover: the Python body does not define ") + method);
      if (r.is_none() && !none_ok) throw Error(std::string("mover: ") + method + " returned None");
      try {
        return conv(r);
      } catch (const py::cast_error&) {
        throw Error(std::string("mover: ") + method + " returned a " +
                    std::string(py::str(py::type::of(r).attr("__name__"))) + " of the wrong type");
      }
    });
  }
};

/// A facet of a body as Python sees it: the C++ facet pointer plus a reference to the body.
template <class F>
struct FacetRef {
  F* facet = nullptr;  ///< inside the body
  py::object owner;    ///< keeps the body alive
};

/// The body's facet `get` as a FacetRef, or None.
template <class F>
py::object facet_ref(py::object self, F* (LowLevelMover::*get)()) {
  auto* m = self.cast<LowLevelMover*>();
  F* f = (m->*get)();
  if (!f) return py::none();
  return py::cast(FacetRef<F>{f, std::move(self)});
}

}  // namespace

void init_lowlevel(py::module_& m) {
  py::enum_<CommandStatus>(m, "CommandStatus", "State of a body command")
      .value("RUNNING", CommandStatus::kRunning)
      .value("SUCCEEDED", CommandStatus::kSucceeded)
      .value("FAILED", CommandStatus::kFailed)
      .value("CANCELLED", CommandStatus::kCancelled);

  py::class_<MoveHandle>(m, "MoveHandle", "Handle of an issued body command (id 0 = invalid)")
      .def(py::init([](std::uint64_t id) { return MoveHandle{id}; }), py::arg("id") = 0)
      .def_readwrite("id", &MoveHandle::id)
      .def("valid", &MoveHandle::valid)
      .def("__repr__", [](const MoveHandle& h) { return "<MoveHandle " + std::to_string(h.id) + ">"; });

  py::class_<CommandState>(m, "CommandState", "What poll() reports about a command")
      .def(py::init([](CommandStatus status, std::string message) { return CommandState{status, std::move(message)}; }),
           py::arg("status") = CommandStatus::kRunning, py::arg("message") = "")
      .def_readwrite("status", &CommandState::status)
      .def_readwrite("message", &CommandState::message)
      .def("done", &CommandState::done);

  py::class_<Pose2>(m, "Pose2", "A planar pose: x, z (metres) and yaw (radians, 0 faces +z)")
      .def(py::init([](double x, double z, double yaw) { return Pose2{x, z, yaw}; }), py::arg("x") = 0.0,
           py::arg("z") = 0.0, py::arg("yaw") = 0.0)
      .def_readwrite("x", &Pose2::x)
      .def_readwrite("z", &Pose2::z)
      .def_readwrite("yaw", &Pose2::yaw)
      .def("__repr__", [](const Pose2& p) {
        return "<Pose2 x=" + std::to_string(p.x) + " z=" + std::to_string(p.z) + " yaw=" + std::to_string(p.yaw) + ">";
      });

  py::class_<MoverCapabilities>(m, "MoverCapabilities", "Which facets a body has")
      .def_readonly("base", &MoverCapabilities::base)
      .def_readonly("camera", &MoverCapabilities::camera)
      .def_readonly("arm", &MoverCapabilities::arm)
      .def_readonly("voxel", &MoverCapabilities::voxel);

  // The facets as C++ calls through their virtuals (a Python body's facet comes back to its
  // Python methods). A handle object, not the facet pointer: pybind11 would map a pointer into a
  // Python body back to the body itself, skipping C++. The handle keeps the body alive.
  py::class_<FacetRef<BaseFacet>>(m, "BaseFacet", "Mobile base of a body (from mover.base())")
      .def("move_absolute", [](FacetRef<BaseFacet>& f, const Pose2& p) { return f.facet->move_absolute(p); }, py::arg("target"))
      .def("move_near", [](FacetRef<BaseFacet>& f, const Pose2& p, double within) { return f.facet->move_near(p, within); },
           py::arg("target"), py::arg("within") = -1.0)
      .def("move_relative", [](FacetRef<BaseFacet>& f, double fw, double l, double y) { return f.facet->move_relative(fw, l, y); },
           py::arg("forward"), py::arg("left"), py::arg("dyaw"))
      .def("turn", [](FacetRef<BaseFacet>& f, double y) { return f.facet->turn(y); }, py::arg("dyaw"))
      .def("base_state", [](FacetRef<BaseFacet>& f) { return f.facet->base_state(); });
  py::class_<FacetRef<CameraFacet>>(m, "CameraFacet", "Pan/tilt RGB-D camera of a body (from mover.camera())")
      .def("look_at", [](FacetRef<CameraFacet>& f, const Eigen::Vector3d& p) { return f.facet->look_at(p); }, py::arg("target"))
      .def("set_pan_tilt", [](FacetRef<CameraFacet>& f, double p, double t) { return f.facet->set_pan_tilt(p, t); },
           py::arg("pan"), py::arg("tilt"))
      .def("pan", [](FacetRef<CameraFacet>& f) { return f.facet->pan(); })
      .def("tilt", [](FacetRef<CameraFacet>& f) { return f.facet->tilt(); })
      .def("get_rgb_depth", [](FacetRef<CameraFacet>& f) { return f.facet->get_rgb_depth(); });
  py::class_<FacetRef<ArmFacet>>(m, "ArmFacet", "Arm and gripper of a body (from mover.arm())")
      .def("point_at", [](FacetRef<ArmFacet>& f, const Eigen::Vector3d& p) { return f.facet->point_at(p); }, py::arg("target"))
      .def("grasp", [](FacetRef<ArmFacet>& f, const Eigen::Vector3d& p) { return f.facet->grasp(p); }, py::arg("target"))
      .def("drop", [](FacetRef<ArmFacet>& f) { return f.facet->drop(); })
      .def("holding", [](FacetRef<ArmFacet>& f) { return f.facet->holding(); });
  py::class_<FacetRef<VoxelActuator>>(m, "VoxelActuator", "Voxel-world body (from mover.voxel())")
      .def("step_to", [](FacetRef<VoxelActuator>& f, const Eigen::Vector3i& c) { return f.facet->step_to(c); }, py::arg("cell"))
      .def("place_block", [](FacetRef<VoxelActuator>& f, const Eigen::Vector3i& c, const std::string& b) { return f.facet->place_block(c, b); },
           py::arg("cell"), py::arg("block"))
      .def("remove_block", [](FacetRef<VoxelActuator>& f, const Eigen::Vector3i& c) { return f.facet->remove_block(c); }, py::arg("cell"))
      .def("set_look", [](FacetRef<VoxelActuator>& f, double y, double p) { return f.facet->set_look(y, p); }, py::arg("yaw"),
           py::arg("pitch"))
      .def("look_at", [](FacetRef<VoxelActuator>& f, const Eigen::Vector3d& p) { return f.facet->look_at(p); }, py::arg("target"))
      .def("point_at", [](FacetRef<VoxelActuator>& f, const Eigen::Vector3i& a, const Eigen::Vector3i& b) { return f.facet->point_at(a, b); },
           py::arg("from_cell"), py::arg("to_cell"))
      .def("hold", [](FacetRef<VoxelActuator>& f, const std::string& i) { return f.facet->hold(i); }, py::arg("item"))
      .def("cell", [](FacetRef<VoxelActuator>& f) { return Eigen::Vector3i(f.facet->cell()); })
      .def("yaw", [](FacetRef<VoxelActuator>& f) { return f.facet->yaw(); })
      .def("pitch", [](FacetRef<VoxelActuator>& f) { return f.facet->pitch(); });

  py::class_<LowLevelMover, PyLowLevelMover, std::shared_ptr<LowLevelMover>>(
      m, "LowLevelMover",
      "The body; subclass it, define on_observe(ctx) / on_say(text) / on_poll(handle_id) / on_stop() and the facet "
      "methods it has (turn, look_at, grasp, place_block, ...)")
      .def(py::init<>())
      .def("say", &LowLevelMover::say, py::arg("text"))
      .def("stop", &LowLevelMover::stop)
      .def("poll", &LowLevelMover::poll, py::arg("handle"), "The state of a command (C++ poll -> on_poll)")
      .def(
          "poll", [](const LowLevelMover& m, std::uint64_t id) { return m.poll(MoveHandle{id}); }, py::arg("handle_id"))
      .def("capabilities", &LowLevelMover::capabilities)
      .def("base", [](py::object self) { return facet_ref(self, &LowLevelMover::base); }, "The base facet, or None")
      .def("camera", [](py::object self) { return facet_ref(self, &LowLevelMover::camera); }, "The camera facet, or None")
      .def("arm", [](py::object self) { return facet_ref(self, &LowLevelMover::arm); }, "The arm facet, or None")
      .def("voxel", [](py::object self) { return facet_ref(self, &LowLevelMover::voxel); },
           "The voxel actuator facet, or None");
}

}  // namespace droidlet::python
