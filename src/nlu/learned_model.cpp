// Embeds src/nlu/models/learned_parser.bin with the assembler's .incbin. CMake passes the file's
// path and its SHA-256 (so ccache and the build see a new model as a new source).
#include "nlu/learned_model.hpp"

#if defined(DROIDLET_NLU_MODEL_FILE) && defined(DROIDLET_NLU_MODEL_SHA256)
// The hash is part of the preprocessed source: a retrained model never reuses a cached object.
[[maybe_unused]] static const char* const kModelSha256 = DROIDLET_NLU_MODEL_SHA256;

__asm__(".pushsection .rodata\n"
        ".balign 16\n"
        ".hidden droidlet_nlu_model_begin\n"
        ".hidden droidlet_nlu_model_end\n"
        "droidlet_nlu_model_begin:\n"
        ".incbin \"" DROIDLET_NLU_MODEL_FILE "\"\n"
        "droidlet_nlu_model_end:\n"
        ".byte 0\n"
        ".popsection\n");

extern "C" __attribute__((visibility("hidden"))) const std::uint8_t droidlet_nlu_model_begin[];
extern "C" __attribute__((visibility("hidden"))) const std::uint8_t droidlet_nlu_model_end[];

namespace droidlet::nlu::detail {
EmbeddedModel embedded_model() {
  return {droidlet_nlu_model_begin, static_cast<std::size_t>(droidlet_nlu_model_end - droidlet_nlu_model_begin)};
}
}  // namespace droidlet::nlu::detail
#else
namespace droidlet::nlu::detail {
EmbeddedModel embedded_model() { return {}; }
}  // namespace droidlet::nlu::detail
#endif
