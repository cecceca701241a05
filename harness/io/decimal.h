#pragma once
/// @file
/// The one reader of integers written as text (command-line options, the fault grammar, shard
/// specs): plain decimal only. std::from_chars alone takes "010" as ten where CLI11 and strtol
/// take it as eight, and strtol takes "0x10" as sixteen; a number that means different things
/// to different readers is refused instead.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace cuvtrack::io {

/// The value of `text` when it is a plain decimal integer no greater than `max`: digits only (no
/// sign, blank, prefix, exponent or fraction), no leading zero but "0" itself; else nullopt.
[[nodiscard]] std::optional<std::uint64_t> ParseDecimal(std::string_view text, std::uint64_t max = UINT64_MAX);

/// A bound as a reader takes it in: 2^64 - 1 and 2^63 - 1 by name (twenty digits say nothing
/// at a glance, and a misquoted one hides which of the two applies), anything else in decimal.
[[nodiscard]] std::string DecimalBound(std::uint64_t bound);

}  // namespace cuvtrack::io
