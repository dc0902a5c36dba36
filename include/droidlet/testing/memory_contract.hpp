#pragma once
/// @file check_memory_contract: behaviour every Memory backend must show, for backend authors'
/// own tests (see docs/writing_a_memory_backend.md).

#include <string>
#include <vector>

#include "droidlet/memory/memory.hpp"

namespace droidlet::testing {

/// Exercises `memory` (which should be empty apart from its self node) through the Memory
/// interface: nodes of every kind, triples, archives, chats, tasks, players and attention,
/// spatial queries, FILTERS queries and events. Returns one line per failed expectation (empty when all hold); an
/// exception thrown by the backend propagates.
std::vector<std::string> check_memory_contract(memory::Memory& memory);

}  // namespace droidlet::testing
