#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "droidlet/perception/faces.hpp"
#include "test_support.hpp"

using namespace droidlet;
using namespace droidlet::perception;

namespace {
// The same portrait shifted, darkened and mirrored: a new photo of the same face.
Image altered(const Image& img) {
  cv::Mat src = perception::detail::as_mat(img, "test"), out;
  cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, 12, 0, 1, -9);
  cv::warpAffine(src, out, m, src.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  out.convertTo(out, -1, 0.8, 0);
  cv::flip(out, out, 1);
  Image r = Image::make(img.width, img.height, 3, PixelType::kU8);
  out.copyTo(perception::detail::as_mat(r, "test"));
  return r;
}
Image crop(const Image& img, Box2 b) { return crop_face(img, b, 0.0); }
}  // namespace

TEST_CASE("BlazeFace finds the face on the Grace Hopper portrait and none on a landscape") {
  REQUIRE_PHOTO(path, "grace_hopper_512x512.jpg");
  REQUIRE_PHOTO(dog, "dog.jpg");
  REQUIRE_MODEL("blazeface_front");
  FaceDetector::Config c;
  c.backend = "blazeface";
  FaceDetector det(test_support::no_args(), c);
  auto faces = det.detect(perception::detail::read_image(path));
  REQUIRE(faces.size() == 1);
  const Box2& b = faces[0].box;
  // Her face spans roughly x 150..360, y 90..330 on the 512x512 portrait (drawn by hand).
  CHECK(perception::detail::iou(b, Box2{150, 90, 360, 330}) > 0.4);
  CHECK(faces[0].confidence > 0.8);
  CHECK(det.detect(perception::detail::read_image(dog)).empty());
}

TEST_CASE("the cascade fallback finds the Grace Hopper face") {
  REQUIRE_PHOTO(path, "grace_hopper_512x512.jpg");
  FaceDetector::Config c;
  c.backend = "cascade";
  FaceDetector det(test_support::no_args(), c);
  CHECK(det.backend() == "cascade");
  auto faces = det.detect(perception::detail::read_image(path));
  REQUIRE(faces.size() >= 1);
  CHECK(perception::detail::iou(faces[0].box, Box2{150, 90, 360, 330}) > 0.3);
}

TEST_CASE("a bad face detector backend is a config error naming it") {
  FaceDetector::Config c;
  nlohmann::json j = {{"backend", "magic"}};
  CHECK_THROWS_WITH(load_config<FaceDetector::Config>(j, "perception[0].config"),
                    Catch::Contains("perception[0].config.backend") && Catch::Contains("magic"));
}

TEST_CASE("face recognition tells the gallery face from a different one") {
  REQUIRE_PHOTO(path, "grace_hopper_512x512.jpg");
  REQUIRE_PHOTO(person, "person.jpg");
  for (std::string backend : {"faceres", "lbph"}) {
    if (backend == "faceres" && !test_support::have_model("faceres")) continue;
    FaceRecognizer::Config c;
    c.backend = backend;
    c.detector.backend = "cascade";
    FaceRecognizer rec(test_support::no_args(), c);
    INFO(backend);
    Image grace = perception::detail::read_image(path);
    auto faces = rec.detector().detect(grace);
    REQUIRE(!faces.empty());
    CHECK(!rec.identify(crop_face(grace, faces[0].box)).ok());  // empty gallery
    rec.enroll("grace", crop_face(grace, faces[0].box));
    Image again = altered(grace);
    auto faces2 = rec.detector().detect(again);
    REQUIRE(!faces2.empty());
    auto same = rec.identify(crop_face(again, faces2[0].box));
    if (!same.ok()) FAIL(same.error().message);
    CHECK(same.value().first == "grace");
    // A different face: the horse's head in darknet's person photo.
    auto other = rec.identify(crop(perception::detail::read_image(person), Box2{400, 245, 480, 345}));
    if (other.ok()) FAIL("other face identified, score " << other.value().second);
    if (!other.ok()) CHECK(other.error().code == ErrorCode::kNotFound);
  }
}
