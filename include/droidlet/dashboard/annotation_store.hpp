#pragma once
/// @file The dashboard's annotation database: frames with boxes and polygons, (utterance,
/// logical form) pairs and named programs, in one SQLite file, exported as COCO JSON (vision)
/// and JSONL / `utterance|json` lines (logical forms, usable directly as parser ground truth).

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/perception/perception_output.hpp"

namespace droidlet::dashboard {

/// One stored image: live camera frames and frames of a recording land here alike.
struct StoredFrame {
  std::int64_t id = 0;     ///< row id, increasing in insertion order
  std::string source;      ///< "live", a recording's name, "coco" ...; propagation stays within one
  int width = 0;           ///< pixels
  int height = 0;          ///< pixels
  std::string png;         ///< PNG bytes (empty when listed without pixels, or imported without)
  nlohmann::json meta = nlohmann::json::object();  ///< free-form (step, camera pose, file name)
};

/// One object on a frame: a box, optionally a polygon outline, a label and properties.
struct VisionAnnotation {
  std::int64_t id = 0;        ///< row id (0 before saving)
  std::int64_t frame_id = 0;  ///< the frame it is drawn on
  std::string label;          ///< category name ("chair")
  perception::Box2 box;       ///< image box; for a polygon, its bounds when not given
  std::vector<std::array<double, 2>> polygon;  ///< outline (x, y) points, empty for a plain box
  /// COCO keypoints (x, y, v: 0 not labelled, 1 hidden, 2 visible), e.g. a person's 17; empty for none.
  std::vector<std::array<double, 3>> keypoints;
  nlohmann::json properties = nlohmann::json::object();  ///< {"colour": "red", ...}
  std::int64_t track_id = -1;  ///< links copies made by propagation, -1 when never tracked
};

/// An (utterance, logical form) pair; the form is stored canonical after the typed reader accepted it.
struct LfAnnotation {
  std::int64_t id = 0;       ///< row id
  std::string utterance;     ///< what was said
  nlohmann::json logical_form;  ///< canonical HEAD JSON
  std::string source;        ///< "chat", "editor", "import"
};

/// A chat the agent did not understand, waiting in the misparse queue for a label.
struct StoredMisparse {
  std::int64_t id = 0;           ///< row id
  std::string utterance;         ///< what was said
  std::string speaker;           ///< who said it
  nlohmann::json parse;          ///< what the parser gave (NOOP, or the rejected form)
  std::string reason;            ///< "noop", "rejected: ..."
  nlohmann::json reading;        ///< the reading the agent offered, null when none
  std::string reading_source;    ///< how the parser found it
  std::string outcome;           ///< "no reading", "offered", "confirmed", "declined", "unanswered"
  std::string status = "open";   ///< "open", "labelled", "dismissed"
  std::int64_t label_id = 0;     ///< the logical-form pair made from it (0 before labelling)
  double time = 0;               ///< agent time of the chat
};

/// A named DSL program: a logical form that can be run on the agent.
struct Program {
  std::int64_t id = 0;          ///< row id
  std::string name;             ///< short name, unique
  std::string description;      ///< what it does, in words (also the chat text when run)
  nlohmann::json logical_form;  ///< canonical HEAD JSON (HUMAN_GIVE_COMMAND with an action_sequence)
};

/// {"id", "frame_id", "label", "box": [x0, y0, x1, y1], "polygon": [[x, y], ...], "keypoints": [[x, y, v], ...],
/// "properties", "track_id"}.
nlohmann::json to_json(const VisionAnnotation& a);
/// Reads the form to_json writes (id, frame_id, polygon, keypoints, properties, track_id optional;
/// a polygon or keypoints without a box give it their bounds); ParseError naming `path`.
VisionAnnotation annotation_from_json(const nlohmann::json& j, const std::string& path);
/// {"id", "source", "width", "height", "meta"} (never the pixels).
nlohmann::json to_json(const StoredFrame& f);
/// {"id", "utterance", "logical_form", "source"}.
nlohmann::json to_json(const LfAnnotation& a);
/// {"id", "name", "description", "logical_form"}.
nlohmann::json to_json(const Program& p);
/// {"id", "utterance", "speaker", "parse", "reason", "reading", "reading_source", "outcome",
/// "status", "label_id", "time"}.
nlohmann::json to_json(const StoredMisparse& m);

/// The annotation database. Thread-safe (one mutex): the dashboard calls it from IO threads.
class AnnotationStore {
 public:
  /// Opens (creating) the database at `path`; ":memory:" keeps it in RAM. ConfigError when it cannot be opened.
  explicit AnnotationStore(const std::string& path = ":memory:");
  ~AnnotationStore();
  AnnotationStore(const AnnotationStore&) = delete;
  AnnotationStore& operator=(const AnnotationStore&) = delete;

  /// Stores a frame; ParseError when `png` is not a decodable image (width/height come from it).
  std::int64_t add_frame(const std::string& png, const std::string& source, const nlohmann::json& meta = nlohmann::json::object());
  /// Stores every RGB frame of a recording (perception::Recorder's layout) as frames of source
  /// `source` (default: the directory's name), meta {frame_id, time}; NotFoundError without an
  /// index. Returns the new frame ids.
  std::vector<std::int64_t> import_recording(const std::filesystem::path& dir, const std::string& source = "");
  /// The frame with its pixels, or nullopt.
  std::optional<StoredFrame> frame(std::int64_t id) const;
  /// Every frame without pixels, in id order (all sources when `source` is empty).
  std::vector<StoredFrame> frames(const std::string& source = "") const;

  /// Replaces every annotation of a frame (what the vision tool's "save" does); returns the new
  /// rows. NotFoundError for an unknown frame, ParseError naming `annotations[i]...` for a bad one.
  std::vector<VisionAnnotation> save_annotations(std::int64_t frame_id, const std::vector<VisionAnnotation>& annotations);
  /// The annotations of one frame, in id order.
  std::vector<VisionAnnotation> annotations(std::int64_t frame_id) const;
  /// Copies the frame's annotations onto up to `count` following frames of the same source,
  /// tracking each box by appearance (template match) and SORT association; returns the copies.
  std::vector<VisionAnnotation> propagate(std::int64_t frame_id, int count);

  /// Validates `logical_form` with the typed DSL reader (ParseError whose message starts with
  /// the JSON path) and stores the pair canonically. Utterances may not hold '|' or line breaks
  /// (the ground-truth table format could not keep them).
  std::int64_t add_logical_form(const std::string& utterance, const nlohmann::json& logical_form,
                                const std::string& source = "editor");
  /// Every pair, in id order.
  std::vector<LfAnnotation> logical_forms() const;
  /// Removes a pair; false when there was none.
  bool remove_logical_form(std::int64_t id);

  /// Queues a misparse (id and status are ignored: it is new and open); returns its id. Utterances
  /// follow add_logical_form's rule (ParseError otherwise).
  std::int64_t add_misparse(const StoredMisparse& misparse);
  /// Updates what the agent learnt since: the outcome and the offered reading; false for no such row.
  bool update_misparse(std::int64_t id, const std::string& outcome, const nlohmann::json& reading,
                       const std::string& reading_source);
  /// The queue in id order; `status` "" for every row, else only that status.
  std::vector<StoredMisparse> misparses(const std::string& status = "") const;
  /// One row, or nullopt.
  std::optional<StoredMisparse> misparse(std::int64_t id) const;
  /// Labels a misparse: validates `logical_form` as add_logical_form does, stores the pair (source
  /// "misparse") and marks the row labelled. Returns the pair. NotFoundError for an unknown id.
  LfAnnotation label_misparse(std::int64_t id, const nlohmann::json& logical_form);
  /// Marks a row dismissed (not a command, nothing to learn); false for no such row.
  bool dismiss_misparse(std::int64_t id);

  /// Stores (or, same name, replaces) a program; the form is validated like add_logical_form
  /// and must be a HUMAN_GIVE_COMMAND. Returns its id.
  std::int64_t save_program(const std::string& name, const std::string& description, const nlohmann::json& logical_form);
  /// Every program, in id order.
  std::vector<Program> programs() const;
  /// One program, or nullopt.
  std::optional<Program> program(std::int64_t id) const;

  /// COCO JSON of every annotated frame: boxes, polygons as `segmentation`, keypoints, properties
  /// as `attributes`; images named `frame_<id>.png` (GET /api/annotations/frames/<id>.png).
  nlohmann::json export_coco() const;
  /// One {"utterance", "logical_form"} object per line (the format of droidlet's annotated.jsonl,
  /// which `droidlet nlu train --extra` reads); only pairs of `source` when it is not "".
  std::string export_jsonl(const std::string& source = "") const;
  /// `utterance|json` lines: load directly with the nlu/ground_truth parser.
  std::string export_ground_truth() const;

  /// Reads COCO JSON: an image named `frame_<id>.png` of a stored frame gets the annotations,
  /// any other image becomes a frame of source "coco" without pixels. Segmentations may be
  /// polygons or RLE masks (uncompressed `counts` or the compressed string), a mask becoming the
  /// outline of its largest region; keypoint annotations keep their keypoints. ParseError naming
  /// the record (`images[2].id`, `annotations[id 7].bbox`). Without `skipped` all or nothing;
  /// with it each bad record is reported there and the rest imported (a file that is not COCO
  /// at all still throws). Returns annotations added.
  std::size_t import_coco(const nlohmann::json& coco, std::vector<std::string>* skipped = nullptr);
  /// Reads JSONL pairs (as export_jsonl writes; "text" is read where "utterance" is missing); ParseError naming `line N` and the JSON path.
  /// Without `skipped` all or nothing; with it each bad line is reported there (`line N: why`)
  /// and the rest imported. Returns pairs added.
  std::size_t import_jsonl(const std::string& text, std::vector<std::string>* skipped = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace droidlet::dashboard
