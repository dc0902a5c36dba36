// Registry helpers. The built-ins are the runtime's (src/runtime/builtins.cpp).
#include "droidlet/core/registry.hpp"


namespace droidlet {

bool glob_match(const std::string& pattern, const std::string& text) {
  // Iterative matcher with single-star backtracking: linear in practice.
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
      ++p;
      ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::string substitute_type(const nlohmann::json& substitutions, const std::string& type) {
  if (!substitutions.is_object()) return type;
  for (const auto& [pattern, replacement] : substitutions.items()) {
    if (glob_match(pattern, type) && replacement.is_string()) return replacement.get<std::string>();
  }
  return type;
}

}  // namespace droidlet
