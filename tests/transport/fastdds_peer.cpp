// A second DDS implementation (eProsima Fast DDS 2.x) as the other end of the interop test:
// the closest thing to a ROS 2 node this machine has. Its types are written by hand from the
// .msg layouts (no generator, no libdroidlet): a Twist and a small rgb8 Image, serialized as
// XCDR1 little endian, under ROS 2's topic and type names.
//
//   fastdds_peer pub DOMAIN   publishes the Twist on rt/cmd_vel and the Image on
//                             rt/camera/image_raw every 50 ms for up to 20 s
//   fastdds_peer sub DOMAIN   waits (up to 20 s) for one Twist and one Image and prints each
//                             sample's bytes as hex, one line per topic: "cmd_vel <hex>"
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

// A sample is its CDR bytes, encapsulation header first.
struct Bytes {
  std::vector<unsigned char> data;
};

// The bytes travel as they are: this peer does its own encoding (below), so the type only
// moves them in and out of the payload.
class RawType : public TopicDataType {
 public:
  explicit RawType(const char* name) {
    setName(name);
    m_typeSize = 4 * 1024 * 1024;
    m_isGetKeyDefined = false;
    auto_fill_type_object(false);  // Cyclone 0.10 rejects Fast DDS's type information
    auto_fill_type_information(false);
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    auto* b = static_cast<Bytes*>(data);
    if (b->data.size() < 4 || b->data.size() > payload->max_size) return false;
    std::memcpy(payload->data, b->data.data(), b->data.size());
    payload->length = static_cast<uint32_t>(b->data.size());
    payload->encapsulation = b->data[1] == 1 ? CDR_LE : CDR_BE;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* b = static_cast<Bytes*>(data);
    b->data.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<uint32_t>(static_cast<Bytes*>(data)->data.size()); };
  }
  void* createData() override { return new Bytes(); }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// XCDR1 little-endian encoder from the .msg field lists.
struct Cdr {
  std::vector<unsigned char> b{0x00, 0x01, 0x00, 0x00};
  void align(std::size_t n) {
    while ((b.size() - 4) % n) b.push_back(0);
  }
  template <class T>
  void raw(T v) {
    align(sizeof(T));
    unsigned char tmp[sizeof(T)];
    std::memcpy(tmp, &v, sizeof(T));
    b.insert(b.end(), tmp, tmp + sizeof(T));
  }
  void str(const std::string& s) {
    raw(static_cast<uint32_t>(s.size() + 1));
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
  }
};

Bytes twist() {
  Cdr c;
  for (double v : {0.5, -0.25, 0.0, 0.0, 0.0, 1.5}) c.raw(v);
  return {c.b};
}

// Image: header {stamp {sec, nanosec}, frame_id}, height, width, encoding, is_bigendian, step, data.
Bytes image() {
  Cdr c;
  c.raw(int32_t{42});
  c.raw(uint32_t{7});
  c.str("camera");
  c.raw(uint32_t{2});
  c.raw(uint32_t{3});
  c.str("rgb8");
  c.b.push_back(0);
  c.raw(uint32_t{9});
  c.raw(uint32_t{18});
  for (int i = 0; i < 18; ++i) c.b.push_back(static_cast<unsigned char>(i * 13));
  return {c.b};
}

DomainParticipantQos loopback_qos() {
  DomainParticipantQos q;
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  q.transport().user_transports.push_back(udp);
  Locator_t peer;
  IPLocator::setIPv4(peer, "127.0.0.1");
  q.wire_protocol().builtin.initialPeersList.push_back(peer);
  q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(peer);
  q.wire_protocol().default_unicast_locator_list.push_back(peer);
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || (std::strcmp(argv[1], "pub") != 0 && std::strcmp(argv[1], "sub") != 0)) {
    std::fprintf(stderr, "usage: fastdds_peer pub|sub DOMAIN\n");
    return 2;
  }
  const bool pub = std::strcmp(argv[1], "pub") == 0;
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* p = factory->create_participant(std::atoi(argv[2]), loopback_qos());
  if (!p) return 3;
  TypeSupport twist_type(new RawType("geometry_msgs::msg::dds_::Twist_"));
  TypeSupport image_type(new RawType("sensor_msgs::msg::dds_::Image_"));
  twist_type.register_type(p);
  image_type.register_type(p);
  Topic* cmd = p->create_topic("rt/cmd_vel", "geometry_msgs::msg::dds_::Twist_", TOPIC_QOS_DEFAULT);
  Topic* img = p->create_topic("rt/camera/image_raw", "sensor_msgs::msg::dds_::Image_", TOPIC_QOS_DEFAULT);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int rc = 1;
  if (pub) {
    Publisher* pb = p->create_publisher(PUBLISHER_QOS_DEFAULT);
    DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
    DataWriter* w1 = pb->create_datawriter(cmd, wq);
    DataWriter* w2 = pb->create_datawriter(img, wq);
    Bytes t = twist(), im = image();
    while (std::chrono::steady_clock::now() < end) {
      w1->write(&t);
      w2->write(&im);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    rc = 0;
  } else {
    Subscriber* sb = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
    DataReaderQos rq = DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = RELIABLE_RELIABILITY_QOS;
    DataReader* r1 = sb->create_datareader(cmd, rq);
    DataReader* r2 = sb->create_datareader(img, rq);
    bool got1 = false, got2 = false;
    while ((!got1 || !got2) && std::chrono::steady_clock::now() < end) {
      Bytes b;
      SampleInfo info;
      for (auto [reader, got, name] : {std::tuple{r1, &got1, "cmd_vel"}, std::tuple{r2, &got2, "image_raw"}}) {
        if (*got || reader->take_next_sample(&b, &info) != ReturnCode_t::RETCODE_OK || !info.valid_data) continue;
        std::printf("%s ", name);
        for (unsigned char c : b.data) std::printf("%02x", c);
        std::printf("\n");
        std::fflush(stdout);
        *got = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    rc = got1 && got2 ? 0 : 1;
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  return rc;
}
