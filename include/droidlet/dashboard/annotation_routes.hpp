#pragma once
/// @file REST routes of the annotation tools under /api/annotations/ (JSON in and out; errors
/// are {"error": "..."} with status 400 naming what is wrong, 404 for unknown ids).

#include <functional>
#include <memory>
#include <string>

#include "droidlet/dashboard/annotation_store.hpp"
#include "droidlet/dashboard/dashboard_server.hpp"

namespace droidlet {
namespace runtime {
class Agent;
}
using runtime::Agent;
}

namespace droidlet::dashboard {

/// Largest request body the routes read (a PNG frame upload is the biggest).
inline constexpr std::size_t kMaxAnnotationBody = 8u << 20;

/// Answers one /api/annotations/... request from the store alone (every route but program
/// runs); `live_frame` gives the camera's latest PNG for POST .../frames/capture. Thread-safe.
HttpResponse handle_annotation_request(AnnotationStore& store, const HttpRequest& request,
                                       const std::function<std::string()>& live_frame = {});

/// POST /api/annotations/programs/<id>/run: pushes the program's logical form to `agent` as a
/// chat whose text is its description (the parser is bypassed, as for a chat with a known
/// logical form). Call on the agent thread.
HttpResponse run_program_request(AnnotationStore& store, Agent& agent, const HttpRequest& request);

/// Registers the routes above on `server` (the IO-thread ones and the agent-thread run route).
void install_annotation_routes(DashboardServer& server, std::shared_ptr<AnnotationStore> store);

/// POST /api/annotations/misparses/<id>/label {"logical_form"}: labels the misparse in the store
/// and teaches `dialogue` the pair (the agent's ground-truth table), so the same chat parses to it
/// at once; {"misparse", "logical_form", "taught"}. Other misparse routes go to the store. Call on
/// the agent thread.
HttpResponse label_misparse_request(AnnotationStore& store, dialogue::DialogueManager& dialogue,
                                    const HttpRequest& request);

/// Connects the agent's dialogue manager to the store's misparse queue: every misparse it reports
/// is queued (and updated as its outcome changes) and broadcast as {"type": "misparse"}; and
/// registers the agent-thread label route above.
void install_misparse_queue(DashboardServer& server, std::shared_ptr<AnnotationStore> store,
                            dialogue::DialogueManager& dialogue);

}  // namespace droidlet::dashboard
