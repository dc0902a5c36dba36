#pragma once
/// @file The one lowering of the DSL's typed FILTERS onto the memory query IR. It lives in memory,
/// not dsl: the DSL is the language (types, reader, writer) and knows nothing of storage, while
/// the query engine reads the language's typed form; memory → dsl is the one edge between them.

#include <string>

#include "droidlet/memory/query.hpp"

namespace droidlet::dsl {
struct Filters;
}

namespace droidlet::memory {

/// The query a typed FILTERS node asks for: the only place FILTERS semantics are decided (a bare
/// location selects the nearest, ordinals and number words count, DEFAULT tolerances are 1 and
/// moduli 2, has_tag SELF admits the agent). Throws ParseError naming the JSON path under
/// `json_path` of a part memory cannot answer (an unresolved span, a destination extent, ...).
Query to_query(const dsl::Filters& filters, const std::string& json_path = "filters");

}  // namespace droidlet::memory
