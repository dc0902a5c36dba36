// `droidlet components`: every registered component type with its default config, as JSON.
#include <cstdio>

#include "cli/commands.hpp"
#include "cli/registry_all.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/lowlevel/low_level_mover.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::cli {

const char* const kComponentsUsage =
    "usage: droidlet components\n"
    "  prints every registered component type (the names a config's \"type\" may take) as JSON.\n";

int cmd_components(const std::vector<std::string>& args) {
  if (!args.empty()) return usage_error("components takes no arguments");
  ComponentRegistry reg = full_registry();
  nlohmann::json out = nlohmann::json::object();
  auto list = [&](const auto& r) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& i : r.describe())
      a.push_back({{"type", i.type}, {"summary", i.summary}, {"tags", i.tags}, {"config", i.default_config}});
    out[r.interface_name()] = a;
  };
  list(reg.of<memory::Memory>());
  list(reg.of<lowlevel::LowLevelMover>());
  list(reg.of<perception::PerceptionModule>());
  list(reg.of<perception::OutputWriter>());
  list(reg.of<Controller>());
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace droidlet::cli
