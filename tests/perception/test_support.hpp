#pragma once
// Shared helpers of the perception tests: real photos from Debian packages, zoo availability.
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "droidlet/core/component.hpp"
#include "droidlet/perception/zoo.hpp"
#include "perception/cv_util.hpp"

namespace test_support {

/// Default construction arguments for modules built directly in tests.
inline const droidlet::ComponentArgs& no_args() {
  static const droidlet::ComponentArgs a;
  return a;
}

/// A photo of Debian's darknet package (dog.jpg, person.jpg in /usr/share/darknet/data/) or
/// facedetect (grace_hopper_512x512.jpg in /usr/share/doc/facedetect/examples/); "" when absent.
/// When $DROIDLET_PHOTO_DIR is set, only it is searched (the photo directly in it, or under the
/// packages' paths inside it), for systems whose dpkg excludes /usr/share/doc: extract there with
/// `apt-get download facedetect && dpkg-deb -x facedetect_*.deb DIR`. A directory that does not
/// hold the photo makes the test fail, never falls back to the system's.
inline std::string photo(const std::string& name) {
  std::vector<std::filesystem::path> candidates;
  if (const char* d = std::getenv("DROIDLET_PHOTO_DIR"); d && *d) {
    for (const char* sub : {"", "usr/share/doc/facedetect/examples/", "usr/share/darknet/data/"})
      candidates.push_back(std::filesystem::path(d) / sub / name);
  } else {
    for (const char* dir : {"/usr/share/darknet/data/", "/usr/share/doc/facedetect/examples/"})
      candidates.push_back(std::filesystem::path(dir) / name);
  }
  for (const auto& p : candidates)
    if (std::filesystem::exists(p)) return p.string();
  return "";
}

/// True when the caller opted out of the data check (DROIDLET_ALLOW_MISSING_DATA=1, for a machine
/// that cannot install the packages or fetch the zoo); the launcher and CI never set it, and
/// `./droidlet test` unsets it.
inline bool missing_data_allowed() {
  const char* v = std::getenv("DROIDLET_ALLOW_MISSING_DATA");
  return v && std::string(v) == "1";
}

/// True when the zoo model `id` has been fetched (the CTest fixture fetches them).
inline bool have_model(const std::string& id) { return droidlet::perception::ModelZoo::standard().available(id); }

}  // namespace test_support

// A test whose data is missing fails naming the fix; it is skipped (with a warning) only when
// the caller opted out with DROIDLET_ALLOW_MISSING_DATA=1.
#define REQUIRE_PHOTO(var, name)                                                                  \
  const std::string var = test_support::photo(name);                                             \
  if (var.empty()) {                                                                              \
    if (test_support::missing_data_allowed()) {                                                   \
      WARN("SKIPPED: photo " name " not found (DROIDLET_ALLOW_MISSING_DATA=1)");                  \
      return;                                                                                     \
    }                                                                                             \
    FAIL("photo " name " not found" + std::string(std::getenv("DROIDLET_PHOTO_DIR")               \
                                                      ? " in $DROIDLET_PHOTO_DIR"                 \
                                                      : "") +                                     \
         ": apt-get install darknet facedetect (or set DROIDLET_PHOTO_DIR to a folder holding it)"); \
  }
#define REQUIRE_MODEL(id)                                                                         \
  if (!test_support::have_model(id)) {                                                            \
    if (test_support::missing_data_allowed()) {                                                   \
      WARN("SKIPPED: zoo model " id " not fetched (DROIDLET_ALLOW_MISSING_DATA=1)");              \
      return;                                                                                     \
    }                                                                                             \
    FAIL("zoo model " id " not fetched: ./droidlet zoo fetch " id);                               \
  }
