// COCO JSON import into the annotation store: any text adds images or throws ParseError /
// ConfigError naming the element; a throw of anything else is a bug.
#include <cstdlib>
#include <exception>

#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dashboard/annotation_store.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(coco_import) {
  using namespace droidlet;
  static dashboard::AnnotationStore store(":memory:");
  try {
    const nlohmann::json coco = parse_json(droidlet_fuzz::text(data, size), "body");
    (void)store.import_coco(coco);
  } catch (const Error&) {
  } catch (const std::exception&) {
    std::abort();
  }
  return 0;
}
