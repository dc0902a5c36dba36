// The dashboard's HTTP layer after Beast: browser_guard, query_param and the annotation routes,
// on a request cut from the input ("METHOD PATH?QUERY\nHeader: v\n...\n\nBODY"). Every answer
// is an HTTP status with a JSON (or PNG/text) body; nothing escapes as an exception.
#include <cstdlib>
#include <exception>
#include <sstream>

#include "droidlet/dashboard/annotation_routes.hpp"
#include "droidlet/dashboard/annotation_store.hpp"
#include "droidlet/dashboard/dashboard_server.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(annotation_routes) {
  using namespace droidlet;
  using namespace droidlet::dashboard;
  static AnnotationStore store(":memory:");
  const std::string in(droidlet_fuzz::text(data, size));
  HttpRequest r;
  const auto head_end = in.find("\n\n");
  std::istringstream head(in.substr(0, head_end));
  std::string line;
  std::getline(head, line);
  const auto sp = line.find(' ');
  r.method = line.substr(0, sp);
  std::string target = sp == std::string::npos ? "/" : line.substr(sp + 1);
  const auto q = target.find('?');
  r.path = target.substr(0, q);
  r.query = q == std::string::npos ? "" : target.substr(q + 1);
  while (std::getline(head, line)) {
    const auto colon = line.find(':');
    if (colon != std::string::npos) r.headers[line.substr(0, colon)] = line.substr(colon + 1);
  }
  r.body = head_end == std::string::npos ? "" : in.substr(head_end + 2);
  DashboardConfig config;
  int status = 0;
  (void)browser_guard(config, r, false, status);
  (void)query_param(r.query, "source");
  if (r.path.rfind("/api/annotations/", 0) != 0) r.path = "/api/annotations/" + r.path;
  try {
    const HttpResponse res = handle_annotation_request(store, r, [] { return std::string(); });
    if (res.status < 200 || res.status > 599) std::abort();
  } catch (const std::exception&) {
    std::abort();  // the routes answer every error with a status
  }
  return 0;
}
