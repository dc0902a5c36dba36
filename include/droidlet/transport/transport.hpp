#pragma once
/// @file A small typed publish/subscribe layer over DDS (Eclipse Cyclone DDS underneath, behind
/// pimpl): a Participant per process and domain, Publisher<T>/Subscriber<T> of the ROS 2-shaped
/// messages in messages.hpp, on ROS 2's topic names, so a libdroidlet process talks to ROS 2
/// nodes and to other libdroidlet processes alike. Default setup: loopback unicast only.

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "droidlet/transport/messages.hpp"

namespace droidlet {
class ConfigReader;
}

namespace droidlet::transport {

/// How a participant reaches its peers. The default stays on 127.0.0.1 with multicast off; a
/// LAN setup lists the other machines in `peers` (or turns multicast on for a trusted LAN).
struct ParticipantConfig {
  int domain = 0;  ///< DDS domain id (= ROS_DOMAIN_ID), 0..232
  std::string interface_address = "127.0.0.1";  ///< network interface to use ("" = Cyclone picks)
  bool allow_multicast = false;                  ///< SPDP/data multicast (off: unicast peers only)
  std::vector<std::string> peers = {"127.0.0.1"};///< unicast discovery peers (host or host:port)
  int max_participants = 20;     ///< participant indices probed per peer host (unicast discovery)
  std::uint32_t fragment_size = 65000;      ///< bytes per RTPS fragment (64 KB: frames in ~15 packets)
  std::uint32_t max_message_size = 65500;   ///< largest UDP payload
  std::string socket_buffer = "8MB";        ///< socket send/receive buffer requested
  double lease_duration = 10;  ///< seconds a silent participant is kept (crash detection of a whole process)
  /// Keep freed large blocks in this process (glibc malloc): Cyclone allocates every large
  /// sample afresh when it serialises or reassembles one, and a block over 128 KB given back
  /// to the kernel on free is page-faulted in again for the next frame (milliseconds a
  /// 640x480 frame pair). Process-wide once set; costs up to 64 MB of retained heap.
  bool retain_freed_memory = true;
  /// A `droidlet dds-keys` directory: DDS Security on (authentication, access control,
  /// encryption); "" = off. A secure participant only talks to participants of the same CA.
  std::string security_dir;
  std::string security_identity = "agent";  ///< whose certificate in security_dir
  /// Reads the keys above (strict: unknown keys are ConfigErrors).
  void load(ConfigReader& r);
  /// The Cyclone DDS XML configuration this stands for.
  std::string to_xml() const;
  /// The files security needs: CA, certificate, key, governance, permissions.
  std::vector<std::string> security_files() const;
};

/// Delivery guarantee.
enum class Reliability {
  kReliable,    ///< resent until acknowledged (commands, state)
  kBestEffort,  ///< newest wins, no resends (sensor streams, ROS "sensor data" profile)
};

/// Whether late joiners get the last samples.
enum class Durability { kVolatile, kTransientLocal };

/// Quality of service of one endpoint. A reliable reader does not match a best-effort writer,
/// so subscribe best-effort to ROS drivers' sensor topics.
struct Qos {
  Reliability reliability = Reliability::kReliable;  ///< delivery guarantee
  Durability durability = Durability::kVolatile;     ///< late-joiner behaviour
  int depth = 10;                                     ///< keep-last history depth
  /// Writer liveliness lease in seconds (0 = infinite): a reader notices a writer that stops
  /// (process killed, network gone) within about this time.
  double liveliness_lease = 0;
  /// ROS 2's default profile: reliable, volatile, keep last 10.
  static Qos ros_default() { return {}; }
  /// ROS 2's sensor-data profile: best effort, keep last 5.
  static Qos sensor_data() { return {Reliability::kBestEffort, Durability::kVolatile, 5, 0}; }
  /// This QoS with a liveliness lease.
  Qos with_lease(double seconds) const {
    Qos q = *this;
    q.liveliness_lease = seconds;
    return q;
  }
};

/// ROS 2's DDS name of a topic: "/cmd_vel" and "cmd_vel" → "rt/cmd_vel". Throws ParseError for
/// a name ROS would reject (empty, spaces, "//", trailing "/").
std::string ros_topic(std::string_view ros_name);

/// One DDS participant: owns discovery and the sockets. One per process and domain is enough.
class Participant {
 public:
  /// Joins `config.domain`; throws droidlet::Error saying why when Cyclone refuses the setup.
  explicit Participant(ParticipantConfig config = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  /// The configuration this participant was created with.
  const ParticipantConfig& config() const noexcept;
  /// Implementation (transport-internal).
  struct Impl;
  /// Implementation (transport-internal).
  Impl& impl() noexcept { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

namespace detail {
/// How one message type is converted to and from its DDS sample (defined per type in src/).
struct TypeSupport;
/// The type support of T; exists for every struct in messages.hpp that has a kTypeName.
template <class T>
const TypeSupport& type_support();
template <> const TypeSupport& type_support<msg::String>();            ///< std_msgs/String
template <> const TypeSupport& type_support<msg::Vector3>();           ///< geometry_msgs/Vector3
template <> const TypeSupport& type_support<msg::Twist>();             ///< geometry_msgs/Twist
template <> const TypeSupport& type_support<msg::TransformStamped>();  ///< geometry_msgs/TransformStamped
template <> const TypeSupport& type_support<msg::Odometry>();          ///< nav_msgs/Odometry
template <> const TypeSupport& type_support<msg::Image>();             ///< sensor_msgs/Image
template <> const TypeSupport& type_support<msg::CameraInfo>();        ///< sensor_msgs/CameraInfo
template <> const TypeSupport& type_support<msg::JointState>();        ///< sensor_msgs/JointState
template <> const TypeSupport& type_support<msg::TFMessage>();         ///< tf2_msgs/TFMessage
template <> const TypeSupport& type_support<msg::Step>();              ///< droidlet lock-step request
template <> const TypeSupport& type_support<msg::StepDone>();          ///< droidlet lock-step answer

/// The untyped writer behind Publisher<T>.
class WriterBase {
 public:
  /// A writer of `type` on DDS topic `dds_topic`.
  WriterBase(Participant& participant, const std::string& dds_topic, const TypeSupport& type, const Qos& qos);
  ~WriterBase();
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;
  /// Writes a C++ message of the writer's type; false when DDS refused (message in last_error()).
  bool write_message(const void* message);
  /// Matched readers right now.
  int matched_readers() const;
  /// Blocks until at least `n` readers matched or `timeout` seconds passed; true on match.
  bool wait_for_readers(int n, double timeout) const;
  /// The DDS type name registered ("geometry_msgs::msg::dds_::Twist_").
  std::string type_name() const;
  /// The DDS topic name ("rt/cmd_vel").
  const std::string& topic() const noexcept;
  /// Why the last write failed.
  const std::string& last_error() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The untyped reader behind Subscriber<T> and RawSubscriber<T>.
class ReaderBase {
 public:
  /// A reader of `type` on DDS topic `dds_topic`; its receive sample is allocated once.
  ReaderBase(Participant& participant, const std::string& dds_topic, const TypeSupport& type, const Qos& qos);
  ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;
  /// Takes the oldest sample into `message` (a C++ message of this type); false when none.
  /// `writer`, when given, gets the DDS instance handle of the writer that sent it.
  bool take_message(void* message, std::uint64_t* writer = nullptr);
  /// Takes every waiting sample and keeps only the newest in `message`; false when none.
  bool take_latest_message(void* message);
  /// Takes the oldest sample as serialized CDR (encapsulation header included).
  bool take_cdr(std::vector<std::uint8_t>& cdr);
  /// Waits up to `timeout` seconds for a sample; true when one is waiting.
  bool wait(double timeout);
  /// Writers matched and alive now.
  int alive_writers() const noexcept;
  /// Times a matched writer went away since creation; counted after on_writer_lost's callback returns.
  std::uint64_t writers_lost() const noexcept;
  /// Called (on a DDS thread) each time a writer goes away, with the number still alive.
  void on_writer_lost(std::function<void(int alive)> callback);
  /// Blocks until at least `n` writers are alive or `timeout` seconds passed.
  bool wait_for_writers(int n, double timeout) const;
  /// The DDS topic name.
  const std::string& topic() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace detail

/// Publishes messages of type T on a ROS 2 topic.
template <class T>
class Publisher {
 public:
  /// A publisher on ROS topic `ros_name` ("/cmd_vel").
  Publisher(Participant& participant, std::string_view ros_name, Qos qos = Qos::ros_default())
      : base_(participant, ros_topic(ros_name), detail::type_support<T>(), qos) {}
  /// Sends one message; false when DDS refused it (see last_error()).
  bool write(const T& message) { return base_.write_message(&message); }
  /// Readers matched now.
  int matched_readers() const { return base_.matched_readers(); }
  /// Waits up to `timeout` seconds for `n` matched readers.
  bool wait_for_readers(int n, double timeout) const { return base_.wait_for_readers(n, timeout); }
  /// The DDS type name registered.
  std::string type_name() const { return base_.type_name(); }
  /// The DDS topic name.
  const std::string& topic() const noexcept { return base_.topic(); }
  /// Why the last write failed.
  const std::string& last_error() const noexcept { return base_.last_error(); }

 private:
  detail::WriterBase base_;
};

/// Receives messages of type T from a ROS 2 topic, into one preallocated sample: taking into
/// the same T again reuses its buffers, so frames cost no allocation once warmed up.
template <class T>
class Subscriber {
 public:
  /// A subscriber on ROS topic `ros_name`.
  Subscriber(Participant& participant, std::string_view ros_name, Qos qos = Qos::ros_default())
      : base_(participant, ros_topic(ros_name), detail::type_support<T>(), qos) {}
  /// Takes the oldest waiting message; false when none.
  bool take(T& out) { return base_.take_message(&out); }
  /// Takes the oldest waiting message and says which writer sent it (an id that stays the same
  /// for one publisher), to follow one publisher of a topic and drop the others.
  bool take(T& out, std::uint64_t& writer) { return base_.take_message(&out, &writer); }
  /// Takes all waiting messages, keeping the newest; false when none.
  bool take_latest(T& out) { return base_.take_latest_message(&out); }
  /// Waits up to `timeout` seconds for a message.
  bool wait(double timeout) { return base_.wait(timeout); }
  /// Writers alive now.
  int alive_writers() const noexcept { return base_.alive_writers(); }
  /// How often a writer went away.
  std::uint64_t writers_lost() const noexcept { return base_.writers_lost(); }
  /// Called on a DDS thread whenever a writer goes away (keep it short; set a flag).
  void on_writer_lost(std::function<void(int alive)> callback) { base_.on_writer_lost(std::move(callback)); }
  /// Waits up to `timeout` seconds for `n` alive writers.
  bool wait_for_writers(int n, double timeout) const { return base_.wait_for_writers(n, timeout); }
  /// The DDS topic name.
  const std::string& topic() const noexcept { return base_.topic(); }

 private:
  detail::ReaderBase base_;
};

/// Takes samples of T's type as the CDR bytes that came over the wire.
template <class T>
class RawSubscriber {
 public:
  /// A raw subscriber on ROS topic `ros_name`.
  RawSubscriber(Participant& participant, std::string_view ros_name, Qos qos = Qos::ros_default())
      : base_(participant, ros_topic(ros_name), detail::type_support<T>(), qos) {}
  /// Takes the oldest sample's bytes; false when none.
  bool take(std::vector<std::uint8_t>& cdr) { return base_.take_cdr(cdr); }
  /// Waits up to `timeout` seconds for a sample.
  bool wait(double timeout) { return base_.wait(timeout); }
  /// Waits up to `timeout` seconds for `n` alive writers.
  bool wait_for_writers(int n, double timeout) const { return base_.wait_for_writers(n, timeout); }

 private:
  detail::ReaderBase base_;
};

}  // namespace droidlet::transport
