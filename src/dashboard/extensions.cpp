// Extensions of the dashboard beyond the built-in panes. The annotation tools install their
// routes here; until then there is nothing to add.
#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet::dashboard {

void install_extensions(DashboardServer& server, const DashboardConfig& config) {}

}  // namespace droidlet::dashboard
