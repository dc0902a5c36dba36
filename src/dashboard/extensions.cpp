// Extensions of the dashboard beyond the built-in panes: the annotation tools and their store.
#include <cstdlib>

#include "droidlet/dashboard/annotation_routes.hpp"
#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet::dashboard {

void install_extensions(DashboardServer& server, const DashboardConfig& config, dialogue::DialogueManager* dialogue) {
  // DROIDLET_ANNOTATION_DB names a file when the config keeps the in-memory default, so
  // `droidlet serve` can keep annotations across runs without a flag of its own.
  std::string path = config.annotation_db.empty() ? std::string(":memory:") : config.annotation_db;
  if (const char* env = std::getenv("DROIDLET_ANNOTATION_DB"); env && *env && path == ":memory:") path = env;
  auto store = std::make_shared<AnnotationStore>(path);
  install_annotation_routes(server, store);
  if (dialogue) install_misparse_queue(server, store, *dialogue);
}

}  // namespace droidlet::dashboard
