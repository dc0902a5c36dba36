#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>

#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/component.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dashboard/annotation_routes.hpp"
#include "droidlet/dashboard/annotation_store.hpp"
#include "droidlet/dialogue/dialogue_manager.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "droidlet/perception/coco_export.hpp"
#include "droidlet/perception/recording.hpp"

using namespace droidlet;
using namespace droidlet::dashboard;
using nlohmann::json;

namespace {

// A 64 x 48 PNG: black, with a textured square whose top-left corner is at (x, y).
std::string square_png(int x, int y) {
  cv::Mat img(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(img, cv::Rect(x, y, 12, 10), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, cv::Rect(x + 3, y + 2, 4, 4), cv::Scalar(0, 0, 255), cv::FILLED);
  std::vector<uchar> buf;
  cv::imencode(".png", img, buf);
  return std::string(buf.begin(), buf.end());
}

VisionAnnotation box(const std::string& label, double x0, double y0, double x1, double y1) {
  VisionAnnotation a;
  a.label = label;
  a.box = {x0, y0, x1, y1};
  return a;
}

const json kBuildCube = json::parse(
    R"({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "BUILD",
        "schematic": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": [0, [3, 3]]},
                                               {"pred_text": "has_colour", "obj_text": [0, [2, 2]]}]}}}]})");

// Imports `coco` (which must add `added` annotations) and returns the annotations of each new
// pixel-less "coco" frame, in frame order.
std::vector<std::vector<VisionAnnotation>> import_coco_frames(AnnotationStore& store, const json& coco, std::size_t added) {
  REQUIRE(store.import_coco(coco) == added);
  std::vector<std::vector<VisionAnnotation>> out;
  for (const auto& f : store.frames("coco")) out.push_back(store.annotations(f.id));
  return out;
}

}  // namespace

TEST_CASE("frames and their boxes and polygons survive a reopened database", "[dashboard][annotation]") {
  auto path = std::filesystem::temp_directory_path() / "droidlet_annotation_roundtrip.db";
  std::filesystem::remove(path);
  std::int64_t frame_id = 0;
  {
    AnnotationStore store(path.string());
    frame_id = store.add_frame(square_png(10, 10), "live", {{"step", 3}});
    VisionAnnotation poly;
    poly.label = "rug";
    poly.polygon = {{{1, 2}}, {{11, 2}}, {{6, 12}}};
    poly.properties = {{"colour", "red"}};
    auto saved = store.save_annotations(frame_id, {box("cup", 10, 10, 22, 20), poly});
    REQUIRE(saved.size() == 2);
    CHECK(saved[1].box.x0 == 1);  // a polygon's box is its bounds
    CHECK(saved[1].box.y1 == 12);
  }
  AnnotationStore store(path.string());
  auto f = store.frame(frame_id);
  REQUIRE(f);
  CHECK(f->width == 64);
  CHECK(f->height == 48);
  CHECK(f->source == "live");
  CHECK(f->meta["step"] == 3);
  CHECK(f->png == square_png(10, 10));
  CHECK(store.frames().size() == 1);
  CHECK(store.frames("other").empty());
  auto anns = store.annotations(frame_id);
  REQUIRE(anns.size() == 2);
  CHECK(anns[0].label == "cup");
  CHECK(anns[0].box.x1 == 22);
  CHECK(anns[1].polygon.size() == 3);
  CHECK(anns[1].properties["colour"] == "red");
  // Saving replaces the frame's annotations.
  store.save_annotations(frame_id, {box("mug", 0, 0, 5, 5)});
  REQUIRE(store.annotations(frame_id).size() == 1);
  CHECK(store.annotations(frame_id)[0].label == "mug");
  std::filesystem::remove(path);
}

TEST_CASE("bad frames and annotations are rejected naming what is wrong", "[dashboard][annotation]") {
  AnnotationStore store;
  REQUIRE_THROWS_WITH(store.add_frame("not a png", "live"), Catch::Contains("not a decodable image"));
  auto id = store.add_frame(square_png(0, 0), "live");
  REQUIRE_THROWS_WITH(store.save_annotations(id, {box("ok", 0, 0, 5, 5), box("", 0, 0, 5, 5)}),
                      Catch::Contains("annotations[1].label"));
  REQUIRE_THROWS_WITH(store.save_annotations(id, {box("flipped", 5, 0, 1, 5)}), Catch::Contains("annotations[0].box"));
  REQUIRE_THROWS_AS(store.save_annotations(id + 7, {box("a", 0, 0, 5, 5)}), NotFoundError);
  REQUIRE_THROWS_WITH(annotation_from_json(json{{"label", "x"}, {"box", {1, 2}}}, "body.annotations[0]"),
                      Catch::Contains("body.annotations[0].box: expected [x0, y0, x1, y1]"));
  REQUIRE_THROWS_WITH(annotation_from_json(json{{"label", "x"}, {"colour", "red"}, {"box", {0, 0, 1, 1}}}, "a"),
                      Catch::Contains("a.colour: unknown key"));
  auto a = annotation_from_json(json{{"label", "tri"}, {"polygon", {{0, 0}, {4, 0}, {0, 3}}}}, "a");
  CHECK(to_json(a)["box"] == json{0, 0, 4, 3});
}

TEST_CASE("COCO export holds the boxes, polygons and properties, and imports back", "[dashboard][annotation][coco]") {
  AnnotationStore store;
  auto f1 = store.add_frame(square_png(10, 10), "live");
  auto f2 = store.add_frame(square_png(20, 10), "live");
  store.add_frame(square_png(30, 10), "live");  // unannotated: not exported
  VisionAnnotation poly;
  poly.label = "rug";
  poly.polygon = {{{0, 0}}, {{10, 0}}, {{10, 10}}, {{0, 10}}};
  poly.properties = {{"colour", "red"}, {"size", "small"}};
  store.save_annotations(f1, {box("cup", 10, 10, 22, 20), poly});
  store.save_annotations(f2, {box("cup", 20, 10, 32, 20)});
  json coco = store.export_coco();
  REQUIRE(coco["images"].size() == 2);
  CHECK(coco["images"][0]["file_name"] == "frame_" + std::to_string(f1) + ".png");
  CHECK(coco["images"][0]["width"] == 64);
  REQUIRE(coco["annotations"].size() == 3);
  const auto& cup = coco["annotations"][0];
  CHECK(cup["bbox"] == json{10.0, 10.0, 12.0, 10.0});
  CHECK(cup["area"] == 120.0);
  const auto& rug = coco["annotations"][1];
  CHECK(rug["segmentation"] == json{{0.0, 0.0, 10.0, 0.0, 10.0, 10.0, 0.0, 10.0}});
  CHECK(rug["area"] == 100.0);
  CHECK(rug["attributes"]["size"] == "small");
  CHECK(coco["categories"].size() == 2);
  // perception's reader accepts it (the data zoo's format for fine-tuning heuristics).
  auto images = perception::from_coco(coco);
  REQUIRE(images.size() == 2);
  CHECK(images[0].objects[1].label == "rug");
  CHECK(images[0].objects[1].colour == "red");

  // Import into a fresh store: unknown images become pixel-less "coco" frames.
  AnnotationStore other;
  auto imported = import_coco_frames(other, coco, 3);
  REQUIRE(imported.size() == 2);
  auto& anns = imported[0];
  REQUIRE(anns.size() == 2);
  CHECK(anns[1].polygon.size() == 4);
  CHECK(anns[1].properties["size"] == "small");
  CHECK(other.export_coco()["annotations"] == coco["annotations"]);
  // Into the same store: frame_<id>.png names the stored frame.
  CHECK(store.import_coco(coco) == 3);
  CHECK(store.annotations(f1).size() == 4);
  CHECK(store.frames().size() == 3);
  // Malformed COCO names the element.
  json bad = coco;
  bad["annotations"][1]["segmentation"] = json{{1, 2, 3}};
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("segmentation"));
  bad = coco;
  bad["annotations"][0]["image_id"] = 99;
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("annotations[0]: unknown image_id"));
  // With a list for the bad records: each is named with its reason, the rest goes in.
  bad["annotations"][1]["category_id"] = 4294967297;  // used to wrap onto category 1
  bad["images"].push_back({{"id", 9}, {"file_name", "x.png"}, {"width", -3}});
  AnnotationStore lenient;
  std::vector<std::string> skipped;
  CHECK(lenient.import_coco(bad, &skipped) == 1);
  REQUIRE(skipped.size() == 3);
  CHECK_THAT(skipped[0], Catch::StartsWith("images[2].width: expected a pixel count"));
  CHECK_THAT(skipped[1], Catch::StartsWith("annotations[0]: unknown image_id 99"));
  CHECK_THAT(skipped[2], Catch::StartsWith("annotations[1].category_id: expected an integer id, got 4294967297"));
  REQUIRE_THROWS_WITH(lenient.import_coco(json{{"images", json::array()}}, &skipped), Catch::Contains("coco.annotations: expected an array"));
}

TEST_CASE("COCO import reads RLE masks, uncompressed and compressed, and keypoints", "[dashboard][annotation][coco]") {
  // Masks written by hand, runs down the columns starting outside. Image 1 (6 wide, 5 high):
  // a 3 x 2 rectangle at x 1..3, y 1..2 as plain counts; a plus-like region (x 1..3, y 1..4)
  // as the compressed string, whose later counts are differences, two of them negative ("N").
  // Image 2 (10 x 8): a 3 x 3 square at x 2..4, y 4..6, compressed with counts of two groups.
  json coco = {
      {"images", {{{"id", 1}, {"file_name", "a.png"}, {"width", 6}, {"height", 5}},
                  {{"id", 2}, {"file_name", "b.png"}, {"width", 10}, {"height", 8}}}},
      {"categories", {{{"id", 1}, {"name", "cup"}}, {{"id", 2}, {"name", "person"}}}},
      {"annotations",
       {{{"id", 1}, {"image_id", 1}, {"category_id", 1}, {"segmentation", {{"size", {5, 6}}, {"counts", {6, 2, 3, 2, 3, 2, 12}}}}},
        {{"id", 2}, {"image_id", 1}, {"category_id", 1}, {"segmentation", {{"size", {5, 6}}, {"counts", "6232NN;"}}}},
        {{"id", 3}, {"image_id", 2}, {"category_id", 1}, {"segmentation", {{"size", {8, 10}}, {"counts", "d035000T1"}}},
         {"bbox", {2, 4, 3, 3}}},
        {{"id", 4}, {"image_id", 2}, {"category_id", 2}, {"keypoints", json::array()}}}}};
  // A person: 17 keypoints, labelled ones between (3, 1) and (7, 7); the last two not labelled.
  json kp = json::array();
  for (int k = 0; k < 17; ++k) {
    int v = k >= 15 ? 0 : (k % 2 ? 1 : 2);
    kp.push_back(v ? 3 + k % 5 : 0), kp.push_back(v ? 1 + k % 7 : 0), kp.push_back(v);
  }
  coco["annotations"][3]["keypoints"] = kp;

  AnnotationStore store;
  auto imported = import_coco_frames(store, coco, 4);
  REQUIRE(imported.size() == 2);
  auto& a = imported[0];
  REQUIRE(a.size() == 2);
  auto bounds_of = [](const std::vector<std::array<double, 2>>& poly) {
    perception::Box2 b{1e9, 1e9, -1e9, -1e9};
    for (const auto& p : poly) b = {std::min(b.x0, p[0]), std::min(b.y0, p[1]), std::max(b.x1, p[0]), std::max(b.y1, p[1])};
    return b;
  };
  // Plain counts: the rectangle; its box covers the pixels, its outline runs through their centres.
  CHECK(a[0].label == "cup");
  CHECK(a[0].box.x0 == 1);
  CHECK(a[0].box.y0 == 1);
  CHECK(a[0].box.x1 == 4);
  CHECK(a[0].box.y1 == 3);
  CHECK(a[0].polygon.size() == 4);
  auto b0 = bounds_of(a[0].polygon);
  CHECK((b0.x0 == 1 && b0.y0 == 1 && b0.x1 == 3 && b0.y1 == 2));
  // The compressed string: the plus-like region.
  CHECK(a[1].box.x0 == 1);
  CHECK(a[1].box.y0 == 1);
  CHECK(a[1].box.x1 == 4);
  CHECK(a[1].box.y1 == 5);
  auto b1 = bounds_of(a[1].polygon);
  CHECK((b1.x0 == 1 && b1.y0 == 1 && b1.x1 == 3 && b1.y1 == 4));
  CHECK(a[1].polygon.size() > 4);  // not a rectangle
  auto& b = imported[1];
  REQUIRE(b.size() == 2);
  auto b2 = bounds_of(b[0].polygon);
  CHECK((b2.x0 == 2 && b2.y0 == 4 && b2.x1 == 4 && b2.y1 == 6));
  CHECK(b[0].box.x1 == 5);  // the given bbox
  // Keypoints: all 17 kept with their visibility; no bbox, so the labelled ones' bounds.
  CHECK(b[1].label == "person");
  REQUIRE(b[1].keypoints.size() == 17);
  CHECK(b[1].keypoints[0] == std::array<double, 3>{3, 1, 2});
  CHECK(b[1].keypoints[1] == std::array<double, 3>{4, 2, 1});
  CHECK(b[1].keypoints[16][2] == 0);
  CHECK(b[1].box.x0 == 3);
  CHECK(b[1].box.y0 == 1);
  CHECK(b[1].box.x1 == 7);
  CHECK(b[1].box.y1 == 7);
  // Keypoints go out again in the export and in the JSON the vision tool reads.
  json out = store.export_coco();
  json person;
  for (const auto& o : out["annotations"])
    if (o.contains("keypoints")) person = o;
  REQUIRE(person.is_object());
  CHECK(person["keypoints"] == kp);
  CHECK(person["num_keypoints"] == 15);
  CHECK(to_json(b[1])["keypoints"].size() == 17);
  CHECK(annotation_from_json(to_json(b[1]), "a").keypoints == b[1].keypoints);
  AnnotationStore again;
  REQUIRE(again.import_coco(out) == 4);
  CHECK(again.export_coco()["annotations"] == out["annotations"]);

  // Bad masks name the annotation and what is wrong; nothing is added.
  AnnotationStore other;
  json bad = coco;
  bad["annotations"][0]["segmentation"]["counts"] = {6, 2, 3};
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("annotations[id 1].segmentation.counts: the runs cover 11 pixels"));
  bad = coco;
  bad["annotations"][1]["segmentation"]["counts"] = "6232NN;~";
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("annotations[id 2].segmentation.counts: bad character"));
  bad = coco;
  bad["annotations"][1]["segmentation"]["counts"] = "6232NNd";  // ends inside a count
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("ends inside a count"));
  bad = coco;
  bad["annotations"][0]["segmentation"]["size"] = {6, 5};
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("annotations[id 1].segmentation.size: [6, 5] is not the image's [5, 6]"));
  bad = coco;
  bad["annotations"][0]["segmentation"]["counts"] = {30};
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("the mask is empty"));
  bad = coco;
  bad["annotations"][3]["keypoints"][2] = 5;
  REQUIRE_THROWS_WITH(other.import_coco(bad), Catch::Contains("keypoints[0]: visibility must be 0, 1 or 2"));
  CHECK(other.frames().empty());
}

TEST_CASE("propagation follows a moving box onto the next frames of the same source", "[dashboard][annotation][tracking]") {
  AnnotationStore store;
  auto f1 = store.add_frame(square_png(10, 10), "rec");
  auto other = store.add_frame(square_png(40, 30), "elsewhere");
  auto f2 = store.add_frame(square_png(14, 12), "rec");
  auto f3 = store.add_frame(square_png(18, 14), "rec");
  auto f4 = store.add_frame(square_png(22, 16), "rec");
  VisionAnnotation a = box("block", 9, 9, 23, 21);
  a.properties = {{"colour", "white"}};
  a.polygon = {{{9, 9}}, {{23, 9}}, {{23, 21}}};
  store.save_annotations(f1, {a});
  auto copies = store.propagate(f1, 2);
  REQUIRE(copies.size() == 2);
  CHECK(copies[0].frame_id == f2);
  CHECK(copies[1].frame_id == f3);
  CHECK(copies[0].box.x0 == Approx(13));
  CHECK(copies[0].box.y0 == Approx(11));
  CHECK(copies[1].box.x0 == Approx(17));
  CHECK(copies[1].box.y1 == Approx(25));
  CHECK(copies[1].polygon[1][0] == Approx(31));
  CHECK(copies[1].properties["colour"] == "white");
  auto src = store.annotations(f1)[0];
  CHECK(src.track_id == src.id);
  CHECK(copies[0].track_id == src.id);
  CHECK(store.annotations(other).empty());
  CHECK(store.annotations(f4).empty());
  // Again: the copies are replaced, not doubled.
  store.propagate(f1, 3);
  CHECK(store.annotations(f2).size() == 1);
  CHECK(store.annotations(f4).size() == 1);
  CHECK(store.annotations(f4)[0].box.x0 == Approx(21));
  REQUIRE_THROWS_AS(store.propagate(f1 + 100, 1), NotFoundError);
}

TEST_CASE("logical-form pairs: validated by the typed reader, exported as JSONL and parser ground truth",
          "[dashboard][annotation][lf]") {
  AnnotationStore store;
  auto id = store.add_logical_form("build a red cube", kBuildCube, "chat");
  CHECK(id > 0);
  // The stored form is canonical HEAD JSON.
  auto lfs = store.logical_forms();
  REQUIRE(lfs.size() == 1);
  CHECK(lfs[0].logical_form == dsl::to_json(dsl::parse_logical_form(kBuildCube)));
  CHECK(lfs[0].source == "chat");

  // A bad form is refused with the JSON path of the bad value; nothing is stored.
  json bad = kBuildCube;
  bad["action_sequence"][0]["location"] = {{"relative_direction", "SIDEWAYS"}};
  REQUIRE_THROWS_WITH(store.add_logical_form("build a cube sideways", bad), Catch::StartsWith("action_sequence[0].location"));
  REQUIRE_THROWS_WITH(store.add_logical_form("a|b", kBuildCube), Catch::Contains("utterance: must not contain '|'"));
  REQUIRE_THROWS_WITH(store.add_logical_form("ok", json::array()), Catch::Contains("logical_form: expected object"));
  CHECK(store.logical_forms().size() == 1);

  std::string jsonl = store.export_jsonl();
  json line = json::parse(jsonl.substr(0, jsonl.find('\n')));
  CHECK(line["utterance"] == "build a red cube");
  CHECK(line["logical_form"]["action_sequence"][0]["action_type"] == "BUILD");

  // The ground-truth lines load into the nlu/ground_truth parser and answer the utterance.
  auto dir = std::filesystem::temp_directory_path() / "droidlet_annotation_gt";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "gt.txt") << store.export_ground_truth(); }
  auto reg = ComponentRegistry::with_builtins();
  ComponentArgs args;
  args.base_dir = dir;
  args.json_path = "parser";
  auto parser = reg.of<nlu::SemanticParser>().create("nlu/ground_truth", args, json{{"path", "gt.txt"}}, "parser");
  json parsed = parser->parse("build a red cube");
  CHECK(parsed["action_sequence"][0]["action_type"] == "BUILD");
  CHECK(parsed["action_sequence"][0]["schematic"] == lfs[0].logical_form["action_sequence"][0]["schematic"]);
  std::filesystem::remove_all(dir);

  // JSONL imports back (all or nothing, naming the line).
  AnnotationStore other;
  CHECK(other.import_jsonl(jsonl + "\n" + jsonl) == 2);
  CHECK(other.export_jsonl() == jsonl + jsonl);
  std::string bad_line = json{{"utterance", "x"}, {"logical_form", bad}}.dump();
  REQUIRE_THROWS_WITH(other.import_jsonl(jsonl + bad_line + "\n"), Catch::StartsWith("line 2: action_sequence[0].location"));
  REQUIRE_THROWS_WITH(other.import_jsonl("{\"utterance\": 3}"), Catch::Contains("line 1: utterance: expected string"));
  {
    // With a list for the bad lines: each is named with its reason, the others go in.
    AnnotationStore third;
    std::vector<std::string> skipped;
    CHECK(third.import_jsonl("{]\n" + jsonl + bad_line + "\n\xff\xfe\n", &skipped) == 1);
    REQUIRE(skipped.size() == 3);
    CHECK_THAT(skipped[0], Catch::StartsWith("line 1: invalid JSON"));
    CHECK_THAT(skipped[1], Catch::StartsWith("line 3: action_sequence[0].location"));
    CHECK_THAT(skipped[2], Catch::StartsWith("line 4: invalid JSON"));
    CHECK(third.logical_forms().size() == 1);
  }
  CHECK(other.logical_forms().size() == 2);
  CHECK(other.remove_logical_form(other.logical_forms()[0].id));
  CHECK_FALSE(other.remove_logical_form(12345));
}

TEST_CASE("programs are named, described, validated and replaced by name", "[dashboard][annotation][program]") {
  AnnotationStore store;
  auto id = store.save_program("red cube", "build a red cube", kBuildCube);
  CHECK(store.save_program("red cube", "builds a red cube in front of me", kBuildCube) == id);
  auto p = store.program(id);
  REQUIRE(p);
  CHECK(p->description == "builds a red cube in front of me");
  CHECK(p->logical_form["dialogue_type"] == "HUMAN_GIVE_COMMAND");
  CHECK(store.programs().size() == 1);
  CHECK_FALSE(store.program(id + 1));
  REQUIRE_THROWS_WITH(store.save_program("", "x", kBuildCube), Catch::Contains("name: must not be empty"));
  REQUIRE_THROWS_WITH(store.save_program("noop", "x", json{{"dialogue_type", "NOOP"}}),
                      Catch::Contains("logical_form.action_sequence"));
}

namespace {
HttpResponse call(AnnotationStore& store, const std::string& method, const std::string& path, const std::string& body = "",
                  const std::string& query = "", std::function<std::string()> live = {}) {
  HttpRequest r;
  r.method = method;
  r.path = path;
  r.body = body;
  r.query = query;
  return handle_annotation_request(store, r, live);
}
json body_of(const HttpResponse& r) { return json::parse(r.body); }
}  // namespace

TEST_CASE("annotation routes: JSON in and out, 400 naming what is wrong", "[dashboard][annotation][routes]") {
  AnnotationStore store;
  // Frames: upload raw PNG bytes, or capture the live camera frame.
  auto up = call(store, "POST", "/api/annotations/frames", square_png(10, 10), "source=rec");
  REQUIRE(up.status == 201);
  auto id = body_of(up)["frame"]["id"].get<std::int64_t>();
  CHECK(body_of(up)["frame"]["source"] == "rec");
  CHECK(call(store, "POST", "/api/annotations/frames/capture").status == 404);
  auto live = call(store, "POST", "/api/annotations/frames/capture", "", "", [] { return square_png(14, 12); });
  REQUIRE(live.status == 201);
  CHECK(body_of(live)["frame"]["source"] == "live");
  auto png = call(store, "GET", "/api/annotations/frames/" + std::to_string(id) + ".png");
  CHECK(png.content_type == "image/png");
  CHECK(png.body == square_png(10, 10));
  CHECK(body_of(call(store, "GET", "/api/annotations/frames", "", "source=rec"))["frames"].size() == 1);

  // Save boxes, read them back, export COCO.
  std::string path = "/api/annotations/frames/" + std::to_string(id) + "/annotations";
  auto saved = call(store, "PUT", path, R"({"annotations": [{"label": "cube", "box": [9, 9, 23, 21], "properties": {"colour": "white"}}]})");
  REQUIRE(saved.status == 200);
  CHECK(body_of(saved)["annotations"][0]["label"] == "cube");
  auto coco = body_of(call(store, "GET", "/api/annotations/export/coco"));
  REQUIRE(coco["annotations"].size() == 1);
  CHECK(coco["annotations"][0]["bbox"] == json{9.0, 9.0, 14.0, 12.0});

  // Bad bodies: 400 with the problem named; nothing changes.
  auto bad_json = call(store, "PUT", path, "{not json");
  CHECK(bad_json.status == 400);
  CHECK_THAT(body_of(bad_json)["error"].get<std::string>(), Catch::StartsWith("body: invalid JSON at byte 3: "));
  auto bad_box = call(store, "PUT", path, R"({"annotations": [{"label": "cube", "box": [9, 9]}]})");
  CHECK(bad_box.status == 400);
  CHECK(body_of(bad_box)["path"] == "body.annotations[0].box");
  CHECK(call(store, "PUT", path, R"({"annotations": 3})").status == 400);
  CHECK(store.annotations(id).size() == 1);
  CHECK(call(store, "GET", "/api/annotations/frames/abc").status == 400);
  CHECK(call(store, "GET", "/api/annotations/frames/999").status == 404);
  CHECK(call(store, "GET", "/api/annotations/nothing").status == 404);
  CHECK(call(store, "POST", "/api/annotations/frames", std::string(kMaxAnnotationBody + 1, 'x')).status == 413);
  CHECK(call(store, "POST", "/api/annotations/frames", "not an image").status == 400);

  // Propagation over HTTP.
  auto prop = call(store, "POST", "/api/annotations/frames/" + std::to_string(id) + "/propagate", R"({"count": 2})");
  REQUIRE(prop.status == 200);
  CHECK(body_of(prop)["annotations"].empty());  // the live frame is another source
  CHECK(call(store, "POST", "/api/annotations/frames/" + std::to_string(id) + "/propagate", R"({"count": "two"})").status == 400);

  // Logical forms: validate, save, export.
  json good = {{"utterance", "build a red cube"}, {"logical_form", kBuildCube}};
  auto v = call(store, "POST", "/api/annotations/validate", good.dump());
  CHECK(v.status == 200);
  CHECK(body_of(v)["ok"] == true);
  json bad = good;
  bad["logical_form"]["action_sequence"][0]["action_type"] = "FLY";
  auto rejected = call(store, "POST", "/api/annotations/logical_forms", bad.dump());
  CHECK(rejected.status == 400);
  CHECK(body_of(rejected)["path"] == "action_sequence[0].action_type");
  CHECK(call(store, "POST", "/api/annotations/logical_forms", R"({"logical_form": {}})").status == 400);
  auto ok = call(store, "POST", "/api/annotations/logical_forms", good.dump());
  REQUIRE(ok.status == 201);
  CHECK(body_of(call(store, "GET", "/api/annotations/logical_forms"))["logical_forms"].size() == 1);
  auto jsonl = call(store, "GET", "/api/annotations/export/jsonl");
  CHECK(json::parse(jsonl.body)["utterance"] == "build a red cube");
  auto gt = call(store, "GET", "/api/annotations/export/ground_truth");
  CHECK(gt.body.rfind("build a red cube|{", 0) == 0);
  CHECK(body_of(call(store, "POST", "/api/annotations/import/jsonl", jsonl.body))["added"] == 1);
  CHECK(call(store, "POST", "/api/annotations/import/jsonl", "{]").status == 400);
  CHECK(body_of(call(store, "POST", "/api/annotations/import/coco", coco.dump()))["added"] == 1);
  CHECK(call(store, "POST", "/api/annotations/import/coco", "[]").status == 400);
  auto del = call(store, "DELETE", "/api/annotations/logical_forms/" + body_of(ok)["id"].dump());
  CHECK(del.status == 200);
  CHECK(store.logical_forms().size() == 1);
  // One bad record is reported and the rest imported; nothing readable at all is a 400.
  auto partial = body_of(call(store, "POST", "/api/annotations/import/jsonl", "{]\n" + jsonl.body));
  CHECK(partial["added"] == 1);
  REQUIRE(partial["skipped"].size() == 1);
  CHECK(partial["skipped"][0].get<std::string>().rfind("line 1: invalid JSON", 0) == 0);
  json coco_bad = coco;
  coco_bad["annotations"].push_back({{"id", 50}, {"image_id", 12345}, {"category_id", 1}});
  auto partial_coco = body_of(call(store, "POST", "/api/annotations/import/coco", coco_bad.dump()));
  CHECK(partial_coco["added"] == 1);
  CHECK(partial_coco["skipped"] == json::array({"annotations[1]: unknown image_id 12345"}));

  // Programs.
  auto prog = call(store, "POST", "/api/annotations/programs",
                   json{{"name", "cube"}, {"description", "build a red cube"}, {"logical_form", kBuildCube}}.dump());
  REQUIRE(prog.status == 201);
  CHECK(body_of(call(store, "GET", "/api/annotations/programs"))["programs"].size() == 1);
  CHECK(call(store, "POST", "/api/annotations/programs", R"({"name": 3})").status == 400);
}

namespace {
struct LfRecorder : AgentObserver {
  std::vector<json> forms;
  void on_event(const AgentEvent& e) override {
    if (e.kind == EventKind::kLogicalForm) forms.push_back(e.data);
  }
};
}  // namespace

TEST_CASE("annotation routes refuse bodies nested too deep with 400, naming the path", "[dashboard][annotation][routes][reliability]") {
  AnnotationStore store(":memory:");
  // filters nested 5,000 deep: read by the bounded reader, never walked recursively.
  std::string lf = R"({"dialogue_type":"GET_MEMORY","filters":)";
  for (int i = 0; i < 5000; ++i) lf += R"({"filters":)";
  lf += "{}";
  for (int i = 0; i < 5000; ++i) lf += "}";
  lf += "}";
  auto r = call(store, "POST", "/api/annotations/validate", R"({"logical_form":)" + lf + "}");
  CHECK(r.status == 400);
  CHECK_THAT(body_of(r)["error"].get<std::string>(), Catch::Contains("nested deeper than 64 levels") &&
                                                         Catch::Contains("logical_form.filters.filters"));
  CHECK(call(store, "POST", "/api/annotations/import/coco", std::string(100000, '[') + std::string(100000, ']')).status == 400);
  CHECK(call(store, "POST", "/api/annotations/import/jsonl", std::string(100000, '[') + std::string(100000, ']')).status == 400);
  CHECK(call(store, "POST", "/api/annotations/validate", R"({"logical_form": {"dialogue_type": 1e400}})").status == 400);
}

TEST_CASE("running a program hands its logical form to the controller without parsing", "[dashboard][annotation][program]") {
  AnnotationStore store;
  Agent agent;
  auto dm = std::make_shared<dialogue::DialogueManager>();
  int parsed = 0;
  dm->set_parser([&](const std::string&, const std::vector<std::string>&) {
    ++parsed;
    return json{{"dialogue_type", "NOOP"}};
  });
  agent.set_controller(dm);
  auto rec = std::make_shared<LfRecorder>();
  agent.add_observer(rec);
  auto id = store.save_program("cube", "build a red cube", kBuildCube);
  HttpRequest r;
  r.method = "POST";
  r.path = "/api/annotations/programs/" + std::to_string(id) + "/run";
  r.body = R"({"speaker": "ann"})";
  auto res = run_program_request(store, agent, r);
  REQUIRE(res.status == 200);
  CHECK(json::parse(res.body)["queued"] == true);
  agent.run(2);
  CHECK(parsed == 0);
  REQUIRE(rec->forms.size() == 1);
  CHECK(rec->forms[0]["speaker"] == "ann");
  CHECK(rec->forms[0]["chat"] == "build a red cube");
  CHECK(rec->forms[0]["logical_form"]["action_sequence"][0]["action_type"] == "BUILD");
  r.path = "/api/annotations/programs/77/run";
  CHECK(run_program_request(store, agent, r).status == 404);
  r.path = "/api/annotations/programs/" + std::to_string(id) + "/run";
  r.body = "{bad";
  CHECK(run_program_request(store, agent, r).status == 400);
}

TEST_CASE("a recording's frames become stored frames to annotate and propagate over", "[dashboard][annotation][recording]") {
  auto dir = std::filesystem::temp_directory_path() / "droidlet_annotation_recording";
  std::filesystem::remove_all(dir);
  {
    perception::Recorder rec(dir);
    for (int k = 0; k < 3; ++k) {
      Observation obs;
      obs.frame_id = 10 + k;
      obs.time = k * 0.5;
      RgbdFrame f;
      f.rgb = Image::make(64, 48, 3, PixelType::kU8);
      for (int y = 10; y < 20; ++y)
        for (int x = 10 + 4 * k; x < 22 + 4 * k; ++x) f.rgb.at<std::uint8_t>(x, y, 0) = 255;
      obs.rgbd = f;
      rec.write(obs);
    }
  }
  AnnotationStore store;
  auto ids = store.import_recording(dir);
  REQUIRE(ids.size() == 3);
  auto frames = store.frames("droidlet_annotation_recording");
  REQUIRE(frames.size() == 3);
  CHECK(frames[1].meta["frame_id"] == 11);
  CHECK(frames[0].width == 64);
  store.save_annotations(ids[0], {box("block", 9, 9, 23, 21)});
  auto copies = store.propagate(ids[0], 5);
  REQUIRE(copies.size() == 2);
  CHECK(copies[1].box.x0 == Approx(17));
  REQUIRE_THROWS_AS(store.import_recording(dir / "missing"), NotFoundError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("misparse queue: a chat the agent did not understand is queued, its label teaches the agent at once",
          "[dashboard][annotation][misparse]") {
  auto store = std::make_shared<AnnotationStore>();
  Agent agent;
  auto dm = std::make_shared<dialogue::DialogueManager>();
  agent.set_controller(dm);
  // Wired as the example agents wire it: one ground-truth table the manager teaches.
  auto table = std::make_shared<nlu::GroundTruthTable>();
  std::shared_ptr<nlu::SemanticParser> parser = nlu::make_default_parser(table);
  dm->set_parser([parser](const std::string& t, const std::vector<std::string>& h) { return parser->parse(t, h); });
  dm->set_teacher([table](const std::string& t, const json& lf) { table->add(t, lf); });
  auto rec = std::make_shared<LfRecorder>();
  agent.add_observer(rec);
  DashboardConfig config;
  config.port = 0;
  DashboardServer server(agent, config);  // never started: the queue needs only its routes and broadcast
  install_misparse_queue(server, store, *dm);

  agent.push_chat(Chat{"ann", "florp zibble", 0, 0, std::nullopt});
  agent.run(2);
  auto open = store->misparses("open");
  REQUIRE(open.size() == 1);
  CHECK(open[0].utterance == "florp zibble");
  CHECK(open[0].speaker == "ann");
  CHECK(open[0].reason == "noop");
  CHECK(open[0].outcome == "no reading");
  CHECK(open[0].parse == nlu::noop());
  auto listed = body_of(call(*store, "GET", "/api/annotations/misparses", "", "status=open"));
  REQUIRE(listed["misparses"].size() == 1);
  CHECK(listed["misparses"][0]["utterance"] == "florp zibble");
  CHECK(call(*store, "GET", "/api/annotations/misparses", "", "status=maybe").status == 400);

  HttpRequest r;
  r.method = "POST";
  r.path = "/api/annotations/misparses/" + std::to_string(open[0].id) + "/label";
  // A label the typed reader refuses: 400 naming the path; nothing is taught or stored.
  r.body = R"({"logical_form": {"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "DANCE", "bogus": 1}]}})";
  auto bad = label_misparse_request(*store, *dm, r);
  CHECK(bad.status == 400);
  CHECK_THAT(bad.body, Catch::Contains("bogus"));
  CHECK(table->size() == 0);
  CHECK(store->misparses("open").size() == 1);

  r.body = R"({"logical_form": {"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "DANCE"}]}})";
  auto ok = label_misparse_request(*store, *dm, r);
  REQUIRE(ok.status == 200);
  CHECK(body_of(ok)["taught"] == true);
  CHECK(body_of(ok)["misparse"]["status"] == "labelled");
  CHECK(store->misparses("open").empty());
  CHECK(store->logical_forms().back().source == "misparse");
  CHECK(store->export_jsonl("misparse").find("\"utterance\":\"florp zibble\"") != std::string::npos);
  CHECK(store->export_jsonl("editor").empty());

  // The same chat again, same agent: parsed to the label, no new misparse.
  rec->forms.clear();
  agent.push_chat(Chat{"ann", "Florp zibble", 0, 0, std::nullopt});
  agent.run(2);
  REQUIRE(rec->forms.size() == 1);
  CHECK(rec->forms[0]["logical_form"]["action_sequence"][0]["action_type"] == "DANCE");
  CHECK(store->misparses().size() == 1);

  // Unknown ids and dismissal.
  r.path = "/api/annotations/misparses/99/label";
  CHECK(label_misparse_request(*store, *dm, r).status == 404);
  agent.push_chat(Chat{"ann", "wib wob wub", 0, 0, std::nullopt});
  agent.run(2);
  auto second = store->misparses("open");
  REQUIRE(second.size() == 1);
  auto dismissed = call(*store, "POST", "/api/annotations/misparses/" + std::to_string(second[0].id) + "/dismiss");
  CHECK(dismissed.status == 200);
  CHECK(body_of(dismissed)["status"] == "dismissed");
  CHECK(store->misparses("open").empty());
  CHECK(call(*store, "POST", "/api/annotations/misparses/77/dismiss").status == 404);
}

TEST_CASE("misparse rows follow the offer's outcome", "[dashboard][annotation][misparse]") {
  AnnotationStore store;
  StoredMisparse m;
  m.utterance = "bot, flatten that";
  m.speaker = "ann";
  m.parse = nlu::noop();
  m.reason = "noop";
  m.reading = nullptr;
  m.outcome = "offered";
  auto id = store.add_misparse(m);
  REQUIRE(store.update_misparse(id, "confirmed", kBuildCube, "relaxed rule parse"));
  auto back = store.misparse(id);
  REQUIRE(back);
  CHECK(back->outcome == "confirmed");
  CHECK(back->reading == kBuildCube);
  CHECK(back->status == "open");
  CHECK_FALSE(store.update_misparse(999, "declined", nullptr, ""));
  m.utterance = "a|b";
  CHECK_THROWS_AS(store.add_misparse(m), ParseError);
  REQUIRE_THROWS_WITH(store.label_misparse(999, kBuildCube), Catch::Contains("misparse 999"));
  // JSONL with "text" instead of "utterance" (droidlet's field name) imports too.
  CHECK(store.import_jsonl(R"({"text": "build a red cube", "logical_form": )" + kBuildCube.dump() + "}\n") == 1);
}
