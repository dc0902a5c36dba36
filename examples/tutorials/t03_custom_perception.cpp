// Tutorial 3: subclass PerceptionModule. A module is a function from an observation to outputs;
// it never writes memory. Here an observer counts what the module reports.
#include <droidlet/droidlet.hpp>

#include <cstdio>

// "Sees" a red thing on even steps.
class RedThingSpotter : public droidlet::perception::PerceptionModule {
 public:
  RedThingSpotter() : PerceptionModule("red_spotter", Config{2}) {}

 protected:
  droidlet::perception::PerceptionOutput on_perceive(const droidlet::perception::PerceptionContext& ctx) override {
    droidlet::perception::PerceptionOutput out;
    droidlet::perception::ObjectPercept obj;
    obj.label = "ball";
    obj.colour = "red";
    obj.position = {double(ctx.step), 0, 1};
    out.objects.push_back(obj);
    return out;
  }
};

// Outputs go to the agent's writer; this one just counts them.
class CountingWriter : public droidlet::perception::OutputWriter {
 public:
  int red = 0;

 protected:
  void on_commit(droidlet::AgentContext&, const droidlet::perception::PerceptionOutput& out) override {
    for (const auto& o : out.objects) red += o.colour == "red";
  }
};

int main() {
  droidlet::Agent agent;
  auto writer = std::make_shared<CountingWriter>();
  agent.add_perception(std::make_shared<RedThingSpotter>());
  agent.set_perception_writer(writer);
  agent.run(4);  // steps 0 and 2 are due
  std::printf("memory-free agent saw %d red things\n", writer->red);
  return writer->red == 2 ? 0 : 1;
}
