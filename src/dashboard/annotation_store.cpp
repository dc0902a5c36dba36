// The annotation database: SQLite tables for frames, vision annotations, logical-form pairs and
// programs; COCO export through perception's writer, JSONL and ground-truth lines for the parser.
#include "droidlet/dashboard/annotation_store.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "droidlet/core/error.hpp"
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/perception/coco_export.hpp"
#include "droidlet/perception/tracking.hpp"
#include "droidlet/perception/recording.hpp"
#include "memory/sqlite_db.hpp"
#include "perception/cv_util.hpp"

namespace droidlet::dashboard {

using nlohmann::json;
using memory::detail::Db;
using memory::detail::Stmt;

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS frames (id INTEGER PRIMARY KEY AUTOINCREMENT, source TEXT NOT NULL,
  width INTEGER NOT NULL, height INTEGER NOT NULL, png BLOB, meta TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS frames_by_source ON frames(source, id);
CREATE TABLE IF NOT EXISTS vision_annotations (id INTEGER PRIMARY KEY AUTOINCREMENT,
  frame_id INTEGER NOT NULL REFERENCES frames(id), label TEXT NOT NULL,
  x0 REAL NOT NULL, y0 REAL NOT NULL, x1 REAL NOT NULL, y1 REAL NOT NULL,
  polygon TEXT NOT NULL, properties TEXT NOT NULL, track_id INTEGER NOT NULL,
  keypoints TEXT NOT NULL DEFAULT '[]');
CREATE INDEX IF NOT EXISTS vision_by_frame ON vision_annotations(frame_id, id);
CREATE TABLE IF NOT EXISTS lf_annotations (id INTEGER PRIMARY KEY AUTOINCREMENT,
  utterance TEXT NOT NULL, logical_form TEXT NOT NULL, source TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS programs (id INTEGER PRIMARY KEY AUTOINCREMENT, name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL, logical_form TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS misparses (id INTEGER PRIMARY KEY AUTOINCREMENT, utterance TEXT NOT NULL,
  speaker TEXT NOT NULL, parse TEXT NOT NULL, reason TEXT NOT NULL, reading TEXT NOT NULL,
  reading_source TEXT NOT NULL, outcome TEXT NOT NULL, status TEXT NOT NULL, label_id INTEGER NOT NULL,
  time REAL NOT NULL);
)sql";

// Decoded size of a PNG (or any image OpenCV reads); nullopt when it is not an image.
std::optional<cv::Mat> decode(const std::string& bytes, int flags) {
  if (bytes.empty()) return std::nullopt;
  std::vector<uchar> buf(bytes.begin(), bytes.end());
  cv::Mat m = cv::imdecode(buf, flags);
  if (m.empty()) return std::nullopt;
  return m;
}

double polygon_area(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return std::abs(a) / 2;
}

// A box inside an image of w x h (integer pixels), empty when nothing is left.
cv::Rect clip(const perception::Box2& b, int w, int h) {
  int x0 = std::clamp(static_cast<int>(std::floor(b.x0)), 0, w), y0 = std::clamp(static_cast<int>(std::floor(b.y0)), 0, h);
  int x1 = std::clamp(static_cast<int>(std::ceil(b.x1)), 0, w), y1 = std::clamp(static_cast<int>(std::ceil(b.y1)), 0, h);
  return {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
}

// Where the pixels of `box` in `prev` went in `next`: the best (least squared difference) match
// in a window around the box of one box size in each direction; nullopt when it cannot be tried.
std::optional<perception::Box2> follow(const cv::Mat& prev, const cv::Mat& next, const perception::Box2& box) {
  cv::Rect t = clip(box, prev.cols, prev.rows);
  if (t.width < 2 || t.height < 2 || prev.size() != next.size()) return std::nullopt;
  cv::Rect win(t.x - t.width, t.y - t.height, 3 * t.width, 3 * t.height);
  win &= cv::Rect(0, 0, next.cols, next.rows);
  if (win.width < t.width || win.height < t.height) return std::nullopt;
  cv::Mat score;
  cv::matchTemplate(next(win), prev(t), score, cv::TM_SQDIFF);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(score, &best, nullptr, &at, nullptr);
  double dx = win.x + at.x - t.x, dy = win.y + at.y - t.y;
  return perception::Box2{box.x0 + dx, box.y0 + dy, box.x1 + dx, box.y1 + dy};
}

// Run lengths from COCO's compressed RLE string: each count in groups of 5 bits (character - 48;
// 0x20: another group follows; 0x10 in the last group: negative), and from the third count on
// as the difference to the count two before.
std::vector<long> rle_counts_from_string(const std::string& s, const std::string& path) {
  std::vector<long> counts;
  std::size_t p = 0;
  while (p < s.size()) {
    long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= s.size()) throw ParseError(path + ".counts: the compressed string ends inside a count");
      int c = static_cast<unsigned char>(s[p]) - 48;
      if (c < 0 || c > 63) throw ParseError(path + ".counts: bad character '" + std::string(1, s[p]) + "' in the compressed string");
      if (k >= 12) throw ParseError(path + ".counts: a count of the compressed string is too long");
      x |= static_cast<long>(c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10)) x |= static_cast<long>(~0UL << (5 * k));  // sign-extend
    }
    if (counts.size() > 2) x += counts[counts.size() - 2];
    counts.push_back(x);
  }
  return counts;
}

// The binary mask (h x w, 255 inside) of a COCO RLE segmentation {"size": [h, w], "counts": [...] or
// "..."}: runs alternate outside / inside, starting outside, down the columns (column-major).
cv::Mat coco_rle_mask(const json& seg, int image_w, int image_h, const std::string& path) {
  const auto& size = seg.contains("size") ? seg["size"] : json();
  if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() || !size[1].is_number_integer())
    throw ParseError(path + ".size: expected [height, width]");
  const long h = size[0].get<long>(), w = size[1].get<long>();
  if (h <= 0 || w <= 0 || h > 16384 || w > 16384) throw ParseError(path + ".size: expected positive [height, width]");
  if ((image_w > 0 && w != image_w) || (image_h > 0 && h != image_h))
    throw ParseError(path + ".size: [" + std::to_string(h) + ", " + std::to_string(w) + "] is not the image's [" +
                     std::to_string(image_h) + ", " + std::to_string(image_w) + "]");
  std::vector<long> counts;
  const json counts_json = seg.contains("counts") ? seg["counts"] : json();
  if (counts_json.is_string()) {
    counts = rle_counts_from_string(counts_json.get<std::string>(), path);
  } else if (counts_json.is_array()) {
    for (std::size_t i = 0; i < counts_json.size(); ++i) {
      if (!counts_json[i].is_number_integer()) throw ParseError(path + ".counts[" + std::to_string(i) + "]: expected integer");
      counts.push_back(counts_json[i].get<long>());
    }
  } else {
    throw ParseError(path + ".counts: expected run lengths (array) or the compressed string");
  }
  long total = 0;
  for (long c : counts) {
    if (c < 0) throw ParseError(path + ".counts: negative run length");
    total += c;
    if (total > h * w) break;
  }
  if (total != h * w)
    throw ParseError(path + ".counts: the runs cover " + std::to_string(total) + " pixels, the mask has " + std::to_string(h * w));
  cv::Mat mask(static_cast<int>(h), static_cast<int>(w), CV_8U, cv::Scalar(0));
  long at = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    if (r % 2 == 1)
      for (long i = at; i < at + counts[r]; ++i) mask.at<uchar>(static_cast<int>(i % h), static_cast<int>(i / h)) = 255;
    at += counts[r];
  }
  return mask;
}

// The outline of a mask's largest region as polygon points (pixel centres); empty when the
// region is too thin to have an area (the box still holds it).
std::vector<std::array<double, 2>> mask_outline(const cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const std::vector<cv::Point>* best = nullptr;
  double best_area = 0;
  for (const auto& c : contours) {
    double area = cv::contourArea(c);
    if (area > best_area) best = &c, best_area = area;
  }
  std::vector<std::array<double, 2>> out;
  if (best && best->size() >= 3)
    for (const auto& p : *best) out.push_back({static_cast<double>(p.x), static_cast<double>(p.y)});
  return out;
}

}  // namespace

struct AnnotationStore::Impl {
  explicit Impl(const std::string& path) : db(open(path)) {
    db->exec("PRAGMA foreign_keys = ON;");
    if (path != ":memory:") db->exec("PRAGMA journal_mode = WAL;");
    db->exec(kSchema);
    // Files written before keypoints were kept lack the column: add it (existing rows get none).
    bool has_keypoints = false;
    for (Stmt s(*db, "PRAGMA table_info(vision_annotations)"); s.step();) has_keypoints = has_keypoints || s.text(1) == "keypoints";
    if (!has_keypoints) db->exec("ALTER TABLE vision_annotations ADD COLUMN keypoints TEXT NOT NULL DEFAULT '[]';");
  }
  static std::unique_ptr<Db> open(const std::string& path) {
    try {
      return std::make_unique<Db>(path);
    } catch (const Error& e) {
      throw ConfigError("annotation_db", "cannot open the annotation database '" + path + "'");
    }
  }

  std::unique_ptr<Db> db;
  mutable std::mutex mu;

  std::int64_t insert_frame(const std::string& png, const std::string& source, int w, int h, const json& meta) {
    Stmt s(*db, "INSERT INTO frames (source, width, height, png, meta) VALUES (?, ?, ?, ?, ?)");
    s.bind(1, source).bind(2, w).bind(3, h);
    if (png.empty()) s.bind_null(4);
    else s.bind_blob(4, png.data(), png.size());
    s.bind(5, meta.dump()).run();
    return db->last_id();
  }
  std::optional<StoredFrame> get_frame(std::int64_t id, bool pixels) const {
    Stmt s(*db, "SELECT id, source, width, height, png, meta FROM frames WHERE id = ?");
    s.bind(1, id);
    if (!s.step()) return std::nullopt;
    return row_frame(s, pixels);
  }
  static StoredFrame row_frame(const Stmt& s, bool pixels) {
    StoredFrame f;
    f.id = s.i64(0);
    f.source = s.text(1);
    f.width = static_cast<int>(s.i64(2));
    f.height = static_cast<int>(s.i64(3));
    if (pixels && !s.is_null(4)) f.png.assign(static_cast<const char*>(s.blob(4)), static_cast<std::size_t>(s.bytes(4)));
    f.meta = json::parse(s.text(5), nullptr, false);
    return f;
  }
  std::vector<VisionAnnotation> get_annotations(std::int64_t frame_id) const {
    Stmt s(*db, "SELECT id, frame_id, label, x0, y0, x1, y1, polygon, properties, track_id, keypoints FROM vision_annotations "
                "WHERE frame_id = ? ORDER BY id");
    s.bind(1, frame_id);
    std::vector<VisionAnnotation> out;
    while (s.step()) {
      VisionAnnotation a;
      a.id = s.i64(0);
      a.frame_id = s.i64(1);
      a.label = s.text(2);
      a.box = {s.f64(3), s.f64(4), s.f64(5), s.f64(6)};
      a.polygon = json::parse(s.text(7)).get<std::vector<std::array<double, 2>>>();
      a.properties = json::parse(s.text(8));
      a.track_id = s.i64(9);
      a.keypoints = json::parse(s.text(10)).get<std::vector<std::array<double, 3>>>();
      out.push_back(std::move(a));
    }
    return out;
  }
  std::int64_t insert_annotation(const VisionAnnotation& a) {
    Stmt s(*db, "INSERT INTO vision_annotations (frame_id, label, x0, y0, x1, y1, polygon, properties, track_id, keypoints) "
                "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    s.bind(1, a.frame_id).bind(2, a.label).bind(3, a.box.x0).bind(4, a.box.y0).bind(5, a.box.x1).bind(6, a.box.y1);
    s.bind(7, json(a.polygon).dump()).bind(8, a.properties.dump()).bind(9, a.track_id).bind(10, json(a.keypoints).dump()).run();
    return db->last_id();
  }
  std::int64_t insert_lf(const LfAnnotation& a) {
    Stmt s(*db, "INSERT INTO lf_annotations (utterance, logical_form, source) VALUES (?, ?, ?)");
    s.bind(1, a.utterance).bind(2, a.logical_form.dump()).bind(3, a.source).run();
    return db->last_id();
  }
  std::vector<LfAnnotation> get_lfs() const {
    Stmt s(*db, "SELECT id, utterance, logical_form, source FROM lf_annotations ORDER BY id");
    std::vector<LfAnnotation> out;
    while (s.step()) out.push_back({s.i64(0), s.text(1), json::parse(s.text(2)), s.text(3)});
    return out;
  }
  // Runs `fn` inside one transaction, rolled back when it throws.
  template <class F>
  auto transaction(F&& fn) {
    db->exec("BEGIN");
    try {
      if constexpr (std::is_void_v<decltype(fn())>) {
        fn();
        db->exec("COMMIT");
      } else {
        auto r = fn();
        db->exec("COMMIT");
        return r;
      }
    } catch (...) {
      db->exec("ROLLBACK");
      throw;
    }
  }
};

// A checked, canonical copy of an annotation: the polygon gives the box when the box is empty.
static VisionAnnotation checked(VisionAnnotation a, const std::string& path) {
  if (a.label.empty()) throw ParseError(path + ".label: must not be empty");
  if (!a.properties.is_object()) throw ParseError(path + ".properties: expected object");
  for (std::size_t i = 0; i < a.polygon.size(); ++i)
    for (double v : a.polygon[i])
      if (!std::isfinite(v)) throw ParseError(path + ".polygon[" + std::to_string(i) + "]: not a finite number");
  if (!a.polygon.empty() && a.polygon.size() < 3) throw ParseError(path + ".polygon: needs at least 3 points");
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    const auto& k = a.keypoints[i];
    if (!std::isfinite(k[0]) || !std::isfinite(k[1])) throw ParseError(path + ".keypoints[" + std::to_string(i) + "]: not a finite number");
    if (k[2] != 0 && k[2] != 1 && k[2] != 2) throw ParseError(path + ".keypoints[" + std::to_string(i) + "]: visibility must be 0, 1 or 2");
  }
  auto& b = a.box;
  if (!std::isfinite(b.x0) || !std::isfinite(b.y0) || !std::isfinite(b.x1) || !std::isfinite(b.y1))
    throw ParseError(path + ".box: not a finite number");
  if (b.x1 == b.x0 && b.y1 == b.y0 && !a.polygon.empty()) {
    b = {a.polygon[0][0], a.polygon[0][1], a.polygon[0][0], a.polygon[0][1]};
    for (const auto& p : a.polygon)
      b = {std::min(b.x0, p[0]), std::min(b.y0, p[1]), std::max(b.x1, p[0]), std::max(b.y1, p[1])};
  }
  if (b.x1 == b.x0 && b.y1 == b.y0) {  // no box, no polygon: the labelled keypoints' bounds
    bool any = false;
    for (const auto& k : a.keypoints) {
      if (k[2] == 0) continue;
      b = any ? perception::Box2{std::min(b.x0, k[0]), std::min(b.y0, k[1]), std::max(b.x1, k[0]), std::max(b.y1, k[1])}
              : perception::Box2{k[0], k[1], k[0], k[1]};
      any = true;
    }
  }
  if (b.x1 < b.x0 || b.y1 < b.y0) throw ParseError(path + ".box: expected x0 <= x1 and y0 <= y1");
  if (b.x1 - b.x0 <= 0 || b.y1 - b.y0 <= 0) throw ParseError(path + ".box: has no area");
  return a;
}

// The canonical form of a logical form the typed reader accepts; ParseError (path first) otherwise.
static json canonical_lf(const json& lf) {
  if (!lf.is_object()) throw ParseError("logical_form: expected object");
  return dsl::to_json(dsl::parse_logical_form(lf));
}

static void check_utterance(const std::string& u) {
  if (u.find_first_not_of(" \t") == std::string::npos) throw ParseError("utterance: must not be empty");
  if (u.find_first_of("|\r\n") != std::string::npos) throw ParseError("utterance: must not contain '|' or a line break");
}

json to_json(const VisionAnnotation& a) {
  json j = {{"id", a.id}, {"frame_id", a.frame_id}, {"label", a.label}, {"box", {a.box.x0, a.box.y0, a.box.x1, a.box.y1}},
            {"polygon", a.polygon}, {"keypoints", a.keypoints}, {"properties", a.properties}, {"track_id", a.track_id}};
  return j;
}

VisionAnnotation annotation_from_json(const json& j, const std::string& path) {
  if (!j.is_object()) throw ParseError(path + ": expected object");
  static const std::vector<std::string> kKeys = {"id",        "frame_id",   "label",   "box",
                                                 "polygon",   "keypoints",  "properties", "track_id"};
  for (const auto& [k, _] : j.items())
    if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) throw ParseError(path + "." + k + ": unknown key");
  VisionAnnotation a;
  auto integer = [&](const char* key, std::int64_t& out) {
    if (!j.contains(key)) return;
    if (!j[key].is_number_integer()) throw ParseError(path + "." + key + ": expected integer");
    out = j[key].get<std::int64_t>();
  };
  integer("id", a.id);
  integer("frame_id", a.frame_id);
  integer("track_id", a.track_id);
  if (!j.contains("label") || !j["label"].is_string()) throw ParseError(path + ".label: expected string");
  a.label = j["label"];
  if (j.contains("box")) {
    const auto& b = j["box"];
    if (!b.is_array() || b.size() != 4 || !std::all_of(b.begin(), b.end(), [](const json& v) { return v.is_number(); }))
      throw ParseError(path + ".box: expected [x0, y0, x1, y1]");
    a.box = {b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>()};
  }
  if (j.contains("polygon")) {
    const auto& p = j["polygon"];
    if (!p.is_array()) throw ParseError(path + ".polygon: expected [[x, y], ...]");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p[i].is_array() || p[i].size() != 2 || !p[i][0].is_number() || !p[i][1].is_number())
        throw ParseError(path + ".polygon[" + std::to_string(i) + "]: expected [x, y]");
      a.polygon.push_back({p[i][0].get<double>(), p[i][1].get<double>()});
    }
  }
  if (j.contains("keypoints")) {
    const auto& k = j["keypoints"];
    if (!k.is_array()) throw ParseError(path + ".keypoints: expected [[x, y, v], ...]");
    for (std::size_t i = 0; i < k.size(); ++i) {
      if (!k[i].is_array() || k[i].size() != 3 || !std::all_of(k[i].begin(), k[i].end(), [](const json& v) { return v.is_number(); }))
        throw ParseError(path + ".keypoints[" + std::to_string(i) + "]: expected [x, y, v]");
      a.keypoints.push_back({k[i][0].get<double>(), k[i][1].get<double>(), k[i][2].get<double>()});
    }
  }
  if (!j.contains("box") && a.polygon.empty() && a.keypoints.empty())
    throw ParseError(path + ": needs a box, a polygon or keypoints");
  if (j.contains("properties")) a.properties = j["properties"];
  return checked(std::move(a), path);
}

json to_json(const StoredFrame& f) {
  return {{"id", f.id}, {"source", f.source}, {"width", f.width}, {"height", f.height}, {"meta", f.meta}};
}
json to_json(const LfAnnotation& a) {
  return {{"id", a.id}, {"utterance", a.utterance}, {"logical_form", a.logical_form}, {"source", a.source}};
}
json to_json(const Program& p) {
  return {{"id", p.id}, {"name", p.name}, {"description", p.description}, {"logical_form", p.logical_form}};
}

AnnotationStore::AnnotationStore(const std::string& path) : impl_(std::make_unique<Impl>(path)) {}
AnnotationStore::~AnnotationStore() = default;

std::int64_t AnnotationStore::add_frame(const std::string& png, const std::string& source, const json& meta) {
  auto img = decode(png, cv::IMREAD_UNCHANGED);
  if (!img) throw ParseError("frame: not a decodable image (" + std::to_string(png.size()) + " bytes)");
  if (!meta.is_object()) throw ParseError("meta: expected object");
  if (source.empty()) throw ParseError("source: must not be empty");
  std::lock_guard lock(impl_->mu);
  return impl_->insert_frame(png, source, img->cols, img->rows, meta);
}

std::vector<std::int64_t> AnnotationStore::import_recording(const std::filesystem::path& dir, const std::string& source) {
  perception::Replayer replay(dir);
  std::string name = source.empty() ? dir.filename().string() : source;
  if (name.empty()) name = dir.parent_path().filename().string();
  std::vector<std::pair<std::string, json>> rows;  // decoded and encoded before taking the lock
  for (std::size_t i = 0; i < replay.size(); ++i) {
    Observation obs = replay.read(i);
    if (!obs.rgbd || obs.rgbd->rgb.empty()) continue;
    std::vector<uchar> buf;
    if (!cv::imencode(".png", perception::detail::to_bgr(obs.rgbd->rgb, "recording"), buf))
      throw ParseError("recording frame " + std::to_string(i) + ": cannot be encoded as PNG");
    rows.emplace_back(std::string(buf.begin(), buf.end()), json{{"frame_id", obs.frame_id}, {"time", obs.time}});
  }
  std::vector<std::int64_t> ids;
  std::lock_guard lock(impl_->mu);
  impl_->transaction([&] {
    for (const auto& [png, meta] : rows) {
      auto img = decode(png, cv::IMREAD_UNCHANGED);
      ids.push_back(impl_->insert_frame(png, name, img->cols, img->rows, meta));
    }
  });
  return ids;
}

std::optional<StoredFrame> AnnotationStore::frame(std::int64_t id) const {
  std::lock_guard lock(impl_->mu);
  return impl_->get_frame(id, true);
}

std::vector<StoredFrame> AnnotationStore::frames(const std::string& source) const {
  std::lock_guard lock(impl_->mu);
  Stmt s(*impl_->db, "SELECT id, source, width, height, NULL, meta FROM frames WHERE (?1 = '' OR source = ?1) ORDER BY id");
  s.bind(1, source);
  std::vector<StoredFrame> out;
  while (s.step()) out.push_back(Impl::row_frame(s, false));
  return out;
}

std::vector<VisionAnnotation> AnnotationStore::save_annotations(std::int64_t frame_id, const std::vector<VisionAnnotation>& annotations) {
  std::vector<VisionAnnotation> rows;
  for (std::size_t i = 0; i < annotations.size(); ++i) {
    rows.push_back(checked(annotations[i], "annotations[" + std::to_string(i) + "]"));
    rows.back().frame_id = frame_id;
  }
  std::lock_guard lock(impl_->mu);
  if (!impl_->get_frame(frame_id, false)) throw NotFoundError("frame " + std::to_string(frame_id) + " does not exist");
  impl_->transaction([&] {
    Stmt(*impl_->db, "DELETE FROM vision_annotations WHERE frame_id = ?").bind(1, frame_id).run();
    for (auto& r : rows) r.id = impl_->insert_annotation(r);
  });
  return rows;
}

std::vector<VisionAnnotation> AnnotationStore::annotations(std::int64_t frame_id) const {
  std::lock_guard lock(impl_->mu);
  return impl_->get_annotations(frame_id);
}

std::vector<VisionAnnotation> AnnotationStore::propagate(std::int64_t frame_id, int count) {
  if (count < 1) throw ParseError("count: expected a positive number of frames");
  std::lock_guard lock(impl_->mu);
  auto first = impl_->get_frame(frame_id, true);
  if (!first) throw NotFoundError("frame " + std::to_string(frame_id) + " does not exist");
  auto sources = impl_->get_annotations(frame_id);
  if (sources.empty()) return {};
  std::vector<std::int64_t> next_ids;
  {
    Stmt s(*impl_->db, "SELECT id FROM frames WHERE source = ? AND id > ? ORDER BY id LIMIT ?");
    s.bind(1, first->source).bind(2, frame_id).bind(3, count);
    while (s.step()) next_ids.push_back(s.i64(0));
  }
  return impl_->transaction([&] {
    // Every propagated object carries a track id: the source annotation's own id when it had none.
    for (auto& a : sources)
      if (a.track_id < 0) {
        a.track_id = a.id;
        Stmt(*impl_->db, "UPDATE vision_annotations SET track_id = ? WHERE id = ?").bind(1, a.track_id).bind(2, a.id).run();
      }
    perception::SortTracker::Config tc;
    tc.iou_threshold = 0.1;
    tc.max_age = 1;
    perception::SortTracker tracker(tc);
    std::map<std::int64_t, std::size_t> track_to_source;
    std::vector<perception::Box2> boxes;
    for (const auto& a : sources) boxes.push_back(a.box);
    auto ids = tracker.update(boxes);
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (ids[i] >= 0) track_to_source[ids[i]] = i;
    std::vector<perception::Box2> current = boxes;  // where each source object is now
    std::vector<bool> alive(sources.size(), true);
    auto prev = decode(first->png, cv::IMREAD_GRAYSCALE);
    std::vector<VisionAnnotation> copies;
    for (auto id : next_ids) {
      auto next_frame = impl_->get_frame(id, true);
      auto next = decode(next_frame->png, cv::IMREAD_GRAYSCALE);
      std::vector<perception::Box2> dets;
      std::vector<std::size_t> det_source;
      for (std::size_t i = 0; i < sources.size(); ++i) {
        if (!alive[i]) continue;
        std::optional<perception::Box2> moved = current[i];  // no pixels: assume it stayed
        if (prev && next) moved = follow(*prev, *next, current[i]);
        if (!moved) {
          alive[i] = false;
          continue;
        }
        dets.push_back(*moved);
        det_source.push_back(i);
      }
      auto tracked = tracker.update(dets);
      for (std::size_t j = 0; j < dets.size(); ++j) {
        auto it = tracked[j] >= 0 ? track_to_source.find(tracked[j]) : track_to_source.end();
        std::size_t i = det_source[j];
        // SORT gates the appearance match: a jump its motion model rejects ends the track.
        if (it == track_to_source.end() || it->second != i) {
          alive[i] = false;
          continue;
        }
        const auto& src = sources[i];
        VisionAnnotation c = src;
        c.frame_id = id;
        double dx = dets[j].x0 - src.box.x0, dy = dets[j].y0 - src.box.y0;
        c.box = dets[j];
        for (auto& p : c.polygon) p = {p[0] + dx, p[1] + dy};
        for (auto& k : c.keypoints) k = {k[0] + dx, k[1] + dy, k[2]};
        Stmt(*impl_->db, "DELETE FROM vision_annotations WHERE frame_id = ? AND track_id = ?").bind(1, id).bind(2, c.track_id).run();
        c.id = impl_->insert_annotation(c);
        current[i] = dets[j];
        copies.push_back(std::move(c));
      }
      if (next) prev = next;
    }
    return copies;
  });
}

std::int64_t AnnotationStore::add_logical_form(const std::string& utterance, const json& logical_form, const std::string& source) {
  check_utterance(utterance);
  LfAnnotation a{0, utterance, canonical_lf(logical_form), source};
  std::lock_guard lock(impl_->mu);
  return impl_->insert_lf(a);
}

std::vector<LfAnnotation> AnnotationStore::logical_forms() const {
  std::lock_guard lock(impl_->mu);
  return impl_->get_lfs();
}

bool AnnotationStore::remove_logical_form(std::int64_t id) {
  std::lock_guard lock(impl_->mu);
  Stmt(*impl_->db, "DELETE FROM lf_annotations WHERE id = ?").bind(1, id).run();
  return impl_->db->changes() > 0;
}

std::int64_t AnnotationStore::save_program(const std::string& name, const std::string& description, const json& logical_form) {
  if (name.find_first_not_of(" \t") == std::string::npos) throw ParseError("name: must not be empty");
  json lf = canonical_lf(logical_form);
  if (lf.value("dialogue_type", "") != "HUMAN_GIVE_COMMAND" || !lf.contains("action_sequence") || lf["action_sequence"].empty())
    throw ParseError("logical_form.action_sequence: a program needs at least one action");
  std::lock_guard lock(impl_->mu);
  Stmt(*impl_->db, "INSERT INTO programs (name, description, logical_form) VALUES (?1, ?2, ?3) "
                   "ON CONFLICT(name) DO UPDATE SET description = ?2, logical_form = ?3")
      .bind(1, name).bind(2, description).bind(3, lf.dump()).run();
  Stmt s(*impl_->db, "SELECT id FROM programs WHERE name = ?");
  s.bind(1, name);
  s.step();
  return s.i64(0);
}

std::vector<Program> AnnotationStore::programs() const {
  std::lock_guard lock(impl_->mu);
  Stmt s(*impl_->db, "SELECT id, name, description, logical_form FROM programs ORDER BY id");
  std::vector<Program> out;
  while (s.step()) out.push_back({s.i64(0), s.text(1), s.text(2), json::parse(s.text(3))});
  return out;
}

std::optional<Program> AnnotationStore::program(std::int64_t id) const {
  std::lock_guard lock(impl_->mu);
  Stmt s(*impl_->db, "SELECT id, name, description, logical_form FROM programs WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return Program{s.i64(0), s.text(1), s.text(2), json::parse(s.text(3))};
}

json AnnotationStore::export_coco() const {
  std::vector<perception::AnnotatedImage> images;
  std::vector<VisionAnnotation> order;  // to_coco writes one annotation per object, in this order
  {
    std::lock_guard lock(impl_->mu);
    Stmt s(*impl_->db, "SELECT id, source, width, height, NULL, meta FROM frames "
                       "WHERE id IN (SELECT frame_id FROM vision_annotations) ORDER BY id");
    std::vector<StoredFrame> frames;
    while (s.step()) frames.push_back(Impl::row_frame(s, false));
    for (const auto& f : frames) {
      perception::AnnotatedImage im;
      im.file_name = f.meta.is_object() && f.meta.contains("file_name") && f.source == "coco"
                         ? f.meta["file_name"].get<std::string>()
                         : "frame_" + std::to_string(f.id) + ".png";
      im.width = f.width;
      im.height = f.height;
      for (auto& a : impl_->get_annotations(f.id)) {
        perception::ObjectPercept o;
        o.label = a.label;
        o.box = a.box;
        im.objects.push_back(std::move(o));
        order.push_back(std::move(a));
      }
      images.push_back(std::move(im));
    }
  }
  json coco = perception::to_coco(images);
  auto& anns = coco["annotations"];
  for (std::size_t k = 0; k < anns.size() && k < order.size(); ++k) {
    const auto& a = order[k];
    auto& out = anns[k];
    out["attributes"] = a.properties;
    if (a.track_id >= 0) out["track_id"] = a.track_id;
    if (!a.polygon.empty()) {
      json flat = json::array();
      for (const auto& p : a.polygon) flat.push_back(p[0]), flat.push_back(p[1]);
      out["segmentation"] = json::array({flat});
      out["area"] = polygon_area(a.polygon);
    }
    if (!a.keypoints.empty()) {
      json flat = json::array();
      int labelled = 0;
      for (const auto& k : a.keypoints) flat.push_back(k[0]), flat.push_back(k[1]), flat.push_back(static_cast<int>(k[2])), labelled += k[2] > 0;
      out["keypoints"] = flat;
      out["num_keypoints"] = labelled;
    }
  }
  coco["info"] = {{"description", "droidlet dashboard annotations"}};
  return coco;
}

std::string AnnotationStore::export_jsonl(const std::string& source) const {
  std::string out;
  for (const auto& a : logical_forms())
    if (source.empty() || a.source == source)
      out += json{{"utterance", a.utterance}, {"logical_form", a.logical_form}}.dump() + "\n";
  return out;
}

json to_json(const StoredMisparse& m) {
  return {{"id", m.id},         {"utterance", m.utterance}, {"speaker", m.speaker},
          {"parse", m.parse},   {"reason", m.reason},       {"reading", m.reading},
          {"reading_source", m.reading_source}, {"outcome", m.outcome}, {"status", m.status},
          {"label_id", m.label_id}, {"time", m.time}};
}

namespace {
constexpr const char* kMisparseColumns =
    "id, utterance, speaker, parse, reason, reading, reading_source, outcome, status, label_id, time";
StoredMisparse misparse_row(const Stmt& s) {
  StoredMisparse m;
  m.id = s.i64(0);
  m.utterance = s.text(1);
  m.speaker = s.text(2);
  m.parse = json::parse(s.text(3));
  m.reason = s.text(4);
  m.reading = json::parse(s.text(5));
  m.reading_source = s.text(6);
  m.outcome = s.text(7);
  m.status = s.text(8);
  m.label_id = s.i64(9);
  m.time = s.f64(10);
  return m;
}
}  // namespace

std::int64_t AnnotationStore::add_misparse(const StoredMisparse& m) {
  check_utterance(m.utterance);
  std::lock_guard lock(impl_->mu);
  Stmt s(*impl_->db, "INSERT INTO misparses (utterance, speaker, parse, reason, reading, reading_source, outcome, "
                     "status, label_id, time) VALUES (?, ?, ?, ?, ?, ?, ?, 'open', 0, ?)");
  s.bind(1, m.utterance).bind(2, m.speaker).bind(3, m.parse.dump()).bind(4, m.reason).bind(5, m.reading.dump());
  s.bind(6, m.reading_source).bind(7, m.outcome).bind(8, m.time).run();
  return impl_->db->last_id();
}

bool AnnotationStore::update_misparse(std::int64_t id, const std::string& outcome, const json& reading,
                                      const std::string& reading_source) {
  std::lock_guard lock(impl_->mu);
  Stmt(*impl_->db, "UPDATE misparses SET outcome = ?, reading = ?, reading_source = ? WHERE id = ?")
      .bind(1, outcome).bind(2, reading.dump()).bind(3, reading_source).bind(4, id).run();
  return impl_->db->changes() > 0;
}

std::vector<StoredMisparse> AnnotationStore::misparses(const std::string& status) const {
  std::lock_guard lock(impl_->mu);
  std::vector<StoredMisparse> out;
  if (status.empty()) {
    Stmt s(*impl_->db, std::string("SELECT ") + kMisparseColumns + " FROM misparses ORDER BY id");
    while (s.step()) out.push_back(misparse_row(s));
  } else {
    Stmt s(*impl_->db, std::string("SELECT ") + kMisparseColumns + " FROM misparses WHERE status = ? ORDER BY id");
    s.bind(1, status);
    while (s.step()) out.push_back(misparse_row(s));
  }
  return out;
}

std::optional<StoredMisparse> AnnotationStore::misparse(std::int64_t id) const {
  std::lock_guard lock(impl_->mu);
  Stmt s(*impl_->db, std::string("SELECT ") + kMisparseColumns + " FROM misparses WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return misparse_row(s);
}

LfAnnotation AnnotationStore::label_misparse(std::int64_t id, const json& logical_form) {
  auto m = misparse(id);
  if (!m) throw NotFoundError("misparse " + std::to_string(id) + " does not exist");
  LfAnnotation a{0, m->utterance, canonical_lf(logical_form), "misparse"};
  std::lock_guard lock(impl_->mu);
  impl_->transaction([&] {
    a.id = impl_->insert_lf(a);
    Stmt(*impl_->db, "UPDATE misparses SET status = 'labelled', label_id = ? WHERE id = ?").bind(1, a.id).bind(2, id).run();
  });
  return a;
}

bool AnnotationStore::dismiss_misparse(std::int64_t id) {
  std::lock_guard lock(impl_->mu);
  Stmt(*impl_->db, "UPDATE misparses SET status = 'dismissed' WHERE id = ?").bind(1, id).run();
  return impl_->db->changes() > 0;
}

std::string AnnotationStore::export_ground_truth() const {
  std::string out;
  for (const auto& a : logical_forms()) out += a.utterance + "|" + a.logical_form.dump() + "\n";
  return out;
}

namespace {
// A COCO id: an integer that fits an int (a float id such as 1e300 would be an undefined cast).
int coco_id(const json& record, const char* key, const std::string& path) {
  auto it = record.find(key);
  if (it == record.end()) throw ParseError(path + "." + key + ": missing");
  const bool fits = it->is_number_unsigned() ? it->get<std::uint64_t>() <= std::numeric_limits<int>::max()
                    : it->is_number_integer() && it->get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                          it->get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits)
    throw ParseError(path + "." + key + ": expected an integer id, got " + it->dump());
  return it->get<int>();
}

struct CocoImage {
  std::string file_name;
  int width = 0;
  int height = 0;
};

CocoImage coco_image(const json& im, const std::string& path) {
  if (!im.is_object()) throw ParseError(path + ": expected object");
  CocoImage out;
  if (!im.contains("file_name") || !im["file_name"].is_string()) throw ParseError(path + ".file_name: expected string");
  out.file_name = im["file_name"].get<std::string>();
  for (auto [key, field] : {std::pair{"width", &out.width}, std::pair{"height", &out.height}}) {
    if (!im.contains(key)) continue;
    const json& v = im[key];
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 1 << 20)
      throw ParseError(path + "." + key + ": expected a pixel count 0.." + std::to_string(1 << 20) + ", got " + v.dump());
    *field = v.get<int>();
  }
  return out;
}
}  // namespace

std::size_t AnnotationStore::import_coco(const json& coco, std::vector<std::string>* skipped) {
  // A bad record either ends the import (all or nothing) or, with `skipped`, is reported there
  // and left out while the rest goes in.
  auto bad_record = [&](const std::string& what) {
    if (!skipped) throw ParseError(what);
    skipped->push_back(what);
  };
  if (!coco.is_object()) throw ParseError("coco: expected a COCO JSON object");
  for (const char* key : {"images", "annotations", "categories"})
    if (!coco.contains(key) || !coco[key].is_array()) throw ParseError(std::string("coco.") + key + ": expected an array");
  std::vector<CocoImage> images;
  std::map<int, std::size_t> image_index;
  for (std::size_t i = 0; i < coco["images"].size(); ++i) {
    const std::string path = "images[" + std::to_string(i) + "]";
    try {
      const json& im = coco["images"][i];
      CocoImage image = coco_image(im, path);
      const int id = coco_id(im, "id", path);
      if (!image_index.emplace(id, images.size()).second) throw ParseError(path + ".id: " + std::to_string(id) + " appears twice");
      images.push_back(std::move(image));
    } catch (const Error& e) {
      bad_record(e.what());
    }
  }
  std::map<int, std::string> categories;
  for (std::size_t i = 0; i < coco["categories"].size(); ++i) {
    const std::string path = "categories[" + std::to_string(i) + "]";
    try {
      const json& c = coco["categories"][i];
      if (!c.is_object()) throw ParseError(path + ": expected object");
      const int id = coco_id(c, "id", path);
      if (!c.contains("name") || !c["name"].is_string()) throw ParseError(path + ".name: expected string");
      categories[id] = c["name"].get<std::string>();
    } catch (const Error& e) {
      bad_record(e.what());
    }
  }
  std::vector<std::vector<VisionAnnotation>> per_image(images.size());
  for (std::size_t n = 0; n < coco["annotations"].size(); ++n) {
    const json& r = coco["annotations"][n];
    const std::string index_path = "annotations[" + std::to_string(n) + "]";
    try {
      if (!r.is_object()) throw ParseError(index_path + ": expected object");
      auto img = image_index.find(coco_id(r, "image_id", index_path));
      if (img == image_index.end()) throw ParseError(index_path + ": unknown image_id " + r["image_id"].dump());
      const std::size_t i = img->second;
      auto cat = categories.find(coco_id(r, "category_id", index_path));
      if (cat == categories.end()) throw ParseError(index_path + ": unknown category_id " + r["category_id"].dump());
      std::string path = "annotations[id " + r.value("id", json(0)).dump() + "]";
      VisionAnnotation a;
      a.label = cat->second;
      if (r.contains("bbox")) {
        const auto& b = r["bbox"];
        if (!b.is_array() || b.size() != 4 || !std::all_of(b.begin(), b.end(), [](const json& v) { return v.is_number(); }))
          throw ParseError(path + ".bbox: expected [x, y, w, h] numbers");
        a.box = {b[0].get<double>(), b[1].get<double>(), b[0].get<double>() + b[2].get<double>(),
                 b[1].get<double>() + b[3].get<double>()};
      }
      if (r.contains("attributes")) a.properties = r["attributes"];
      if (r.contains("track_id") && r["track_id"].is_number_integer()) a.track_id = r["track_id"].get<std::int64_t>();
      if (r.contains("segmentation")) {
        const auto& seg = r["segmentation"];
        if (seg.is_object()) {
          cv::Mat mask = coco_rle_mask(seg, images[i].width, images[i].height, path + ".segmentation");
          a.polygon = mask_outline(mask);
          if (!r.contains("bbox")) {
            cv::Rect bounds = cv::boundingRect(mask);
            if (bounds.area() == 0) throw ParseError(path + ".segmentation: the mask is empty");
            a.box = {double(bounds.x), double(bounds.y), double(bounds.x + bounds.width), double(bounds.y + bounds.height)};
          }
        } else {
          if (!seg.is_array() || seg.empty() || !seg[0].is_array() || seg[0].size() % 2 != 0)
            throw ParseError(path + ".segmentation: expected polygons [[x0, y0, x1, y1, ...]] or an RLE mask {size, counts}");
          for (std::size_t p = 0; p + 1 < seg[0].size(); p += 2) {
            if (!seg[0][p].is_number() || !seg[0][p + 1].is_number())
              throw ParseError(path + ".segmentation[0][" + std::to_string(p) + "]: expected number");
            a.polygon.push_back({seg[0][p].get<double>(), seg[0][p + 1].get<double>()});
          }
        }
      }
      if (r.contains("keypoints")) {
        const auto& kp = r["keypoints"];
        if (!kp.is_array() || kp.size() % 3 != 0) throw ParseError(path + ".keypoints: expected [x, y, v] triples");
        for (std::size_t k = 0; k + 2 < kp.size(); k += 3) {
          if (!kp[k].is_number() || !kp[k + 1].is_number() || !kp[k + 2].is_number())
            throw ParseError(path + ".keypoints[" + std::to_string(k) + "]: expected number");
          a.keypoints.push_back({kp[k].get<double>(), kp[k + 1].get<double>(), kp[k + 2].get<double>()});
        }
      }
      per_image[i].push_back(checked(std::move(a), path));
    } catch (const Error& e) {
      bad_record(e.what());
    } catch (const json::exception& e) {
      bad_record(index_path + ": " + e.what());
    }
  }
  std::lock_guard lock(impl_->mu);
  return impl_->transaction([&] {
    std::size_t added = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
      const auto& im = images[i];
      std::int64_t frame_id = 0;
      if (im.file_name.rfind("frame_", 0) == 0) {
        try {
          std::size_t used = 0;
          auto id = std::stoll(im.file_name.substr(6), &used);
          if (im.file_name.substr(6 + used) == ".png" && impl_->get_frame(id, false)) frame_id = id;
        } catch (const std::exception&) {
        }
      }
      if (frame_id == 0) frame_id = impl_->insert_frame("", "coco", im.width, im.height, {{"file_name", im.file_name}});
      for (auto& a : per_image[i]) {
        a.frame_id = frame_id;
        impl_->insert_annotation(a);
        ++added;
      }
    }
    return added;
  });
}

std::size_t AnnotationStore::import_jsonl(const std::string& text, std::vector<std::string>* skipped) {
  std::vector<LfAnnotation> rows;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::string where = "line " + std::to_string(n) + ": ";
    try {
      std::string bad;
      auto parsed = try_parse_json(line, bad);
      if (!parsed) throw ParseError("invalid JSON " + bad);
      json j = std::move(*parsed);
      if (!j.is_object()) throw ParseError("expected a JSON object");
      const char* key = !j.contains("utterance") && j.contains("text") ? "text" : "utterance";
      if (!j.contains(key) || !j[key].is_string()) throw ParseError(std::string(key) + ": expected string");
      if (!j.contains("logical_form")) throw ParseError("logical_form: missing");
      check_utterance(j[key]);
      rows.push_back({0, j[key], canonical_lf(j["logical_form"]), "import"});
    } catch (const Error& e) {
      // All or nothing, or (with `skipped`) this line reported and the rest imported.
      if (!skipped) throw ParseError(where + e.what());
      skipped->push_back(where + e.what());
    }
  }
  std::lock_guard lock(impl_->mu);
  impl_->transaction([&] {
    for (const auto& r : rows) impl_->insert_lf(r);
  });
  return rows.size();
}

}  // namespace droidlet::dashboard
