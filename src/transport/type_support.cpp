// Conversions between the C++ messages and the C samples idlc generates from idl/ros2.idl.
#include "transport/type_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace droidlet::transport {

msg::Time msg::Time::from_seconds(double s) noexcept {
  if (!(s > 0)) return {};
  double whole = 0;
  double frac = std::modf(s, &whole);
  Time t;
  t.sec = static_cast<std::int32_t>(whole);
  t.nanosec = static_cast<std::uint32_t>(std::min(999999999.0, std::round(frac * 1e9)));
  return t;
}

namespace detail {
namespace {

char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }
void copy_string(const char* from, std::string& to) {
  if (from) to.assign(from);
  else to.clear();
}

template <class Seq, class V>
void borrow_seq(Seq& seq, const std::vector<V>& v) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(v.size());
  seq._buffer = const_cast<V*>(v.data());
  seq._release = false;
}
template <class Seq, class V>
void copy_seq(const Seq& seq, std::vector<V>& v) {
  if (seq._length == 0 || !seq._buffer) {
    v.clear();
    return;
  }
  v.assign(seq._buffer, seq._buffer + seq._length);
}

// --- the building blocks -------------------------------------------------------------------

void to_c(const msg::Time& m, builtin_interfaces_msg_dds__Time_& c) {
  c.sec = m.sec;
  c.nanosec = m.nanosec;
}
void from_c(const builtin_interfaces_msg_dds__Time_& c, msg::Time& m) {
  m.sec = c.sec;
  m.nanosec = c.nanosec;
}
void to_c(const msg::Header& m, std_msgs_msg_dds__Header_& c) {
  to_c(m.stamp, c.stamp);
  c.frame_id = borrow(m.frame_id);
}
void from_c(const std_msgs_msg_dds__Header_& c, msg::Header& m) {
  from_c(c.stamp, m.stamp);
  copy_string(c.frame_id, m.frame_id);
}
template <class C, class M>
void xyz_to_c(const M& m, C& c) {
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
}
template <class C, class M>
void xyz_from_c(const C& c, M& m) {
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
}
void to_c(const msg::Quaternion& m, geometry_msgs_msg_dds__Quaternion_& c) {
  c.x = m.x;
  c.y = m.y;
  c.z = m.z;
  c.w = m.w;
}
void from_c(const geometry_msgs_msg_dds__Quaternion_& c, msg::Quaternion& m) {
  m.x = c.x;
  m.y = c.y;
  m.z = c.z;
  m.w = c.w;
}
void to_c(const msg::Twist& m, geometry_msgs_msg_dds__Twist_& c) {
  xyz_to_c(m.linear, c.linear);
  xyz_to_c(m.angular, c.angular);
}
void from_c(const geometry_msgs_msg_dds__Twist_& c, msg::Twist& m) {
  xyz_from_c(c.linear, m.linear);
  xyz_from_c(c.angular, m.angular);
}
void to_c(const msg::Transform& m, geometry_msgs_msg_dds__Transform_& c) {
  xyz_to_c(m.translation, c.translation);
  to_c(m.rotation, c.rotation);
}
void from_c(const geometry_msgs_msg_dds__Transform_& c, msg::Transform& m) {
  xyz_from_c(c.translation, m.translation);
  from_c(c.rotation, m.rotation);
}
void to_c(const msg::TransformStamped& m, geometry_msgs_msg_dds__TransformStamped_& c) {
  to_c(m.header, c.header);
  c.child_frame_id = borrow(m.child_frame_id);
  to_c(m.transform, c.transform);
}
void from_c(const geometry_msgs_msg_dds__TransformStamped_& c, msg::TransformStamped& m) {
  from_c(c.header, m.header);
  copy_string(c.child_frame_id, m.child_frame_id);
  from_c(c.transform, m.transform);
}

// --- one pair of functions per top-level message ---------------------------------------------

template <class M, class C>
struct Convert;

template <>
struct Convert<msg::String, std_msgs_msg_dds__String_> {
  static void to(const msg::String& m, std_msgs_msg_dds__String_& c, Scratch&) { c.data = borrow(m.data); }
  static void from(const std_msgs_msg_dds__String_& c, msg::String& m) { copy_string(c.data, m.data); }
};
template <>
struct Convert<msg::Twist, geometry_msgs_msg_dds__Twist_> {
  static void to(const msg::Twist& m, geometry_msgs_msg_dds__Twist_& c, Scratch&) { to_c(m, c); }
  static void from(const geometry_msgs_msg_dds__Twist_& c, msg::Twist& m) { from_c(c, m); }
};
template <>
struct Convert<msg::Vector3, geometry_msgs_msg_dds__Vector3_> {
  static void to(const msg::Vector3& m, geometry_msgs_msg_dds__Vector3_& c, Scratch&) { xyz_to_c(m, c); }
  static void from(const geometry_msgs_msg_dds__Vector3_& c, msg::Vector3& m) { xyz_from_c(c, m); }
};
template <>
struct Convert<msg::TransformStamped, geometry_msgs_msg_dds__TransformStamped_> {
  static void to(const msg::TransformStamped& m, geometry_msgs_msg_dds__TransformStamped_& c, Scratch&) { to_c(m, c); }
  static void from(const geometry_msgs_msg_dds__TransformStamped_& c, msg::TransformStamped& m) { from_c(c, m); }
};
template <>
struct Convert<msg::Odometry, nav_msgs_msg_dds__Odometry_> {
  static void to(const msg::Odometry& m, nav_msgs_msg_dds__Odometry_& c, Scratch&) {
    to_c(m.header, c.header);
    c.child_frame_id = borrow(m.child_frame_id);
    xyz_to_c(m.pose.pose.position, c.pose.pose.position);
    to_c(m.pose.pose.orientation, c.pose.pose.orientation);
    std::copy(m.pose.covariance.begin(), m.pose.covariance.end(), c.pose.covariance);
    to_c(m.twist.twist, c.twist.twist);
    std::copy(m.twist.covariance.begin(), m.twist.covariance.end(), c.twist.covariance);
  }
  static void from(const nav_msgs_msg_dds__Odometry_& c, msg::Odometry& m) {
    from_c(c.header, m.header);
    copy_string(c.child_frame_id, m.child_frame_id);
    xyz_from_c(c.pose.pose.position, m.pose.pose.position);
    from_c(c.pose.pose.orientation, m.pose.pose.orientation);
    std::copy(c.pose.covariance, c.pose.covariance + 36, m.pose.covariance.begin());
    from_c(c.twist.twist, m.twist.twist);
    std::copy(c.twist.covariance, c.twist.covariance + 36, m.twist.covariance.begin());
  }
};
template <>
struct Convert<msg::Image, sensor_msgs_msg_dds__Image_> {
  static void to(const msg::Image& m, sensor_msgs_msg_dds__Image_& c, Scratch&) {
    to_c(m.header, c.header);
    c.height = m.height;
    c.width = m.width;
    c.encoding = borrow(m.encoding);
    c.is_bigendian = m.is_bigendian;
    c.step = m.step;
    borrow_seq(c.data, m.data);
  }
  static void from(const sensor_msgs_msg_dds__Image_& c, msg::Image& m) {
    from_c(c.header, m.header);
    m.height = c.height;
    m.width = c.width;
    copy_string(c.encoding, m.encoding);
    m.is_bigendian = c.is_bigendian;
    m.step = c.step;
    copy_seq(c.data, m.data);
  }
};
template <>
struct Convert<msg::CameraInfo, sensor_msgs_msg_dds__CameraInfo_> {
  static void to(const msg::CameraInfo& m, sensor_msgs_msg_dds__CameraInfo_& c, Scratch&) {
    to_c(m.header, c.header);
    c.height = m.height;
    c.width = m.width;
    c.distortion_model = borrow(m.distortion_model);
    borrow_seq(c.d, m.d);
    std::copy(m.k.begin(), m.k.end(), c.k);
    std::copy(m.r.begin(), m.r.end(), c.r);
    std::copy(m.p.begin(), m.p.end(), c.p);
    c.binning_x = m.binning_x;
    c.binning_y = m.binning_y;
    c.roi.x_offset = m.roi.x_offset;
    c.roi.y_offset = m.roi.y_offset;
    c.roi.height = m.roi.height;
    c.roi.width = m.roi.width;
    c.roi.do_rectify = m.roi.do_rectify;
  }
  static void from(const sensor_msgs_msg_dds__CameraInfo_& c, msg::CameraInfo& m) {
    from_c(c.header, m.header);
    m.height = c.height;
    m.width = c.width;
    copy_string(c.distortion_model, m.distortion_model);
    copy_seq(c.d, m.d);
    std::copy(c.k, c.k + 9, m.k.begin());
    std::copy(c.r, c.r + 9, m.r.begin());
    std::copy(c.p, c.p + 12, m.p.begin());
    m.binning_x = c.binning_x;
    m.binning_y = c.binning_y;
    m.roi.x_offset = c.roi.x_offset;
    m.roi.y_offset = c.roi.y_offset;
    m.roi.height = c.roi.height;
    m.roi.width = c.roi.width;
    m.roi.do_rectify = c.roi.do_rectify;
  }
};
template <>
struct Convert<msg::JointState, sensor_msgs_msg_dds__JointState_> {
  static void to(const msg::JointState& m, sensor_msgs_msg_dds__JointState_& c, Scratch& s) {
    to_c(m.header, c.header);
    s.strings.clear();
    for (const auto& n : m.name) s.strings.push_back(borrow(n));
    borrow_seq(c.name, s.strings);
    borrow_seq(c.position, m.position);
    borrow_seq(c.velocity, m.velocity);
    borrow_seq(c.effort, m.effort);
  }
  static void from(const sensor_msgs_msg_dds__JointState_& c, msg::JointState& m) {
    from_c(c.header, m.header);
    m.name.resize(c.name._buffer ? c.name._length : 0);
    for (std::size_t i = 0; i < m.name.size(); ++i) copy_string(c.name._buffer[i], m.name[i]);
    copy_seq(c.position, m.position);
    copy_seq(c.velocity, m.velocity);
    copy_seq(c.effort, m.effort);
  }
};
template <>
struct Convert<msg::TFMessage, tf2_msgs_msg_dds__TFMessage_> {
  static void to(const msg::TFMessage& m, tf2_msgs_msg_dds__TFMessage_& c, Scratch& s) {
    s.transforms.assign(m.transforms.size(), geometry_msgs_msg_dds__TransformStamped_{});
    for (std::size_t i = 0; i < m.transforms.size(); ++i) to_c(m.transforms[i], s.transforms[i]);
    borrow_seq(c.transforms, s.transforms);
  }
  static void from(const tf2_msgs_msg_dds__TFMessage_& c, msg::TFMessage& m) {
    m.transforms.resize(c.transforms._buffer ? c.transforms._length : 0);
    for (std::size_t i = 0; i < m.transforms.size(); ++i) from_c(c.transforms._buffer[i], m.transforms[i]);
  }
};
template <>
struct Convert<msg::Step, droidlet_msgs_msg_dds__Step_> {
  static void to(const msg::Step& m, droidlet_msgs_msg_dds__Step_& c, Scratch&) {
    c.seq = m.seq;
    c.dt = m.dt;
    c.command = borrow(m.command);
  }
  static void from(const droidlet_msgs_msg_dds__Step_& c, msg::Step& m) {
    m.seq = c.seq;
    m.dt = c.dt;
    copy_string(c.command, m.command);
  }
};
template <>
struct Convert<msg::StepDone, droidlet_msgs_msg_dds__StepDone_> {
  static void to(const msg::StepDone& m, droidlet_msgs_msg_dds__StepDone_& c, Scratch&) {
    c.seq = m.seq;
    c.time = m.time;
    c.status = borrow(m.status);
  }
  static void from(const droidlet_msgs_msg_dds__StepDone_& c, msg::StepDone& m) {
    m.seq = c.seq;
    m.time = c.time;
    copy_string(c.status, m.status);
  }
};

template <class M, class C>
TypeSupport make_support(const dds_topic_descriptor_t& descriptor) {
  return TypeSupport{
      &descriptor,
      [](const void* cpp, void* c, Scratch& s) {
        Convert<M, C>::to(*static_cast<const M*>(cpp), *static_cast<C*>(c), s);
      },
      [](const void* c, void* cpp) { Convert<M, C>::from(*static_cast<const C*>(c), *static_cast<M*>(cpp)); }};
}

}  // namespace

#define DROIDLET_TYPE_SUPPORT(M, C)                                          \
  template <>                                                                \
  const TypeSupport& type_support<M>() {                                     \
    static const TypeSupport kSupport = make_support<M, C>(C##_desc);        \
    return kSupport;                                                         \
  }

DROIDLET_TYPE_SUPPORT(msg::String, std_msgs_msg_dds__String_)
DROIDLET_TYPE_SUPPORT(msg::Vector3, geometry_msgs_msg_dds__Vector3_)
DROIDLET_TYPE_SUPPORT(msg::Twist, geometry_msgs_msg_dds__Twist_)
DROIDLET_TYPE_SUPPORT(msg::TransformStamped, geometry_msgs_msg_dds__TransformStamped_)
DROIDLET_TYPE_SUPPORT(msg::Odometry, nav_msgs_msg_dds__Odometry_)
DROIDLET_TYPE_SUPPORT(msg::Image, sensor_msgs_msg_dds__Image_)
DROIDLET_TYPE_SUPPORT(msg::CameraInfo, sensor_msgs_msg_dds__CameraInfo_)
DROIDLET_TYPE_SUPPORT(msg::JointState, sensor_msgs_msg_dds__JointState_)
DROIDLET_TYPE_SUPPORT(msg::TFMessage, tf2_msgs_msg_dds__TFMessage_)
DROIDLET_TYPE_SUPPORT(msg::Step, droidlet_msgs_msg_dds__Step_)
DROIDLET_TYPE_SUPPORT(msg::StepDone, droidlet_msgs_msg_dds__StepDone_)

#undef DROIDLET_TYPE_SUPPORT

}  // namespace detail
}  // namespace droidlet::transport
