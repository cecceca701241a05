#pragma once
/// @file
/// A fast 128-bit digest of byte strings, for keying explored states (network::World) and the
/// parts of an agent's state that it keeps between copies (agent::internal::SharedPart). Two
/// independent 64-bit lanes over 8-byte words; not an output: no digest is ever printed, so
/// it may read words in the host's byte order.

#include <cstdint>
#include <string_view>

namespace cuvtrack::messages {

/// Two independent 64-bit hashes; a false match of two different inputs needs both to
/// collide.
struct Digest {
  std::uint64_t a = 0;
  std::uint64_t b = 0;
  [[nodiscard]] bool operator==(const Digest&) const = default;
};

/// Builds a Digest from words and byte strings, in order. Per 8-byte word w the lanes step
/// a ← M(a + w·k₁), b ← M(rotl(b, 23) ⊕ w·k₂) with M the SplitMix64 finaliser (a bijection),
/// so each step is a bijection of the lane for fixed w. A byte string's whole pairs of words
/// run through two such chains per lane (even and odd words), folded into the lane after them;
/// its last words go through the lanes themselves, the tail word padded with zeros, and its
/// length is mixed in after it, so that strings differing only in trailing zeros differ.
class DigestBuilder {
 public:
  /// Mixes one word in.
  void Word(std::uint64_t w);
  /// Mixes the bytes of `bytes` in, then its length.
  void Bytes(std::string_view bytes);
  /// Mixes both lanes of `d` in.
  void Add(const Digest& d) {
    Word(d.a);
    Word(d.b);
  }
  /// The digest of everything mixed in so far.
  [[nodiscard]] Digest Finish() const;

 private:
  std::uint64_t a_ = 0x9e3779b97f4a7c15ULL;
  std::uint64_t b_ = 0xc2b2ae3d27d4eb4fULL;
};

/// The Digest of one byte string: DigestBuilder with Bytes(bytes) only.
[[nodiscard]] Digest DigestOf(std::string_view bytes);

}  // namespace cuvtrack::messages
