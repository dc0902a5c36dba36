// A user's test program on droidlet::testing: the installed memory contract holds for the
// core's SqliteMemory.
#include <cstdio>
#include <droidlet/memory/sqlite_memory.hpp>
#include <droidlet/testing/memory_contract.hpp>

int main() {
  droidlet::memory::SqliteMemory memory;
  auto failures = droidlet::testing::check_memory_contract(memory);
  for (const auto& f : failures) std::printf("contract: %s\n", f.c_str());
  bool ok = failures.empty();
  std::printf("%s (memory contract: %zu failures)\n", ok ? "consumer ok" : "consumer FAILED",
              failures.size());
  return ok ? 0 : 1;
}
