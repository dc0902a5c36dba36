// The annotation tools' REST routes: a small dispatcher over the path below /api/annotations/.
#include "droidlet/dashboard/annotation_routes.hpp"

#include <charconv>
#include <map>
#include <vector>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dsl/logical_form.hpp"

namespace droidlet::dashboard {

using nlohmann::json;

namespace {

constexpr std::string_view kPrefix = "/api/annotations/";

// A 400/404/413 answer; `path` (the JSON path inside the body) helps an editor point at the value.
HttpResponse error(int status, const std::string& message, const std::string& path = "") {
  json body = {{"error", message}};
  if (!path.empty()) body["path"] = path;
  return json_response(body, status);
}

// The JSON path a ParseError's message starts with ("a.b[0]: what"), or "".
std::string path_of(const std::string& message) {
  auto colon = message.find(": ");
  if (colon == std::string::npos) return "";
  std::string p = message.substr(0, colon);
  return p.find(' ') == std::string::npos ? p : "";
}

std::vector<std::string> split(std::string_view path) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= path.size()) {
    auto slash = path.find('/', start);
    if (slash == std::string_view::npos) slash = path.size();
    if (slash > start) out.emplace_back(path.substr(start, slash - start));
    start = slash + 1;
  }
  return out;
}

std::optional<std::int64_t> to_id(std::string_view s) {
  std::int64_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v <= 0) return std::nullopt;
  return v;
}

// The body as JSON (bounded depth and size); ParseError "body: invalid JSON at byte N: ..." or
// "body: invalid JSON: a.b: nested deeper than 64 levels" otherwise.
json json_body(const HttpRequest& r) {
  std::string bad;
  auto j = try_parse_json(r.body, bad);
  if (!j) throw ParseError("body: invalid JSON" + std::string(bad.rfind("at byte ", 0) == 0 ? " " : ": ") + bad);
  return std::move(*j);
}

// The body as a JSON object; ParseError naming the problem otherwise.
json object_body(const HttpRequest& r) {
  json j = json_body(r);
  if (!j.is_object()) throw ParseError("body: expected a JSON object");
  return j;
}

template <class T>
T field(const json& body, const char* key, const T& fallback, bool required = false) {
  if (!body.contains(key)) {
    if (required) throw ParseError(std::string("body.") + key + ": missing");
    return fallback;
  }
  const json& v = body[key];
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) throw ParseError(std::string("body.") + key + ": expected string");
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer()) throw ParseError(std::string("body.") + key + ": expected integer");
  } else {
    if (!v.is_object()) throw ParseError(std::string("body.") + key + ": expected object");
  }
  return v.get<T>();
}

json frame_json(AnnotationStore& store, const StoredFrame& f) {
  json anns = json::array();
  for (const auto& a : store.annotations(f.id)) anns.push_back(to_json(a));
  return {{"frame", to_json(f)}, {"annotations", anns}};
}

HttpResponse frames_route(AnnotationStore& store, const HttpRequest& r, const std::vector<std::string>& parts,
                          const std::function<std::string()>& live_frame) {
  if (parts.size() == 1) {
    if (r.method == "GET") {
      json list = json::array();
      for (const auto& f : store.frames(query_param(r.query, "source"))) {
        json j = to_json(f);
        j["annotations"] = store.annotations(f.id).size();
        list.push_back(j);
      }
      return json_response({{"frames", list}});
    }
    if (r.method == "POST") {  // raw image bytes; ?source=NAME
      std::string source = query_param(r.query, "source");
      auto id = store.add_frame(r.body, source.empty() ? "upload" : source);
      return json_response(frame_json(store, *store.frame(id)), 201);
    }
  }
  if (parts.size() == 2 && parts[1] == "import_recording" && r.method == "POST") {
    json body = object_body(r);
    auto dir = field<std::string>(body, "dir", "", true);
    auto ids = store.import_recording(dir, field<std::string>(body, "source", ""));
    return json_response({{"frames", ids}}, 201);
  }
  if (parts.size() == 2 && parts[1] == "capture" && r.method == "POST") {
    std::string png = live_frame ? live_frame() : std::string();
    if (png.empty()) return error(404, "no live camera frame: this agent has no camera (upload a frame instead)");
    auto id = store.add_frame(png, "live");
    return json_response(frame_json(store, *store.frame(id)), 201);
  }
  if (parts.size() >= 2) {
    std::string id_text = parts[1];
    bool png = id_text.size() > 4 && id_text.ends_with(".png");
    if (png) id_text.resize(id_text.size() - 4);
    auto id = to_id(id_text);
    if (!id) return error(400, "frame id '" + parts[1] + "': expected a positive integer");
    auto f = store.frame(*id);
    if (!f) return error(404, "frame " + std::to_string(*id) + " does not exist");
    if (parts.size() == 2 && r.method == "GET") {
      if (!png) return json_response(frame_json(store, *f));
      if (f->png.empty()) return error(404, "frame " + std::to_string(*id) + " has no pixels (imported from COCO)");
      return {200, "image/png", f->png};
    }
    if (parts.size() == 3 && parts[2] == "annotations" && (r.method == "PUT" || r.method == "POST")) {
      json body = object_body(r);
      if (!body.contains("annotations") || !body["annotations"].is_array())
        throw ParseError("body.annotations: expected an array");
      std::vector<VisionAnnotation> anns;
      for (std::size_t i = 0; i < body["annotations"].size(); ++i)
        anns.push_back(annotation_from_json(body["annotations"][i], "body.annotations[" + std::to_string(i) + "]"));
      store.save_annotations(*id, anns);
      return json_response(frame_json(store, *f));
    }
    if (parts.size() == 3 && parts[2] == "propagate" && r.method == "POST") {
      json body = r.body.empty() ? json::object() : object_body(r);
      int count = field<int>(body, "count", 5);
      if (count < 1 || count > 1000) throw ParseError("body.count: expected 1 ... 1000 frames");
      json copies = json::array();
      for (const auto& c : store.propagate(*id, count)) copies.push_back(to_json(c));
      return json_response({{"annotations", copies}});
    }
  }
  return error(404, "no annotation route " + r.method + " " + r.path);
}

HttpResponse lf_route(AnnotationStore& store, const HttpRequest& r, const std::vector<std::string>& parts) {
  if (parts.size() == 1 && r.method == "GET") {
    json list = json::array();
    for (const auto& a : store.logical_forms()) list.push_back(to_json(a));
    return json_response({{"logical_forms", list}});
  }
  if (parts.size() == 1 && r.method == "POST") {
    json body = object_body(r);
    auto utterance = field<std::string>(body, "utterance", "", true);
    auto source = field<std::string>(body, "source", "editor");
    if (!body.contains("logical_form")) throw ParseError("body.logical_form: missing");
    auto id = store.add_logical_form(utterance, body["logical_form"], source);
    for (const auto& a : store.logical_forms())
      if (a.id == id) return json_response(to_json(a), 201);
  }
  if (parts.size() == 2 && r.method == "DELETE") {
    auto id = to_id(parts[1]);
    if (!id) return error(400, "logical form id '" + parts[1] + "': expected a positive integer");
    if (!store.remove_logical_form(*id)) return error(404, "logical form " + parts[1] + " does not exist");
    return json_response({{"removed", *id}});
  }
  return error(404, "no annotation route " + r.method + " " + r.path);
}

HttpResponse programs_route(AnnotationStore& store, const HttpRequest& r, const std::vector<std::string>& parts) {
  if (parts.size() == 1 && r.method == "GET") {
    json list = json::array();
    for (const auto& p : store.programs()) list.push_back(to_json(p));
    return json_response({{"programs", list}});
  }
  if (parts.size() == 1 && r.method == "POST") {
    json body = object_body(r);
    auto name = field<std::string>(body, "name", "", true);
    auto description = field<std::string>(body, "description", "");
    if (!body.contains("logical_form")) throw ParseError("body.logical_form: missing");
    auto id = store.save_program(name, description, body["logical_form"]);
    return json_response(to_json(*store.program(id)), 201);
  }
  if (parts.size() == 2 && r.method == "GET") {
    auto id = to_id(parts[1]);
    if (!id) return error(400, "program id '" + parts[1] + "': expected a positive integer");
    auto p = store.program(*id);
    if (!p) return error(404, "program " + parts[1] + " does not exist");
    return json_response(to_json(*p));
  }
  return error(404, "no annotation route " + r.method + " " + r.path);
}

// GET misparses[?status=open|labelled|dismissed], GET misparses/<id>, POST misparses/<id>/dismiss.
// Labelling needs the agent thread (label_misparse_request).
HttpResponse misparses_route(AnnotationStore& store, const HttpRequest& r, const std::vector<std::string>& parts) {
  if (parts.size() == 1 && r.method == "GET") {
    std::string status = query_param(r.query, "status");
    if (!status.empty() && status != "open" && status != "labelled" && status != "dismissed")
      return error(400, "status '" + status + "': expected open, labelled or dismissed");
    json list = json::array();
    for (const auto& m : store.misparses(status)) list.push_back(to_json(m));
    return json_response({{"misparses", list}});
  }
  if (parts.size() >= 2) {
    auto id = to_id(parts[1]);
    if (!id) return error(400, "misparse id '" + parts[1] + "': expected a positive integer");
    if (parts.size() == 2 && r.method == "GET") {
      auto m = store.misparse(*id);
      if (!m) return error(404, "misparse " + parts[1] + " does not exist");
      return json_response(to_json(*m));
    }
    if (parts.size() == 3 && parts[2] == "dismiss" && r.method == "POST") {
      if (!store.dismiss_misparse(*id)) return error(404, "misparse " + parts[1] + " does not exist");
      return json_response(to_json(*store.misparse(*id)));
    }
    if (parts.size() == 3 && parts[2] == "label" && r.method == "POST")
      return error(404, "labelling a misparse needs the agent (this dashboard has no dialogue manager)");
  }
  return error(404, "no annotation route " + r.method + " " + r.path);
}

// An import's answer: what went in and each record left out with its reason. A file of which
// nothing could be read is a 400 naming the first bad record (and the rest, in `skipped`).
HttpResponse import_response(std::size_t added, const std::vector<std::string>& skipped) {
  if (added == 0 && !skipped.empty()) {
    json body = {{"error", skipped.front()}, {"skipped", skipped}};
    if (auto path = path_of(skipped.front()); !path.empty()) body["path"] = path;
    return json_response(body, 400);
  }
  return json_response({{"added", added}, {"skipped", skipped}});
}

// Runs `fn`, turning the store's exceptions into answers: bad input 400, unknown ids 404.
template <class F>
HttpResponse guarded(const HttpRequest& r, F&& fn) {
  if (r.body.size() > kMaxAnnotationBody)
    return error(413, "body: " + std::to_string(r.body.size()) + " bytes, at most " + std::to_string(kMaxAnnotationBody));
  try {
    return fn();
  } catch (const ParseError& e) {
    return error(400, e.what(), path_of(e.what()));
  } catch (const ConfigError& e) {
    return error(400, e.what(), e.path());
  } catch (const NotFoundError& e) {
    return error(404, e.what());
  } catch (const json::exception& e) {
    return error(400, std::string("body: ") + e.what());
  }
}

}  // namespace

HttpResponse handle_annotation_request(AnnotationStore& store, const HttpRequest& r, const std::function<std::string()>& live_frame) {
  return guarded(r, [&]() -> HttpResponse {
    if (r.path.rfind(kPrefix, 0) != 0) return error(404, "not an annotation route: " + r.path);
    auto parts = split(std::string_view(r.path).substr(kPrefix.size()));
    if (parts.empty()) return error(404, "no annotation route " + r.method + " " + r.path);
    const auto& head = parts[0];
    if (head == "frames") return frames_route(store, r, parts, live_frame);
    if (head == "logical_forms") return lf_route(store, r, parts);
    if (head == "programs") return programs_route(store, r, parts);
    if (head == "misparses") return misparses_route(store, r, parts);
    if (head == "validate" && r.method == "POST") {
      json body = object_body(r);
      if (!body.contains("logical_form")) throw ParseError("body.logical_form: missing");
      if (!body["logical_form"].is_object()) throw ParseError("logical_form: expected object");
      return json_response({{"ok", true}, {"logical_form", dsl::to_json(dsl::parse_logical_form(body["logical_form"]))}});
    }
    if (head == "export" && parts.size() == 2 && r.method == "GET") {
      if (parts[1] == "coco") return {200, "application/json", store.export_coco().dump(1)};
      if (parts[1] == "jsonl") return {200, "application/x-ndjson", store.export_jsonl(query_param(r.query, "source"))};
      if (parts[1] == "ground_truth") return {200, "text/plain; charset=utf-8", store.export_ground_truth()};
    }
    if (head == "import" && parts.size() == 2 && r.method == "POST") {
      if (parts[1] == "coco") {
        json coco = json_body(r);
        if (!coco.is_object()) throw ParseError("body: expected a COCO JSON object");
        // A bad record is reported and skipped; the rest of the file goes in.
        std::vector<std::string> skipped;
        return import_response(store.import_coco(coco, &skipped), skipped);
      }
      if (parts[1] == "jsonl") {
        std::vector<std::string> skipped;
        return import_response(store.import_jsonl(r.body, &skipped), skipped);
      }
    }
    return error(404, "no annotation route " + r.method + " " + r.path);
  });
}

HttpResponse run_program_request(AnnotationStore& store, Agent& agent, const HttpRequest& r) {
  return guarded(r, [&]() -> HttpResponse {
    auto parts = split(std::string_view(r.path).substr(std::min(r.path.size(), kPrefix.size())));
    if (parts.size() != 3 || parts[0] != "programs" || parts[2] != "run")
      return handle_annotation_request(store, r);  // POST /api/annotations/programs/... that is not a run
    auto id = to_id(parts[1]);
    if (!id) return error(400, "program id '" + parts[1] + "': expected a positive integer");
    auto p = store.program(*id);
    if (!p) return error(404, "program " + parts[1] + " does not exist");
    json body = r.body.empty() ? json::object() : object_body(r);
    auto speaker = field<std::string>(body, "speaker", "dashboard");
    Chat chat{speaker, p->description.empty() ? p->name : p->description, agent.now(), agent.step_count(), p->logical_form};
    agent.push_chat(std::move(chat));
    return json_response({{"queued", true}, {"program", to_json(*p)}, {"speaker", speaker}});
  });
}

void install_annotation_routes(DashboardServer& server, std::shared_ptr<AnnotationStore> store) {
  auto io = [store, &server](const HttpRequest& r) {
    return handle_annotation_request(*store, r, [&server] { return server.latest_frame_png(); });
  };
  for (const char* method : {"GET", "POST", "PUT", "DELETE"}) server.add_route(method, std::string(kPrefix), io);
  // Longer prefix than the IO route, so a run lands on the agent thread (it pushes a chat).
  Agent& agent = server.agent();
  server.add_agent_route("POST", std::string(kPrefix) + "programs/",
                         [store, &agent](const HttpRequest& r) { return run_program_request(*store, agent, r); });
}

HttpResponse label_misparse_request(AnnotationStore& store, dialogue::DialogueManager& dialogue, const HttpRequest& r) {
  return guarded(r, [&]() -> HttpResponse {
    auto parts = split(std::string_view(r.path).substr(std::min(r.path.size(), kPrefix.size())));
    if (parts.size() != 3 || parts[0] != "misparses" || parts[2] != "label") return handle_annotation_request(store, r);
    auto id = to_id(parts[1]);
    if (!id) return error(400, "misparse id '" + parts[1] + "': expected a positive integer");
    auto m = store.misparse(*id);
    if (!m) return error(404, "misparse " + parts[1] + " does not exist");
    json body = object_body(r);
    if (!body.contains("logical_form")) throw ParseError("body.logical_form: missing");
    // Teach first: a form the parser's table refuses is not stored as labelled either.
    bool taught = false;
    if (dialogue.can_teach()) {
      dialogue.teach(m->utterance, body["logical_form"]);
      taught = true;
    }
    LfAnnotation a = store.label_misparse(*id, body["logical_form"]);
    return json_response({{"misparse", to_json(*store.misparse(*id))}, {"logical_form", to_json(a)}, {"taught", taught}});
  });
}

void install_misparse_queue(DashboardServer& server, std::shared_ptr<AnnotationStore> store,
                            dialogue::DialogueManager& dialogue) {
  // The manager's ids → rows, so an outcome ("confirmed") updates the row its chat made.
  auto rows = std::make_shared<std::map<std::uint64_t, std::int64_t>>();
  dialogue.add_misparse_sink([store, rows, &server](AgentContext&, const dialogue::Misparse& m) {
    std::int64_t row = 0;
    if (auto it = rows->find(m.id); it != rows->end()) {
      row = it->second;
      store->update_misparse(row, m.outcome, m.reading, m.reading_source);
    } else {
      StoredMisparse s;
      // The pair format cannot keep '|' or line breaks; the queue keeps the chat readable instead.
      for (char c : m.text) s.utterance.push_back(c == '|' || c == '\n' || c == '\r' ? ' ' : c);
      s.speaker = m.speaker;
      s.parse = m.logical_form;
      s.reason = m.reason;
      s.reading = m.reading;
      s.reading_source = m.reading_source;
      s.outcome = m.outcome;
      s.time = m.time;
      row = store->add_misparse(s);
      (*rows)[m.id] = row;
    }
    if (auto stored = store->misparse(row)) server.broadcast({{"type", "misparse"}, {"misparse", to_json(*stored)}});
  });
  server.add_agent_route("POST", std::string(kPrefix) + "misparses/",
                         [store, &dialogue](const HttpRequest& r) { return label_misparse_request(*store, dialogue, r); });
}

}  // namespace droidlet::dashboard
