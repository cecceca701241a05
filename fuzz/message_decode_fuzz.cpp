/// @file
/// Fuzz target: decoding untrusted wire bytes never crashes, and whatever decodes re-encodes
/// to exactly the same bytes (the encoding is canonical).

#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/messages/message.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cuvtrack::messages;
  const std::span<const std::uint8_t> bytes(data, size);
  const DecodeResult decoded = Decode(bytes);
  if (!decoded) {
    if (decoded.error.empty()) std::abort();  // a rejection must say why
    return 0;
  }
  const std::vector<std::uint8_t> again = Encode(*decoded.message);
  if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  return 0;
}
