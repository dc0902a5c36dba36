// FILTERS JSON → typed query → SQL on a memory: any JSON is a result or a ParseError.
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(filters_query) {
  using namespace droidlet;
  std::string error;
  auto j = try_parse_json(droidlet_fuzz::text(data, size), error);
  if (!j) return 0;
  static memory::SqliteMemory mem;  // empty: the query is still compiled to SQL and run
  try {
    const memory::Query q = memory::parse_filters(*j);
    memory::QueryContext ctx;
    (void)mem.execute(q, ctx);
  } catch (const ParseError&) {
  } catch (const ConfigError&) {
  }
  return 0;
}
