#include "harness/io/decimal.h"

#include <cstdint>

namespace cuvtrack::io {

std::optional<std::uint64_t> ParseDecimal(std::string_view text, std::uint64_t max) {
  if (text.empty() || (text.size() > 1 && text.front() == '0')) return std::nullopt;
  std::uint64_t value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (value > (max - digit) / 10) return std::nullopt;  // value · 10 + digit > max
    value = value * 10 + digit;
  }
  return value;
}

std::string DecimalBound(std::uint64_t bound) {
  if (bound == UINT64_MAX) return "2^64 - 1";
  if (bound == static_cast<std::uint64_t>(INT64_MAX)) return "2^63 - 1";
  return std::to_string(bound);
}

}  // namespace cuvtrack::io
