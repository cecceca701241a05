#include "core/messages/message.h"

#include <array>
#include <bit>
#include <cmath>
#include <span>
#include <stdexcept>

#include "core/messages/wire.h"

namespace cuvtrack::messages {
namespace {

constexpr std::array<std::string_view, kMaxKind + 1> kKindNames = {
    "invalid", "start", "exg_visit", "exg_return", "request", "reply", "turn_query", "turn_done",
    "scan",    "partial", "normalizer", "beacon", "cell", "reach", "pull"};

constexpr std::array<std::uint8_t, 4> kMagic = {'C', 'U', 'V', 'M'};

DecodeResult Fail(std::string error) { return DecodeResult{.message = std::nullopt, .error = std::move(error)}; }

std::string Truncated(const char* what, std::size_t need, std::size_t have) {
  return std::string("truncated ") + what + " (need " + std::to_string(need) + " bytes, have " +
         std::to_string(have) + ")";
}

constexpr std::int64_t kLimbLimit = std::int64_t{1} << 32;

// Throws unless the sum is canonical: ascending distinct indices, non-zero limbs, the lower
// ones in (0, 2³²), flags in 0 … 7.
void CheckSum(const ExactSumPayload& sum) {
  if (sum.flags > 7) throw std::invalid_argument("message sum has unknown flags");
  if (sum.limbs.size() > kExactSumLimbs) throw std::invalid_argument("message sum has too many limbs");
  for (std::size_t k = 0; k < sum.limbs.size(); ++k) {
    const ExactSumLimb& limb = sum.limbs[k];
    const bool ascending = k == 0 || sum.limbs[k - 1].index < limb.index;
    const bool in_range = limb.index + 1u < kExactSumLimbs ? limb.value > 0 && limb.value < kLimbLimit : limb.value != 0;
    if (!ascending || limb.index >= kExactSumLimbs || !in_range) throw std::invalid_argument("message sum is not canonical");
  }
}

// FNV-1a 64 of the bytes ByteWriter would write, without writing them: PayloadHash(m) is
// Fnv1a64 of the encoding, and every delivery and every received message is hashed.
// A byte b takes h ← (h ⊕ b) · P, one multiply in a chain no processor can shorten; but a
// zero byte leaves the xor out, h ← h · P, so a run of k zero bytes is h ← h · P^k, one
// multiply (the product is associative modulo 2⁶⁴, so the bits are the same). The counts,
// ids and small integers of a message are mostly zero bytes: their high bytes, and the low
// bytes of round coordinates.
class FnvWriter {
 public:
  constexpr FnvWriter() = default;
  /// Continues from a hash state (kHeaderState: the hash after the constant header bytes).
  constexpr explicit FnvWriter(std::uint64_t state) : hash_(state) {}
  constexpr void U8(std::uint8_t value) {
    hash_ ^= value;
    hash_ *= kPrime;
  }
  void U32(std::uint32_t value) { Bytes(value, 4); }
  void I32(std::int32_t value) { U32(static_cast<std::uint32_t>(value)); }
  void U64(std::uint64_t value) { Bytes(value, 8); }
  void F64(double value) { U64(std::bit_cast<std::uint64_t>(value)); }
  void I32List(std::span<const std::int32_t> values) {
    U32(static_cast<std::uint32_t>(values.size()));
    for (const std::int32_t v : values) I32(v);
  }
  [[nodiscard]] constexpr std::uint64_t hash() const { return hash_; }

 private:
  static constexpr std::uint64_t kPrime = 0x100000001b3ULL;
  // kPowers[k] = P^k modulo 2⁶⁴, k = 0 … 8.
  static constexpr std::array<std::uint64_t, 9> kPowers = [] {
    std::array<std::uint64_t, 9> p{};
    p[0] = 1;
    for (std::size_t k = 1; k < p.size(); ++k) p[k] = p[k - 1] * kPrime;
    return p;
  }();

  // The `count` low bytes of `value`, least significant first (as ByteWriter writes them).
  void Bytes(std::uint64_t value, int count) {
    while (count > 0) {
      if (value == 0) {  // the remaining bytes are zero
        hash_ *= kPowers[static_cast<std::size_t>(count)];
        return;
      }
      if ((value & 0xff) == 0) {
        // Zero bytes at the low end: fewer than `count`, since value ≠ 0 fits in them.
        const int zeros = std::countr_zero(value) / 8;
        hash_ *= kPowers[static_cast<std::size_t>(zeros)];
        value >>= 8 * zeros;
        count -= zeros;
      }
      hash_ = (hash_ ^ (value & 0xff)) * kPrime;
      value >>= 8;
      --count;
    }
  }

  std::uint64_t hash_ = 0xcbf29ce484222325ULL;  // Fnv1a64's default seed
};

template <typename Writer>
void AppendPayload(const Message& message, Writer& w) {
  if (message.values.empty() && message.sums.empty()) return;
  w.U8(kPayloadTag);
  w.U32(static_cast<std::uint32_t>(message.values.size()));
  for (const double v : message.values) w.F64(v);
  w.U32(static_cast<std::uint32_t>(message.sums.size()));
  for (const ExactSumPayload& sum : message.sums) {
    w.U8(sum.flags);
    w.U8(static_cast<std::uint8_t>(sum.limbs.size()));
    for (const ExactSumLimb& limb : sum.limbs) {
      w.U8(limb.index);
      w.U64(static_cast<std::uint64_t>(limb.value));
    }
  }
}

// One exact sum; an error message on failure.
std::optional<std::string> DecodeSum(ByteReader& r, ExactSumPayload* sum) {
  const std::optional<std::uint8_t> flags = r.U8();
  const std::optional<std::uint8_t> n = r.U8();
  if (!flags || !n) return Truncated("sum header", 2, r.remaining());
  if (*flags > 7) return "sum flags " + std::to_string(*flags) + " unknown";
  if (*n > kExactSumLimbs) return "sum limb count " + std::to_string(*n) + " exceeds the limit " + std::to_string(kExactSumLimbs);
  if (std::size_t{*n} * 9 > r.remaining()) return Truncated("sum limbs", std::size_t{*n} * 9, r.remaining());
  sum->flags = *flags;
  sum->limbs.reserve(*n);
  for (std::uint8_t k = 0; k < *n; ++k) {
    const std::uint8_t index = *r.U8();
    const auto value = static_cast<std::int64_t>(*r.U64());
    sum->limbs.push_back(ExactSumLimb{index, value});
  }
  try {
    CheckSum(*sum);
  } catch (const std::invalid_argument&) {
    return std::string("sum is not canonical");
  }
  return std::nullopt;
}

// The payload extension after the vertices; an error message on failure.
std::optional<std::string> DecodePayload(ByteReader& r, Message* m) {
  const std::optional<std::uint32_t> n_values = r.U32();
  if (!n_values) return Truncated("value count", 4, r.remaining());
  if (*n_values > kMaxValues) {
    return "value count " + std::to_string(*n_values) + " exceeds the limit " + std::to_string(kMaxValues);
  }
  if (std::size_t{*n_values} * 8 > r.remaining()) return Truncated("values", std::size_t{*n_values} * 8, r.remaining());
  m->values.reserve(*n_values);
  for (std::uint32_t k = 0; k < *n_values; ++k) {
    const double v = *r.F64();
    if (!std::isfinite(v)) return "value " + std::to_string(k) + " is not finite";
    m->values.push_back(v);
  }
  const std::optional<std::uint32_t> n_sums = r.U32();
  if (!n_sums) return Truncated("sum count", 4, r.remaining());
  if (*n_sums > kMaxSums) return "sum count " + std::to_string(*n_sums) + " exceeds the limit " + std::to_string(kMaxSums);
  if (std::size_t{*n_sums} * 2 > r.remaining()) return Truncated("sums", std::size_t{*n_sums} * 2, r.remaining());
  m->sums.resize(*n_sums);
  for (ExactSumPayload& sum : m->sums) {
    if (std::optional<std::string> error = DecodeSum(r, &sum)) return error;
  }
  if (m->values.empty() && m->sums.empty()) return std::string("empty payload extension");
  return std::nullopt;
}

}  // namespace

std::string_view KindName(Kind kind) {
  const auto index = static_cast<std::uint8_t>(kind);
  return index <= kMaxKind ? kKindNames[index] : kKindNames[0];
}

std::optional<Kind> KindFromName(std::string_view name) {
  for (std::uint8_t k = 1; k <= kMaxKind; ++k) {
    if (kKindNames[k] == name) return static_cast<Kind>(k);
  }
  return std::nullopt;
}

bool Message::operator==(const Message& other) const {
  if (kind != other.kind || from != other.from || to != other.to || session != other.session || ids != other.ids ||
      region.size() != other.region.size() || values.size() != other.values.size() || sums != other.sums) {
    return false;
  }
  for (std::size_t k = 0; k < region.size(); ++k) {
    if (region[k] != other.region[k]) return false;
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::bit_cast<std::uint64_t>(values[k]) != std::bit_cast<std::uint64_t>(other.values[k])) return false;
  }
  return true;
}

namespace {

// What AppendEncoded checks before it writes a byte.
void CheckEncodable(const Message& message) {
  if (message.ids.size() > kMaxIds) throw std::invalid_argument("message has more than kMaxIds ids");
  if (message.region.size() > kMaxVertices) throw std::invalid_argument("message region has more than kMaxVertices vertices");
  for (const geometry::Vec2& p : message.region) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) throw std::invalid_argument("message region is not finite");
  }
  if (message.values.size() > kMaxValues) throw std::invalid_argument("message has more than kMaxValues values");
  if (message.sums.size() > kMaxSums) throw std::invalid_argument("message has more than kMaxSums sums");
  for (const double v : message.values) {
    if (!std::isfinite(v)) throw std::invalid_argument("message value is not finite");
  }
  for (const ExactSumPayload& sum : message.sums) CheckSum(sum);
}

// The wire format after the constant header (magic and version).
template <typename Writer>
void WriteBody(const Message& message, Writer& w) {
  w.U8(static_cast<std::uint8_t>(message.kind));
  w.I32(message.from);
  w.I32(message.to);
  w.I32(message.session);
  w.I32List(message.ids);
  w.U32(static_cast<std::uint32_t>(message.region.size()));
  for (const geometry::Vec2& p : message.region) {
    w.F64(p.x());
    w.F64(p.y());
  }
  AppendPayload(message, w);
}

// The constant header every encoding starts with.
template <typename Writer>
constexpr void WriteHeader(Writer& w) {
  for (const std::uint8_t b : kMagic) w.U8(b);
  w.U8(kWireVersion);
}

// The wire format, to a ByteWriter (the bytes) or an FnvWriter (their hash).
template <typename Writer>
void WriteMessage(const Message& message, Writer& w) {
  WriteHeader(w);
  WriteBody(message, w);
}

// FNV-1a 64 after the header bytes, computed by the compiler: PayloadHash's chain of one
// multiply per byte starts five bytes in.
constexpr std::uint64_t kHeaderState = [] {
  FnvWriter h;
  WriteHeader(h);
  return h.hash();
}();

}  // namespace

void AppendEncoded(const Message& message, std::string* out) {
  CheckEncodable(message);
  ByteWriter w(out);
  WriteMessage(message, w);
}

std::size_t EncodedSize(const Message& message) {
  std::size_t size = 4 + 1 + 1 + 12 + 4 + 4 * message.ids.size() + 4 + 16 * message.region.size();
  if (message.values.empty() && message.sums.empty()) return size;
  size += 1 + 4 + 8 * message.values.size() + 4;
  for (const ExactSumPayload& sum : message.sums) size += 2 + 9 * sum.limbs.size();
  return size;
}

std::vector<std::uint8_t> Encode(const Message& message) {
  std::string bytes;
  AppendEncoded(message, &bytes);
  return {bytes.begin(), bytes.end()};
}

DecodeResult Decode(std::span<const std::uint8_t> bytes) {
  ByteReader r(bytes);
  for (const std::uint8_t expected : kMagic) {
    const std::optional<std::uint8_t> b = r.U8();
    if (!b) return Fail(Truncated("header", 4, bytes.size()));
    if (*b != expected) return Fail("bad magic (not a cuvtrack message)");
  }
  const std::optional<std::uint8_t> version = r.U8();
  if (!version) return Fail(Truncated("version", 1, 0));
  if (*version != kWireVersion) {
    return Fail("unsupported version " + std::to_string(*version) + " (expected " + std::to_string(kWireVersion) + ")");
  }
  const std::optional<std::uint8_t> kind = r.U8();
  if (!kind) return Fail(Truncated("kind", 1, 0));
  if (*kind == 0 || *kind > kMaxKind) return Fail("unknown kind " + std::to_string(*kind));
  Message m;
  m.kind = static_cast<Kind>(*kind);
  const std::size_t before_ints = r.remaining();
  const std::optional<std::int32_t> from = r.I32();
  const std::optional<std::int32_t> to = r.I32();
  const std::optional<std::int32_t> session = r.I32();
  if (!from || !to || !session) return Fail(Truncated("addresses", 12, before_ints));
  m.from = *from;
  m.to = *to;
  m.session = *session;

  const std::optional<std::uint32_t> n_ids = r.U32();
  if (!n_ids) return Fail(Truncated("id count", 4, r.remaining()));
  if (*n_ids > kMaxIds) return Fail("id count " + std::to_string(*n_ids) + " exceeds the limit " + std::to_string(kMaxIds));
  if (std::size_t{*n_ids} * 4 > r.remaining()) return Fail(Truncated("ids", std::size_t{*n_ids} * 4, r.remaining()));
  m.ids.reserve(*n_ids);
  for (std::uint32_t k = 0; k < *n_ids; ++k) m.ids.push_back(*r.I32());

  const std::optional<std::uint32_t> n_vertices = r.U32();
  if (!n_vertices) return Fail(Truncated("vertex count", 4, r.remaining()));
  if (*n_vertices > kMaxVertices) {
    return Fail("vertex count " + std::to_string(*n_vertices) + " exceeds the limit " + std::to_string(kMaxVertices));
  }
  if (std::size_t{*n_vertices} * 16 > r.remaining()) {
    return Fail(Truncated("vertices", std::size_t{*n_vertices} * 16, r.remaining()));
  }
  m.region.reserve(*n_vertices);
  for (std::uint32_t k = 0; k < *n_vertices; ++k) {
    const double x = *r.F64();
    const double y = *r.F64();
    if (!std::isfinite(x) || !std::isfinite(y)) return Fail("vertex " + std::to_string(k) + " is not finite");
    m.region.emplace_back(x, y);
  }
  if (r.remaining() != 0) {
    ByteReader peek = r;
    if (peek.U8() != kPayloadTag) return Fail(std::to_string(r.remaining()) + " trailing bytes");
    r = peek;
    if (std::optional<std::string> error = DecodePayload(r, &m)) return Fail(*error);
  }
  if (r.remaining() != 0) return Fail(std::to_string(r.remaining()) + " trailing bytes");
  return DecodeResult{.message = std::move(m), .error = {}};
}

std::uint64_t PayloadHash(const Message& message) {
  // Every message a robot receives and every traced delivery is hashed: the bytes are hashed
  // as they are produced, with the checks of AppendEncoded, and never stored.
  CheckEncodable(message);
  FnvWriter h(kHeaderState);
  WriteBody(message, h);
  return h.hash();
}

namespace {

/// Folds one 64-bit word into the running hash: a multiply by an odd constant spreads it over
/// the high bits, the xor-shift brings them back down (the SplitMix64 finaliser's steps).
class WordHasher {
 public:
  void Add(std::uint64_t word) {
    state_ = (state_ ^ word) * 0x9e3779b97f4a7c15ULL;
    state_ ^= state_ >> 32;
  }
  void Add(double value) { Add(std::bit_cast<std::uint64_t>(value)); }

  [[nodiscard]] std::uint64_t Finish() const { return SplitMix64Finalize(state_); }

 private:
  std::uint64_t state_ = 0xcbf29ce484222325ULL;
};

std::uint64_t Pack(std::int32_t high, std::int32_t low) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(high)) << 32) | static_cast<std::uint32_t>(low);
}

}  // namespace

std::uint64_t ContentHash(const Message& message) {
  WordHasher h;
  h.Add(Pack(static_cast<std::int32_t>(message.kind), message.session));
  h.Add(Pack(message.from, message.to));
  // Each count goes in before its items, so no two field layouts give the same word stream.
  h.Add(Pack(static_cast<std::int32_t>(message.ids.size()), static_cast<std::int32_t>(message.region.size())));
  h.Add(Pack(static_cast<std::int32_t>(message.values.size()), static_cast<std::int32_t>(message.sums.size())));
  for (std::size_t k = 0; k + 1 < message.ids.size(); k += 2) h.Add(Pack(message.ids[k], message.ids[k + 1]));
  if (message.ids.size() % 2 == 1) h.Add(Pack(message.ids.back(), 0));
  for (const geometry::Vec2& v : message.region) {
    h.Add(v.x());
    h.Add(v.y());
  }
  for (const double v : message.values) h.Add(v);
  for (const ExactSumPayload& sum : message.sums) {
    h.Add(Pack(sum.flags, static_cast<std::int32_t>(sum.limbs.size())));
    for (const ExactSumLimb& limb : sum.limbs) {
      h.Add(static_cast<std::uint64_t>(limb.index));
      h.Add(static_cast<std::uint64_t>(limb.value));
    }
  }
  return h.Finish();
}

}  // namespace cuvtrack::messages
