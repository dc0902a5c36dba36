// Tutorial 12: a memory backend as a component (docs/writing_a_memory_backend.md): a Config read
// strictly, registered by id so an agent's JSON selects it, and checked by the memory contract.
// The storage hooks are InMemoryMemory's here; tests/memory/tiny_memory.hpp writes all of them.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/memory/in_memory_memory.hpp>
#include <droidlet/testing/memory_contract.hpp>

struct MyMemory : droidlet::memory::InMemoryMemory {
  struct Config {
    std::string url = "localhost";
    void load(droidlet::ConfigReader& r) { r.get("url", url); }
  };
  // The base class has opened the memory for the agent "agent".
  MyMemory(const droidlet::ComponentArgs& args, Config config) : url(config.url) {}
  std::string url;  // where a real store would connect
};

void register_my_components(droidlet::ComponentRegistry& registry) {
  registry.of<droidlet::memory::Memory>("memory").add<MyMemory>("memory/my_backend", "my store");
}

int main() {
  droidlet::ComponentRegistry registry = droidlet::ComponentRegistry::with_builtins();
  register_my_components(registry);
  auto agent = droidlet::Agent::from_json(
      registry, nlohmann::json::parse(
                    R"({"memory": {"type": "memory/my_backend", "config": {"url": "db.local"}}})"));
  auto* mine = dynamic_cast<MyMemory*>(agent->memory());
  std::printf("agent memory: %s at %s\n", mine ? "MyMemory" : "another",
              mine ? mine->url.c_str() : "-");
  try {
    droidlet::Agent::from_json(
        registry, nlohmann::json::parse(
                      R"({"memory": {"type": "memory/my_backend", "config": {"ulr": "x"}}})"));
  } catch (const droidlet::ConfigError& e) {
    std::printf("rejected: %s\n", e.what());
  }

  // What the registry hands a component: its type, name, logger, seed.
  droidlet::ComponentArgs args;
  MyMemory memory(args, MyMemory::Config{});
  auto failures = droidlet::testing::check_memory_contract(memory);
  for (const auto& f : failures) std::printf("contract: %s\n", f.c_str());
  std::printf("memory contract: %zu failures\n", failures.size());
  return mine && failures.empty() ? 0 : 1;
}
