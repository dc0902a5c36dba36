// COCO JSON export / import of annotated images.
#include "droidlet/perception/coco_export.hpp"

#include <cstdint>
#include <limits>
#include <map>

#include "droidlet/core/error.hpp"

namespace droidlet::perception {

namespace {
const char* kKeypointNames[17] = {"nose", "left_eye", "right_eye", "left_ear", "right_ear", "left_shoulder",
                                  "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist",
                                  "left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle"};
}

nlohmann::json to_coco(const std::vector<AnnotatedImage>& images) {
  nlohmann::json imgs = nlohmann::json::array(), anns = nlohmann::json::array(), cats = nlohmann::json::array();
  std::map<std::string, int> cat_ids;
  auto category = [&](const std::string& label) {
    auto [it, added] = cat_ids.emplace(label, static_cast<int>(cat_ids.size()) + 1);
    if (added) {
      nlohmann::json c = {{"id", it->second}, {"name", label}};
      if (label == "person") c["keypoints"] = kKeypointNames;
      cats.push_back(c);
    }
    return it->second;
  };
  int ann_id = 1;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const auto& im = images[i];
    int image_id = static_cast<int>(i) + 1;
    imgs.push_back({{"id", image_id}, {"file_name", im.file_name}, {"width", im.width}, {"height", im.height}});
    for (const auto& o : im.objects) {
      if (!o.box) continue;
      const Box2& b = *o.box;
      nlohmann::json a = {{"id", ann_id++}, {"image_id", image_id}, {"category_id", category(o.label)},
                          {"bbox", {b.x0, b.y0, b.width(), b.height()}}, {"area", b.width() * b.height()},
                          {"iscrowd", 0}, {"score", o.confidence}};
      if (!o.colour.empty()) a["attributes"] = {{"colour", o.colour}};
      anns.push_back(a);
    }
    for (const auto& p : im.poses) {
      nlohmann::json kp = nlohmann::json::array();
      int visible = 0;
      for (int k = 0; k < 17; ++k) {
        bool v = p.keypoints(k, 2) >= 0.2f;
        visible += v;
        kp.push_back(p.keypoints(k, 0));
        kp.push_back(p.keypoints(k, 1));
        kp.push_back(v ? 2 : 0);
      }
      nlohmann::json a = {{"id", ann_id++}, {"image_id", image_id}, {"category_id", category("person")},
                          {"keypoints", kp}, {"num_keypoints", visible}, {"iscrowd", 0}};
      if (p.box) a["bbox"] = {p.box->x0, p.box->y0, p.box->width(), p.box->height()}, a["area"] = p.box->width() * p.box->height();
      anns.push_back(a);
    }
  }
  return {{"images", imgs}, {"annotations", anns}, {"categories", cats}};
}

namespace {
// A COCO id or count: an integer that fits an int (a float such as 1e300 would be an undefined
// cast, a huge integer would wrap onto another id).
int coco_int(const nlohmann::json& record, const char* key, const std::string& where) {
  auto it = record.find(key);
  if (it == record.end()) throw ParseError(where + "." + key + ": missing");
  const bool fits = it->is_number_unsigned() ? it->get<std::uint64_t>() <= std::numeric_limits<int>::max()
                    : it->is_number_integer() && it->get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                          it->get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) throw ParseError(where + "." + key + ": expected an integer, got " + it->dump());
  return it->get<int>();
}

const nlohmann::json& coco_array(const nlohmann::json& coco, const char* key) {
  if (!coco.is_object()) throw ParseError("coco: expected a COCO JSON object");
  auto it = coco.find(key);
  if (it == coco.end() || !it->is_array()) throw ParseError(std::string("coco.") + key + ": expected an array");
  return *it;
}
}  // namespace

std::vector<AnnotatedImage> from_coco(const nlohmann::json& coco, std::vector<std::string>* skipped) {
  const auto& categories = coco_array(coco, "categories");
  const auto& images = coco_array(coco, "images");
  const auto& annotations = coco_array(coco, "annotations");
  // Each record is read on its own: a bad one throws (all or nothing) or, with `skipped`, is
  // reported there and left out.
  auto each = [&](const nlohmann::json& list, const char* name, auto&& read) {
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = std::string(name) + "[" + std::to_string(i) + "]";
      try {
        if (!list[i].is_object()) throw ParseError(where + ": expected object");
        read(list[i], where);
      } catch (const nlohmann::json::exception& e) {
        if (!skipped) throw ParseError("COCO JSON " + where + ": " + e.what());
        skipped->push_back(where + ": " + e.what());
      } catch (const ParseError& e) {
        if (!skipped) throw;
        skipped->push_back(e.what());
      }
    }
  };
  std::map<int, std::string> cats;
  each(categories, "categories", [&](const nlohmann::json& c, const std::string& where) {
    const int id = coco_int(c, "id", where);
    if (!c.contains("name") || !c["name"].is_string()) throw ParseError(where + ".name: expected string");
    cats[id] = c["name"].get<std::string>();
  });
  std::vector<AnnotatedImage> out;
  std::map<int, std::size_t> index;
  each(images, "images", [&](const nlohmann::json& im, const std::string& where) {
    const int id = coco_int(im, "id", where);
    if (!im.contains("file_name") || !im["file_name"].is_string()) throw ParseError(where + ".file_name: expected string");
    AnnotatedImage image{im["file_name"].get<std::string>(), 0, 0, {}, {}};
    if (im.contains("width")) image.width = coco_int(im, "width", where);
    if (im.contains("height")) image.height = coco_int(im, "height", where);
    if (image.width < 0 || image.height < 0) throw ParseError(where + ": width and height must not be negative");
    if (!index.emplace(id, out.size()).second) throw ParseError(where + ".id: " + std::to_string(id) + " appears twice");
    out.push_back(std::move(image));
  });
  each(annotations, "annotations", [&](const nlohmann::json& a, const std::string& where) {
    auto img = index.find(coco_int(a, "image_id", where));
    if (img == index.end()) throw ParseError(where + ": unknown image_id " + a["image_id"].dump());
    auto cat = cats.find(coco_int(a, "category_id", where));
    if (cat == cats.end()) throw ParseError(where + ": unknown category_id " + a["category_id"].dump());
    std::optional<Box2> box;
    if (a.contains("bbox")) {
      const auto& b = a["bbox"];
      if (!b.is_array() || b.size() != 4) throw ParseError(where + ".bbox: expected [x, y, w, h]");
      double x = b[0], y = b[1], w = b[2], h = b[3];
      box = Box2{x, y, x + w, y + h};
    }
    AnnotatedImage& target = out[img->second];
    if (a.contains("keypoints")) {
      const auto& kp = a["keypoints"];
      if (!kp.is_array() || kp.size() != 51) throw ParseError(where + ".keypoints: expected 51 numbers (COCO-17)");
      HumanPosePercept p;
      for (int k = 0; k < 17; ++k) {
        p.keypoints(k, 0) = kp[3 * k].get<float>();
        p.keypoints(k, 1) = kp[3 * k + 1].get<float>();
        p.keypoints(k, 2) = kp[3 * k + 2].get<double>() > 0 ? 1.0f : 0.0f;
      }
      p.box = box;
      target.poses.push_back(p);
    } else {
      ObjectPercept o;
      o.label = cat->second;
      o.box = box;
      o.confidence = a.value("score", 1.0);
      if (a.contains("attributes")) o.colour = a["attributes"].value("colour", "");
      target.objects.push_back(std::move(o));
    }
  });
  return out;
}

}  // namespace droidlet::perception
