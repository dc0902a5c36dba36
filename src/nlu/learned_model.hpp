#pragma once
// The learned parser's model as embedded in the library at build time (src/nlu/models/, see
// CMakeLists.txt), so a fresh clone and an install tree parse without any file next to them.
#include <cstddef>
#include <cstdint>

namespace droidlet::nlu::detail {

/// The bytes of the embedded model; size 0 when the library was built without one.
struct EmbeddedModel {
  const std::uint8_t* data = nullptr;  ///< first byte
  std::size_t size = 0;                ///< byte count
};

/// The embedded model.
EmbeddedModel embedded_model();

}  // namespace droidlet::nlu::detail
