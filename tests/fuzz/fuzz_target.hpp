#pragma once
// One harness = one function over a byte string. Built with clang and -fsanitize=fuzzer
// (DROIDLET_LIBFUZZER, `./droidlet fuzz NAME`) it is libFuzzer's entry point; in the ordinary
// build it is a named function that replay_main.cpp runs over the seed corpus and every crash
// input kept in tests/fuzz/corpus/NAME/, so each crash found stays a regression test.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#ifdef DROIDLET_LIBFUZZER
#define DROIDLET_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#else
#define DROIDLET_FUZZ_TARGET(name) int droidlet_fuzz_##name(const std::uint8_t* data, std::size_t size)
#endif

namespace droidlet_fuzz {
/// The input as text (any bytes, not necessarily UTF-8).
inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}
}  // namespace droidlet_fuzz
