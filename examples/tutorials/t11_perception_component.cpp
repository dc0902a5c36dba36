// Tutorial 11: a perception module as a component (docs/writing_a_perception_module.md): a Config
// read strictly, registered by id so an agent's JSON can name it, and developed on a recording.
#include <cstdio>
#include <droidlet/droidlet.hpp>
#include <droidlet/perception/recording.hpp>
#include <filesystem>

#include "droidlet/perception/perception_module.hpp"

class RedThings : public droidlet::perception::PerceptionModule {
 public:
  struct Config {
    int every = 1;  // run every N agent steps
    double min_area = 100;
    void load(droidlet::ConfigReader& r) {  // strict: unknown keys are errors with a JSON path
      r.get("every", every).get("min_area", min_area);
    }
  };
  RedThings(const droidlet::ComponentArgs& args, Config c)
      : PerceptionModule(args.name, PerceptionModule::Config{c.every}), config_(c) {}

 protected:
  droidlet::perception::PerceptionOutput on_perceive(
      const droidlet::perception::PerceptionContext& ctx) override {
    droidlet::perception::PerceptionOutput out;
    if (!ctx.observation.rgbd) return out;  // no camera this step: nothing to say
    const droidlet::Image& rgb = ctx.observation.rgbd->rgb;
    int red = 0;  // clearly red pixels
    for (int y = 0; y < rgb.height; ++y)
      for (int x = 0; x < rgb.width; ++x) {
        const std::uint8_t* p = rgb.data->data() + y * rgb.stride() + x * 3;
        red += p[0] > 150 && p[1] < 80 && p[2] < 80;
      }
    if (red < config_.min_area) return out;  // too small to be a thing
    droidlet::perception::ObjectPercept thing;
    thing.label = "thing";
    thing.colour = "red";
    out.objects.push_back(thing);
    return out;
  }

 private:
  Config config_;
};

using droidlet::Observation;
using droidlet::perception::PerceptionModule;
using droidlet::perception::PerceptionOutput;

namespace {
// Frame `id`: a 20 x 20 camera image with a red square of side `side` in a corner (the recorder
// names a frame's files by its frame_id, so each frame needs its own).
Observation frame_with_red_square(std::uint64_t id, int side) {
  Observation o;
  o.frame_id = id;
  droidlet::RgbdFrame f;
  f.rgb = droidlet::Image::make(20, 20, 3, droidlet::PixelType::kU8);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) (*f.rgb.data)[y * f.rgb.stride() + x * 3] = 200;
  o.rgbd = f;
  return o;
}
}  // namespace

int main() {
  droidlet::ComponentRegistry registry = droidlet::ComponentRegistry::with_builtins();
  registry.of<PerceptionModule>("perception module")
      .add<RedThings>("mine/red_things", "red regions", {"heuristic"});

  // The agent JSON names it by id; a misspelt key is an error naming its path.
  auto agent = droidlet::Agent::from_json(
      registry,
      nlohmann::json::parse(
          R"({"perception": [{"type": "mine/red_things", "config": {"min_area": 50}}]})"));
  std::printf("built from JSON: %zu perception module\n", agent->perception().size());
  try {
    droidlet::Agent::from_json(
        registry,
        nlohmann::json::parse(
            R"({"perception": [{"type": "mine/red_things", "config": {"min_aera": 5}}]})"));
  } catch (const droidlet::ConfigError& e) {
    std::printf("rejected: %s\n", e.what());
  }

  // Record two frames (a big red square, a small one), then replay them through a module.
  const std::filesystem::path dir = "run1";
  std::filesystem::remove_all(dir);
  {
    Observation observation = frame_with_red_square(0, 12);
    // RGB as PNG, depth/segmentation raw, the rest JSON lines
    droidlet::perception::Recorder rec("run1");
    rec.write(observation);
    rec.write(frame_with_red_square(1, 5));
  }
  droidlet::ComponentArgs args;
  args.name = "red_things";
  RedThings my_module(args, RedThings::Config{});
  int seen = 0;
  droidlet::perception::Replayer replay("run1");
  replay.run({&my_module}, [&](const Observation& o, const PerceptionOutput& out) {
    seen += out.objects.size();
  });
  std::filesystem::remove_all(dir);
  std::printf("replayed %zu frames: %d red thing(s)\n", replay.size(), seen);
  return seen == 1 && replay.size() == 2 ? 0 : 1;
}
