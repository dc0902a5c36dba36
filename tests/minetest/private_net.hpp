#pragma once
// Game-server tests run in a private network namespace that has only the loopback interface
// (what `unshare -n` + `ip link set lo up` give): nothing the server opens can reach further.
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>

namespace droidlet::test {

/// Moves this process (and every server it starts later) into a new network namespace with lo up.
/// Returns "" or why it could not (then the test must fail, naming the fix).
inline std::string enter_private_network() {
  static std::string result = [] {
    if (::unshare(CLONE_NEWNET) != 0)
      return std::string("cannot enter a private network namespace (unshare CLONE_NEWNET: ") + std::strerror(errno) +
             "); run the game-server tests as root, as CI does";
    int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
    if (fd < 0 || ::ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return std::string("cannot read the flags of lo");
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP);
    if (::ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) return std::string("cannot bring lo up in the private namespace");
    ::close(fd);
    return std::string();
  }();
  return result;
}

}  // namespace droidlet::test
