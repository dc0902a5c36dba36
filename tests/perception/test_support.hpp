#pragma once
// Shared helpers of the perception tests: real photos from Debian packages, zoo availability.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/perception/zoo.hpp"
#include "perception/cv_util.hpp"

namespace test_support {

/// Default construction arguments for modules built directly in tests.
inline const droidlet::ComponentArgs& no_args() {
  static const droidlet::ComponentArgs a;
  return a;
}

/// A photo of Debian's darknet package (dog.jpg, person.jpg) or facedetect (grace_hopper_512x512.jpg);
/// "" when the package is not installed (the launcher installs both). $DROIDLET_PHOTO_DIR is
/// searched first, for systems whose dpkg excludes /usr/share/doc (extract facedetect there with
/// `apt-get download facedetect && dpkg-deb -x facedetect_*.deb DIR`).
inline std::string photo(const std::string& name) {
  if (const char* d = std::getenv("DROIDLET_PHOTO_DIR"); d && *d)
    for (const char* sub : {"", "usr/share/doc/facedetect/examples/", "usr/share/darknet/data/"})
      if (std::filesystem::exists(std::filesystem::path(d) / sub / name)) return (std::filesystem::path(d) / sub / name).string();
  for (const char* dir : {"/usr/share/darknet/data/", "/usr/share/doc/facedetect/examples/"}) {
    std::string p = std::string(dir) + name;
    if (std::filesystem::exists(p)) return p;
  }
  return "";
}

/// True when the zoo model `id` has been fetched (the CTest fixture fetches them).
inline bool have_model(const std::string& id) { return droidlet::perception::ModelZoo::standard().available(id); }

}  // namespace test_support

#define REQUIRE_PHOTO(var, name)                                                   \
  const std::string var = test_support::photo(name);                              \
  if (var.empty()) {                                                               \
    SUCCEED("photo " name " not installed (apt-get install darknet facedetect)"); \
    return;                                                                        \
  }
#define REQUIRE_MODEL(id)                                                          \
  if (!test_support::have_model(id)) {                                            \
    SUCCEED("zoo model " id " not fetched (./droidlet zoo fetch " id ")");        \
    return;                                                                        \
  }
