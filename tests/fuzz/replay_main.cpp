// Runs fuzz harnesses over corpus files in the ordinary (gcc) build: `droidlet_fuzz_replay NAME
// DIR_OR_FILE...` feeds every file to harness NAME once. The seed corpora and every crash input
// kept in tests/fuzz/corpus/NAME/ replay in ctest, so a fixed crash stays fixed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#define DROIDLET_FUZZ_DECLARE(name) int droidlet_fuzz_##name(const std::uint8_t*, std::size_t);
DROIDLET_FUZZ_DECLARE(dsl_reader)
DROIDLET_FUZZ_DECLARE(semantic_parser)
DROIDLET_FUZZ_DECLARE(filters_query)
DROIDLET_FUZZ_DECLARE(scenario)
DROIDLET_FUZZ_DECLARE(agent_config)
DROIDLET_FUZZ_DECLARE(annotation_routes)
DROIDLET_FUZZ_DECLARE(coco_import)
DROIDLET_FUZZ_DECLARE(json_message)
DROIDLET_FUZZ_DECLARE(model_file)

int main(int argc, char** argv) {
  using Harness = int (*)(const std::uint8_t*, std::size_t);
  const std::map<std::string, Harness> harnesses = {
      {"dsl_reader", droidlet_fuzz_dsl_reader},       {"semantic_parser", droidlet_fuzz_semantic_parser},
      {"filters_query", droidlet_fuzz_filters_query}, {"scenario", droidlet_fuzz_scenario},
      {"agent_config", droidlet_fuzz_agent_config},   {"annotation_routes", droidlet_fuzz_annotation_routes},
      {"coco_import", droidlet_fuzz_coco_import},     {"json_message", droidlet_fuzz_json_message},
      {"model_file", droidlet_fuzz_model_file}};
  if (argc < 3 || !harnesses.count(argv[1])) {
    std::fprintf(stderr, "usage: droidlet_fuzz_replay NAME DIR_OR_FILE...\nharnesses:");
    for (const auto& [n, _] : harnesses) std::fprintf(stderr, " %s", n.c_str());
    std::fprintf(stderr, "\n");
    return 2;
  }
  const Harness run = harnesses.at(argv[1]);
  std::vector<std::filesystem::path> files;
  for (int i = 2; i < argc; ++i) {
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "no corpus at %s\n", p.string().c_str());
      return 1;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "the corpus is empty: a harness without inputs tests nothing\n");
    return 1;
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: %zu inputs replayed\n", argv[1], files.size());
  return 0;
}
