// `droidlet dds-keys DIR [--identity NAME]...`: a DDS Security setup made with openssl: one
// certificate authority, one certificate + key per identity, a governance document (encrypted
// discovery, liveliness and data; only authenticated participants join) and a permissions
// document per identity, both signed by the CA, for domains 0..230 (Cyclone 0.10 refuses a
// governance range up to 232). A participant uses it with
// ParticipantConfig::security_dir (and security_identity).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/commands.hpp"

extern char** environ;

namespace droidlet::cli {

int cmd_dds_keys(const std::vector<std::string>& args);
extern const char* const kDdsKeysUsage;

namespace {

constexpr const char* kUsage =
    "usage: droidlet dds-keys DIR [--identity NAME]...\n"
    "  writes ca.pem, NAME.pem, NAME.key, governance.p7s and NAME_permissions.p7s into DIR\n"
    "  (identities default to agent and robot); needs the openssl program.\n";

// Runs openssl with `args`; its output goes to stderr only on failure.
bool openssl(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv = {"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  int rc = posix_spawnp(&pid, "openssl", &fa, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return false;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string governance() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string permissions(const std::string& name) {
  // The subject in RFC 2253 order, as the identity certificate's subject reads.
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name=")" + name + R"(_grant">
      <subject_name>CN=)" + name + R"(,O=libdroidlet,C=US</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2100-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

}  // namespace

const char* const kDdsKeysUsage = kUsage;

int cmd_dds_keys(const std::vector<std::string>& args) {
  std::string dir_arg;
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (args[i] == "--identity") {
      if (i + 1 >= args.size()) return usage_error("dds-keys: --identity needs a name");
      ids.push_back(args[++i]);
    } else if (!args[i].empty() && args[i][0] == '-') {
      return usage_error("dds-keys: unknown flag '" + args[i] + "'");
    } else if (dir_arg.empty()) {
      dir_arg = args[i];
    } else {
      return usage_error("dds-keys: one directory only");
    }
  }
  if (dir_arg.empty()) return usage_error("dds-keys: no directory given");
  if (ids.empty()) ids = {"agent", "robot"};
  for (const auto& id : ids) {
    bool ok = !id.empty() && id.size() <= 64;
    for (char c : id) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
    if (!ok) return usage_error("dds-keys: identity '" + id + "' must be 1-64 of a-z, 0-9, _");
  }
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute(dir_arg);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "droidlet dds-keys: cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 1;
  }
  const fs::path log = dir / "openssl.log";
  auto p = [&](const std::string& f) { return (dir / f).string(); };
  auto step = [&](const std::vector<std::string>& a, const char* what) {
    if (openssl(a, log)) return true;
    std::fprintf(stderr, "droidlet dds-keys: openssl failed to %s (see %s; is the openssl program installed?)\n", what, log.c_str());
    return false;
  };
  if (!step({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", p("ca.key")}, "make the CA key") ||
      !step({"req", "-x509", "-new", "-key", p("ca.key"), "-sha256", "-days", "3650", "-subj", "/C=US/O=libdroidlet/CN=libdroidlet CA",
             "-out", p("ca.pem")},
            "make the CA certificate"))
    return 1;
  std::ofstream(dir / "governance.xml") << governance();
  if (!step({"smime", "-sign", "-in", p("governance.xml"), "-text", "-out", p("governance.p7s"), "-signer", p("ca.pem"), "-inkey",
             p("ca.key")},
            "sign the governance document"))
    return 1;
  for (const auto& id : ids) {
    std::ofstream(dir / (id + "_permissions.xml")) << permissions(id);
    if (!step({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", p(id + ".key")}, "make a key") ||
        !step({"req", "-new", "-key", p(id + ".key"), "-subj", "/C=US/O=libdroidlet/CN=" + id, "-out", p(id + ".csr")},
              "make a certificate request") ||
        !step({"x509", "-req", "-in", p(id + ".csr"), "-CA", p("ca.pem"), "-CAkey", p("ca.key"), "-CAcreateserial", "-days", "3650",
               "-sha256", "-out", p(id + ".pem")},
              "sign a certificate") ||
        !step({"smime", "-sign", "-in", p(id + "_permissions.xml"), "-text", "-out", p(id + "_permissions.p7s"), "-signer",
               p("ca.pem"), "-inkey", p("ca.key")},
              "sign a permissions document"))
      return 1;
  }
  std::printf("DDS Security files for %zu identities in %s\n", ids.size(), dir.c_str());
  return 0;
}

}  // namespace droidlet::cli
