#include <catch2/catch.hpp>

#include "droidlet/core/logging.hpp"
#include "droidlet/testing/capturing_log_sink.hpp"

using namespace droidlet;

TEST_CASE("named loggers write through the replaceable sink with levels per prefix", "[core][logging]") {
  testing::CapturingLogSink sink(LogLevel::kInfo);
  Logger mem("memory.sqlite");
  mem.info("stored {} nodes", 3);
  mem.debug("hidden at info level");
  REQUIRE(sink.contains("stored 3 nodes"));
  REQUIRE_FALSE(sink.contains("hidden"));
  set_log_level("memory", LogLevel::kError);
  mem.info("now hidden");
  REQUIRE_FALSE(sink.contains("now hidden"));
  Logger("task").info("task logger unaffected");
  REQUIRE(sink.contains("task logger unaffected"));
  auto recs = sink.records();
  REQUIRE(recs.front().logger == "memory.sqlite");
  REQUIRE(mem.child("wal").name() == "memory.sqlite.wal");
  REQUIRE(parse_log_level("debug") == LogLevel::kDebug);
  REQUIRE_THROWS_WITH(parse_log_level("loud"), Catch::Contains("unknown log level 'loud'"));
}
