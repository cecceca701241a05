#pragma once
/// @file
/// A part of an agent's state that the agent's copies share until one of them writes it
/// (copy on write), with the digest of the part's encoding kept until then.
///
/// Why: the exhaustive search copies the robot it delivers to at every step, and most steps
/// change one part of it (a walk message its walks, a PHD message its filter, a beacon its
/// knowledge of one epoch). Copying every part, and encoding every part again for the state's
/// digest, was most of what a step cost. A copy of a SharedPart is a reference count; reading
/// never copies; writing (mut) copies the value only while another copy still shares it, and
/// forgets the digest.
///
/// Discipline: take mut() only to write, and do not keep the reference across handlers (a later
/// StateDigest would cache what a still-held reference can change). Copies of one agent share
/// blocks, so they stay on one thread, like the agent itself.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/messages/state_digest.h"
#include "core/messages/wire.h"

namespace cuvtrack::agent::internal {

/// A value of type T shared by copies until written; empty when default-constructed.
template <class T>
class SharedPart {
 public:
  /// Empty.
  SharedPart() = default;
  /// Holds a default-constructed value.
  explicit SharedPart(std::in_place_t) : block_(std::make_shared<Block>(T{})) {}
  /// Holds `value`.
  explicit SharedPart(T value) : block_(std::make_shared<Block>(std::move(value))) {}

  /// True when it holds a value.
  [[nodiscard]] explicit operator bool() const { return block_ != nullptr; }
  /// The value, to read. Precondition: not empty.
  [[nodiscard]] const T& operator*() const { return block_->value; }
  [[nodiscard]] const T* operator->() const { return &block_->value; }
  /// The value, to write: copied first when another copy shares it; its digest forgotten.
  /// Throws std::logic_error when empty.
  [[nodiscard]] T& mut() {
    if (!block_) throw std::logic_error("SharedPart::mut on an empty part");
    if (block_.use_count() > 1) {
      block_ = std::make_shared<Block>(block_->value);
    } else {
      block_->digest.reset();
    }
    return block_->value;
  }
  /// Holds `value` from now on (the other copies keep theirs).
  void emplace(T value) { block_ = std::make_shared<Block>(std::move(value)); }
  /// Empty from now on.
  void reset() { block_.reset(); }
  /// messages::DigestOf the bytes encode(value, &bytes) appends to an empty string, computed
  /// once until the next mut(). Precondition: not empty, and `encode` a function of the value
  /// alone (the same function at every call).
  template <class Encode>
  [[nodiscard]] messages::Digest StateDigest(Encode&& encode) const {
    if (!block_->digest) {
      std::string bytes;
      encode(block_->value, &bytes);
      block_->digest = messages::DigestOf(bytes);
    }
    return *block_->digest;
  }
  /// Appends StateDigest(encode)'s two lanes to `out` (little-endian U64s): what an agent's
  /// AppendState writes in place of the part's bytes.
  template <class Encode>
  void AppendStateDigest(Encode&& encode, std::string* out) const {
    const messages::Digest d = StateDigest(std::forward<Encode>(encode));
    messages::ByteWriter w(out);
    w.U64(d.a);
    w.U64(d.b);
  }

 private:
  struct Block {
    explicit Block(T v) : value(std::move(v)) {}
    T value;
    std::optional<messages::Digest> digest;
  };
  std::shared_ptr<Block> block_;
};

}  // namespace cuvtrack::agent::internal
