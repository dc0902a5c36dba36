#pragma once
// DDS tests run inside a private network namespace that has only the loopback interface, so
// nothing can leave the machine and parallel tests cannot hear each other. Every test case
// calls enter_private_network() before it creates a participant (or forks a child).
#include <catch2/catch.hpp>

#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace droidlet::transport::test {

inline void enter_private_network() {
  static bool entered = false;
  if (entered) return;
  if (::unshare(CLONE_NEWNET) != 0)
    FAIL("the DDS tests need a private network namespace: unshare(CLONE_NEWNET) failed ("
         << std::strerror(errno) << "); run them as root or with CAP_SYS_ADMIN");
  int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(fd >= 0);
  ifreq req{};
  std::strncpy(req.ifr_name, "lo", IFNAMSIZ - 1);
  bool up = ::ioctl(fd, SIOCGIFFLAGS, &req) == 0;
  req.ifr_flags |= IFF_UP | IFF_RUNNING;
  up = up && ::ioctl(fd, SIOCSIFFLAGS, &req) == 0;
  ::close(fd);
  if (!up) FAIL("could not bring up the loopback interface in the private namespace: " << std::strerror(errno));
  entered = true;
}

/// A loopback participant config on `domain` (each test case has its own domain id).
inline ParticipantConfig loopback(int domain) {
  ParticipantConfig c;
  c.domain = domain;
  return c;
}

}  // namespace droidlet::transport::test
