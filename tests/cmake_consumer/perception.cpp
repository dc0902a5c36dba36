// A user's program on droidlet::perception alone: the heuristic colour detector finds a red
// square in an image, and the component's modules join the core's registry.
#include <cstdio>
#include <droidlet/perception/detectors.hpp>
#include <droidlet/perception/perception.hpp>

int main() {
  using namespace droidlet;
  Image rgb = Image::make(64, 48, 3, PixelType::kU8);
  for (int y = 10; y < 30; ++y)
    for (int x = 20; x < 44; ++x)
      (*rgb.data)[(static_cast<std::size_t>(y) * 64 + x) * 3] = 230;  // red
  perception::ColourBlobDetector detector(ComponentArgs{}, {});
  auto found = detector.detect(rgb);
  ComponentRegistry registry = ComponentRegistry::with_builtins();
  perception::register_components(registry);
  bool registered = registry.of<perception::PerceptionModule>().contains("perception/colour_blobs");
  bool ok = found.size() == 1 && found[0].colour == "red" && registered;
  std::printf("%s (%zu blob%s: %s)\n", ok ? "consumer ok" : "consumer FAILED", found.size(),
              found.size() == 1 ? "" : "s", found.empty() ? "-" : found[0].colour.c_str());
  return ok ? 0 : 1;
}
