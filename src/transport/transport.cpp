// The transport on Cyclone DDS's C API: participant (domain + XML config), typed writers and
// readers with preallocated samples, liveliness tracking, raw CDR takes.
#include "droidlet/transport/transport.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <thread>

#include "droidlet/core/config.hpp"
#include "droidlet/core/error.hpp"
#include "transport/type_support.hpp"

namespace droidlet::transport {
namespace {

std::string dds_error(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc < 0 ? rc : -rc);
}

bool xml_safe(const std::string& s) { return s.find_first_of("<>&\"'") == std::string::npos; }

dds_qos_t* make_qos(const Qos& qos) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, qos.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(q, qos.durability == Durability::kTransientLocal ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, qos.depth > 0 ? qos.depth : 1);
  if (qos.liveliness_lease > 0)
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, static_cast<dds_duration_t>(qos.liveliness_lease * 1e9));
  return q;
}

// A zeroed block big enough and aligned for any idlc sample.
struct SampleBuffer {
  explicit SampleBuffer(std::size_t size) : words((size + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t) + 1) {}
  void* get() { return words.data(); }
  void clear() { std::memset(words.data(), 0, words.size() * sizeof(std::max_align_t)); }
  std::vector<std::max_align_t> words;
};

template <class Pred>
bool poll_until(Pred pred, double timeout) {
  auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

// --- names and configuration ---------------------------------------------------------------

std::string ros_topic(std::string_view ros_name) {
  std::string name(ros_name);
  if (!name.empty() && name.front() == '/') name.erase(0, 1);
  if (name.empty()) throw ParseError("ROS topic name '" + std::string(ros_name) + "' is empty");
  if (name.back() == '/') throw ParseError("ROS topic name '" + std::string(ros_name) + "' ends with '/'");
  if (name.find("//") != std::string::npos) throw ParseError("ROS topic name '" + std::string(ros_name) + "' has an empty part ('//')");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '~' || c == '{' || c == '}'))
      throw ParseError("ROS topic name '" + std::string(ros_name) + "' has the character '" + std::string(1, c) +
                       "' (allowed: letters, digits, '_', '/')");
  if (std::isdigit(static_cast<unsigned char>(name.front())))
    throw ParseError("ROS topic name '" + std::string(ros_name) + "' starts with a digit");
  return "rt/" + name;
}

void ParticipantConfig::load(ConfigReader& r) {
  r.get("domain", domain);
  r.get("interface_address", interface_address);
  r.get("allow_multicast", allow_multicast);
  r.get("peers", peers);
  r.get("max_participants", max_participants);
  r.get("fragment_size", fragment_size);
  r.get("max_message_size", max_message_size);
  r.get("socket_buffer", socket_buffer);
  r.get("lease_duration", lease_duration);
  r.get("retain_freed_memory", retain_freed_memory);
  r.get("security_dir", security_dir);
  r.get("security_identity", security_identity);
  if (r.described().size()) return;  // describe mode: nothing was read
  if (domain < 0 || domain > 232) throw ConfigError(json_path(r.path(), "domain"), "must be 0..232 (DDS port mapping), got " + std::to_string(domain));
  if (!allow_multicast && peers.empty())
    throw ConfigError(json_path(r.path(), "peers"), "is empty while multicast is off: nobody could be discovered");
  for (std::size_t i = 0; i < peers.size(); ++i)
    if (peers[i].empty() || !xml_safe(peers[i])) throw ConfigError(json_path(json_path(r.path(), "peers"), i), "is not a host name or address");
  if (!xml_safe(interface_address)) throw ConfigError(json_path(r.path(), "interface_address"), "is not an address");
  if (max_participants < 1 || max_participants > 120) throw ConfigError(json_path(r.path(), "max_participants"), "must be 1..120");
  if (fragment_size < 1024 || fragment_size > max_message_size)
    throw ConfigError(json_path(r.path(), "fragment_size"), "must be at least 1024 and at most max_message_size");
  if (max_message_size > 65500) throw ConfigError(json_path(r.path(), "max_message_size"), "must be at most 65500 (UDP)");
  if (!(lease_duration > 0)) throw ConfigError(json_path(r.path(), "lease_duration"), "must be > 0 seconds");
  if (!xml_safe(socket_buffer) || socket_buffer.empty()) throw ConfigError(json_path(r.path(), "socket_buffer"), "is not a size such as \"8MB\"");
  if (!security_dir.empty()) {
    if (!xml_safe(security_dir)) throw ConfigError(json_path(r.path(), "security_dir"), "has a character XML cannot carry");
    if (!xml_safe(security_identity) || security_identity.empty() || security_identity.find('/') != std::string::npos)
      throw ConfigError(json_path(r.path(), "security_identity"), "is not an identity name");
    for (const auto& f : security_files()) {
      std::FILE* fp = std::fopen(f.c_str(), "rb");
      if (!fp) throw ConfigError(json_path(r.path(), "security_dir"), "has no " + f + " (make it with `droidlet dds-keys DIR`)");
      std::fclose(fp);
    }
  }
}

std::vector<std::string> ParticipantConfig::security_files() const {
  const std::string d = security_dir + "/", id = security_identity;
  return {d + "ca.pem", d + id + ".pem", d + id + ".key", d + "governance.p7s", d + id + "_permissions.p7s"};
}

std::string ParticipantConfig::to_xml() const {
  std::string x = "<CycloneDDS><Domain id=\"any\"><General>";
  if (!interface_address.empty())
    x += "<Interfaces><NetworkInterface address=\"" + interface_address + "\"/></Interfaces>";
  x += std::string("<AllowMulticast>") + (allow_multicast ? "true" : "false") + "</AllowMulticast>";
  x += "<MaxMessageSize>" + std::to_string(max_message_size) + "B</MaxMessageSize>";
  x += "<FragmentSize>" + std::to_string(fragment_size) + "B</FragmentSize>";
  x += "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>";
  x += "<MaxAutoParticipantIndex>" + std::to_string(max_participants) + "</MaxAutoParticipantIndex>";
  if (!peers.empty()) {
    x += "<Peers>";
    for (const auto& p : peers) x += "<Peer Address=\"" + p + "\"/>";
    x += "</Peers>";
  }
  x += "<LeaseDuration>" + std::to_string(static_cast<long long>(lease_duration * 1000)) + "ms</LeaseDuration>";
  x += "</Discovery>";
  if (!security_dir.empty()) {
    const auto f = security_files();
    x += "<Security><Authentication><Library initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\" "
         "path=\"dds_security_auth\"/><IdentityCA>file:" + f[0] + "</IdentityCA><IdentityCertificate>file:" + f[1] +
         "</IdentityCertificate><PrivateKey>file:" + f[2] + "</PrivateKey></Authentication>"
         "<AccessControl><Library initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\" "
         "path=\"dds_security_ac\"/><PermissionsCA>file:" + f[0] + "</PermissionsCA><Governance>file:" + f[3] +
         "</Governance><Permissions>file:" + f[4] + "</Permissions></AccessControl>"
         "<Cryptographic><Library initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\" path=\"dds_security_crypto\"/>"
         "</Cryptographic></Security>";
  }
  x += "<Internal><SocketReceiveBufferSize min=\"" + socket_buffer + "\"/><SocketSendBufferSize min=\"" +
       socket_buffer + "\"/></Internal></Domain></CycloneDDS>";
  return x;
}

// --- participant -----------------------------------------------------------------------------

namespace {
// See ParticipantConfig::retain_freed_memory. Fixed thresholds also stop glibc's own sliding
// threshold, which only rises after a block was already given back.
void retain_freed_memory() {
#if defined(__GLIBC__)
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // glibc's largest: frames come from the heap
    mallopt(M_TRIM_THRESHOLD, 64 * 1024 * 1024);  // and their memory stays there when freed
  });
#endif
}
}  // namespace

struct Participant::Impl {
  ParticipantConfig config;
  dds_entity_t participant = 0;
};

Participant::Participant(ParticipantConfig config) : impl_(std::make_unique<Impl>()) {
  impl_->config = std::move(config);
  if (impl_->config.retain_freed_memory) retain_freed_memory();
  const std::string xml = impl_->config.to_xml();
  // A second Participant on a domain this process already created shares that domain's config.
  dds_entity_t domain = dds_create_domain(static_cast<dds_domainid_t>(impl_->config.domain), xml.c_str());
  if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET)
    throw Error(dds_error("DDS domain " + std::to_string(impl_->config.domain) + " could not be created with config " + xml, domain));
  impl_->participant = dds_create_participant(static_cast<dds_domainid_t>(impl_->config.domain), nullptr, nullptr);
  if (impl_->participant < 0) {
    dds_return_t rc = impl_->participant;
    if (domain > 0) dds_delete(domain);
    throw Error(dds_error("DDS participant on domain " + std::to_string(impl_->config.domain), rc));
  }
}

Participant::~Participant() {
  dds_entity_t domain = dds_get_parent(impl_->participant);
  dds_delete(impl_->participant);
  // The last participant of an explicitly created domain takes the domain (and its sockets) along.
  if (domain > 0 && dds_get_children(domain, nullptr, 0) == 0) dds_delete(domain);
}

const ParticipantConfig& Participant::config() const noexcept { return impl_->config; }

namespace detail {

// --- writer ----------------------------------------------------------------------------------

struct WriterBase::Impl {
  const TypeSupport* type = nullptr;
  std::string topic_name;
  dds_entity_t topic = 0;
  dds_entity_t writer = 0;
  SampleBuffer sample{0};
  Scratch scratch;
  std::string last_error;
  ~Impl() {
    if (writer > 0) dds_delete(writer);
    if (topic > 0) dds_delete(topic);
  }
};

WriterBase::WriterBase(Participant& participant, const std::string& dds_topic, const TypeSupport& type, const Qos& qos)
    : impl_(std::make_unique<Impl>()) {
  impl_->type = &type;
  impl_->topic_name = dds_topic;
  impl_->sample = SampleBuffer(type.descriptor->m_size);
  dds_entity_t p = participant.impl().participant;
  impl_->topic = dds_create_topic(p, type.descriptor, dds_topic.c_str(), nullptr, nullptr);
  if (impl_->topic < 0) throw Error(dds_error("DDS topic " + dds_topic + " (" + type.descriptor->m_typename + ")", impl_->topic));
  dds_qos_t* q = make_qos(qos);
  impl_->writer = dds_create_writer(p, impl_->topic, q, nullptr);
  dds_delete_qos(q);
  if (impl_->writer < 0) throw Error(dds_error("DDS writer on " + dds_topic, impl_->writer));
}

WriterBase::~WriterBase() = default;

bool WriterBase::write_message(const void* message) {
  impl_->sample.clear();
  impl_->type->to_c(message, impl_->sample.get(), impl_->scratch);
  dds_return_t rc = dds_write(impl_->writer, impl_->sample.get());
  impl_->sample.clear();  // it only borrowed the message's buffers
  if (rc < 0) {
    impl_->last_error = dds_error("write on " + impl_->topic_name, rc);
    return false;
  }
  return true;
}

int WriterBase::matched_readers() const {
  dds_publication_matched_status_t st{};
  if (dds_get_publication_matched_status(impl_->writer, &st) < 0) return 0;
  return static_cast<int>(st.current_count);
}

bool WriterBase::wait_for_readers(int n, double timeout) const {
  return poll_until([&] { return matched_readers() >= n; }, timeout);
}

std::string WriterBase::type_name() const {
  char buf[256] = {};
  if (dds_get_type_name(impl_->topic, buf, sizeof buf) < 0) return {};
  return buf;
}

const std::string& WriterBase::topic() const noexcept { return impl_->topic_name; }
const std::string& WriterBase::last_error() const noexcept { return impl_->last_error; }

// --- reader ----------------------------------------------------------------------------------

struct ReaderBase::Impl {
  const TypeSupport* type = nullptr;
  std::string topic_name;
  dds_entity_t participant = 0;
  dds_entity_t topic = 0;
  dds_entity_t reader = 0;
  dds_entity_t waitset = 0;
  dds_entity_t condition = 0;
  void* sample = nullptr;  // allocated once; Cyclone deserializes into it, reusing its buffers
  std::atomic<int> alive{0};
  std::atomic<std::uint64_t> lost{0};
  std::mutex callback_mutex;
  std::function<void(int)> on_lost;

  static void liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t status, void* arg) {
    auto* self = static_cast<Impl*>(arg);
    self->alive = static_cast<int>(status.alive_count);
    if (status.alive_count_change < 0) {
      // The callback runs before the loss is counted, so a caller that sees writers_lost() change
      // knows the callback of that loss has already returned.
      {
        std::lock_guard<std::mutex> lock(self->callback_mutex);
        if (self->on_lost) self->on_lost(static_cast<int>(status.alive_count));
      }
      self->lost += static_cast<std::uint64_t>(-status.alive_count_change);
    }
  }

  ~Impl() {
    if (waitset > 0) dds_delete(waitset);
    if (reader > 0) dds_delete(reader);  // waits for running listener calls
    if (topic > 0) dds_delete(topic);
    if (sample) dds_sample_free(sample, type->descriptor, DDS_FREE_ALL);
  }
};

ReaderBase::ReaderBase(Participant& participant, const std::string& dds_topic, const TypeSupport& type, const Qos& qos)
    : impl_(std::make_unique<Impl>()) {
  impl_->type = &type;
  impl_->topic_name = dds_topic;
  dds_entity_t p = participant.impl().participant;
  impl_->participant = p;
  impl_->sample = dds_alloc(type.descriptor->m_size);
  impl_->topic = dds_create_topic(p, type.descriptor, dds_topic.c_str(), nullptr, nullptr);
  if (impl_->topic < 0) throw Error(dds_error("DDS topic " + dds_topic + " (" + type.descriptor->m_typename + ")", impl_->topic));
  Qos reader_qos = qos;
  reader_qos.liveliness_lease = 0;  // a reader accepts any writer lease and tracks it
  dds_qos_t* q = make_qos(reader_qos);
  dds_listener_t* listener = dds_create_listener(impl_.get());
  dds_lset_liveliness_changed(listener, &Impl::liveliness_changed);
  impl_->reader = dds_create_reader(p, impl_->topic, q, listener);
  dds_delete_listener(listener);
  dds_delete_qos(q);
  if (impl_->reader < 0) throw Error(dds_error("DDS reader on " + dds_topic, impl_->reader));
  impl_->waitset = dds_create_waitset(p);
  impl_->condition = dds_create_readcondition(impl_->reader, DDS_ANY_STATE);
  if (impl_->waitset < 0 || impl_->condition < 0 || dds_waitset_attach(impl_->waitset, impl_->condition, 0) < 0)
    throw Error("DDS waitset for " + dds_topic + " could not be set up");
}

ReaderBase::~ReaderBase() = default;

namespace {
// Takes one valid sample into `sample`; skips invalid ones (disposals, unregistrations).
bool take_one(dds_entity_t reader, void* sample, std::uint64_t* writer = nullptr) {
  for (;;) {
    void* buf[1] = {sample};
    dds_sample_info_t info{};
    dds_return_t n = dds_take(reader, buf, &info, 1, 1);
    if (n <= 0) return false;
    if (info.valid_data) {
      if (writer) *writer = info.publication_handle;
      return true;
    }
  }
}
}  // namespace

bool ReaderBase::take_message(void* message, std::uint64_t* writer) {
  if (!take_one(impl_->reader, impl_->sample, writer)) return false;
  impl_->type->from_c(impl_->sample, message);
  return true;
}

bool ReaderBase::take_latest_message(void* message) {
  bool any = false;
  while (take_one(impl_->reader, impl_->sample)) any = true;
  if (any) impl_->type->from_c(impl_->sample, message);
  return any;
}

bool ReaderBase::take_cdr(std::vector<std::uint8_t>& cdr) {
  for (;;) {
    ddsi_serdata* data = nullptr;
    dds_sample_info_t info{};
    dds_return_t n = dds_takecdr(impl_->reader, &data, 1, &info, DDS_ANY_STATE);
    if (n <= 0) return false;
    bool valid = info.valid_data;
    if (valid) {
      std::uint32_t size = ddsi_serdata_size(data);
      cdr.resize(size);
      ddsi_serdata_to_ser(data, 0, size, cdr.data());
    }
    ddsi_serdata_unref(data);
    if (valid) return true;
  }
}

bool ReaderBase::wait(double timeout) {
  dds_duration_t t = timeout <= 0 ? 0 : static_cast<dds_duration_t>(timeout * 1e9);
  return dds_waitset_wait(impl_->waitset, nullptr, 0, t) > 0;
}

int ReaderBase::alive_writers() const noexcept { return impl_->alive.load(); }
std::uint64_t ReaderBase::writers_lost() const noexcept { return impl_->lost.load(); }

void ReaderBase::on_writer_lost(std::function<void(int alive)> callback) {
  std::lock_guard<std::mutex> lock(impl_->callback_mutex);
  impl_->on_lost = std::move(callback);
}

bool ReaderBase::wait_for_writers(int n, double timeout) const {
  return poll_until([&] { return alive_writers() >= n; }, timeout);
}

const std::string& ReaderBase::topic() const noexcept { return impl_->topic_name; }

}  // namespace detail
}  // namespace droidlet::transport
