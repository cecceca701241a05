#pragma once
/// @file
/// The messages robot agents exchange, as plain values, and their versioned binary encoding.
///
/// Wire format (all integers little-endian):
///   "CUVM" | version u8 (= kWireVersion) | kind u8 | from i32 | to i32 | session i32 |
///   n_ids u32 | n_ids × i32 | n_vertices u32 | n_vertices × (x f64, y f64)
/// Optionally followed by the PHD payload extension, written only when `values` or `sums` is
/// non-empty (so messages without it encode exactly as before):
///   'P' u8 | n_values u32 | n_values × f64 | n_sums u32 |
///   n_sums × (flags u8 | n_limbs u8 | n_limbs × (index u8, limb i64))
/// Nothing else may follow. Decoding checks every count against the bytes that are left
/// before it allocates, so a decoder never allocates more than the input length justifies.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/types.h"

namespace cuvtrack::messages {

/// Version byte written by Encode and required by Decode.
inline constexpr std::uint8_t kWireVersion = 1;
/// Largest id list a message may carry (an exchange set, a team).
inline constexpr std::uint32_t kMaxIds = 1u << 16;
/// Largest polygon a message may carry.
inline constexpr std::uint32_t kMaxVertices = 1u << 12;
/// Largest list of values (particle weights, normalizers) a message may carry.
inline constexpr std::uint32_t kMaxValues = 1u << 16;
/// Largest list of exact sums a message may carry (one per measurement of a scan).
inline constexpr std::uint32_t kMaxSums = 1u << 12;
/// Limbs of an exact sum (phd::ExactSum::kLimbs): 32-bit limbs 0 … 65, the top limb 66 signed.
inline constexpr std::uint32_t kExactSumLimbs = 67;
/// Tag byte that opens the PHD payload extension.
inline constexpr std::uint8_t kPayloadTag = 'P';
/// Sender id of the events no robot sends, such as the tick (kStart): they come from whoever
/// drives the robot, the simulated world of the harness or the ROS node's timer.
inline constexpr std::int32_t kDriverId = -1;
/// "No robot" where a robot id is expected (the origin of a walk has no parent; a robot
/// blocked on nobody): no robot has id -1.
inline constexpr std::int32_t kNoRobot = -1;

/// What a message means; the protocols in core/agent give each its role.
enum class Kind : std::uint8_t {
  kStart = 1,      ///< From the driver (kDriverId): begin the protocol (the "tick").
  kExgVisit = 2,   ///< FindExgSet: "check your cell against `region`; ids = set so far".
  kExgReturn = 3,  ///< FindExgSet: the recursion returns; ids = the set so far.
  kRequest = 4,    ///< Information exchange: ask the receiver for its data.
  kReply = 5,      ///< Information exchange: the receiver's data (ids = its payload).
  kTurnQuery = 6,  ///< Fixed Alg. 7: "tell me when your turn is over".
  kTurnDone = 7,   ///< Fixed Alg. 7: "my turn is over".
  kScan = 8,        ///< PHD update (Alg. 6 line 10): values = (q̂_x, q̂_y, r_1, b_1, …) of a scan.
  kPartial = 9,     ///< PHD update (Alg. 6 line 12): sums = the partial normalizers S_z.
  kNormalizer = 10, ///< PHD update (Alg. 6 line 18): values = the normalizers η_z.
  kBeacon = 11,     ///< Robot agent: pose beacon of epoch `session`, values = (q̂_x, q̂_y, ρ).
  kCell = 12,       ///< Robot agent: the sender's owned cell of epoch `session` in `region`.
  kReach = 13,      ///< Network to a broadcaster: ids = the robots its broadcast reached.
  kPull = 14,       ///< Robot agent: "resend what you sent me of these kinds"; ids = the kinds.
};

/// Largest valid Kind value.
inline constexpr std::uint8_t kMaxKind = 14;
/// Receiver id of a broadcast: the network delivers a copy to every robot within range.
inline constexpr std::int32_t kBroadcastId = -2;

/// Lower-case name of a kind as printed in traces ("start", "exg_visit", ...).
[[nodiscard]] std::string_view KindName(Kind kind);

/// The Kind with that name, or nullopt.
[[nodiscard]] std::optional<Kind> KindFromName(std::string_view name);

/// One non-zero limb of an exact sum: value · 2^(32 · index − 1074).
struct ExactSumLimb {
  std::uint8_t index = 0;  ///< < kExactSumLimbs.
  std::int64_t value = 0;  ///< Non-zero; in (0, 2³²) below the top limb.
  [[nodiscard]] bool operator==(const ExactSumLimb&) const = default;
};

/// An exact sum in canonical form (phd::ExactSum::Canonical) as its non-zero limbs, ascending
/// by index, and the non-finite flags (bit 0 NaN, bit 1 +∞, bit 2 −∞). At most kExactSumLimbs
/// limbs, so at most 2 + 9 · 67 = 605 bytes.
struct ExactSumPayload {
  std::uint8_t flags = 0;
  std::vector<ExactSumLimb> limbs;
  [[nodiscard]] bool operator==(const ExactSumPayload&) const = default;
};

/// One message. `session` names the protocol instance (for FindExgSet, the initiating robot).
struct Message {
  Kind kind = Kind::kStart;        ///< What it means.
  std::int32_t from = kDriverId;  ///< Sender robot id (kDriverId for the driver's events).
  std::int32_t to = 0;             ///< Receiver robot id.
  std::int32_t session = 0;        ///< Protocol instance (e.g. the initiating robot).
  std::vector<std::int32_t> ids;  ///< Sorted id sets or payload, depending on kind.
  geometry::Polygon region;       ///< A convex region S, when the kind carries one.
  std::vector<double> values;     ///< Finite reals: particle weights parallel to `ids`, η_z, a scan.
  std::vector<ExactSumPayload> sums;  ///< Exact partial sums (kPartial).

  /// Field-wise equality (coordinates compared bit for bit via ==).
  [[nodiscard]] bool operator==(const Message& other) const;
};

/// The wire bytes of `message`. Throws std::invalid_argument when it cannot be encoded
/// (more than kMaxIds ids, kMaxVertices vertices, kMaxValues values or kMaxSums sums, a
/// non-finite coordinate or value, or a sum that is not canonical).
[[nodiscard]] std::vector<std::uint8_t> Encode(const Message& message);

/// The length of Encode(message), computed from the counts alone (no checks).
[[nodiscard]] std::size_t EncodedSize(const Message& message);

/// Appends the wire bytes of `message` to `out` (same checks as Encode).
void AppendEncoded(const Message& message, std::string* out);

/// Outcome of Decode: a message, or a one-line reason it was rejected.
struct [[nodiscard]] DecodeResult {
  std::optional<Message> message;  ///< Set on success.
  std::string error;               ///< Set on failure, e.g. "truncated ids (need 12 bytes, have 3)".

  /// True on success.
  explicit operator bool() const { return message.has_value(); }
};

/// Parses wire bytes. Never throws on bad input, never reads out of bounds, never allocates
/// more than the input length justifies; rejects a bad magic or version, an unknown kind,
/// truncation, counts above the limits, non-finite coordinates or values, non-canonical sums,
/// an empty payload extension and trailing bytes.
[[nodiscard]] DecodeResult Decode(std::span<const std::uint8_t> bytes);

/// FNV-1a 64 of the encoding: the payload hash printed in traces.
[[nodiscard]] std::uint64_t PayloadHash(const Message& message);

/// A 64-bit hash of every field (kind, from, to, session, and each id, coordinate, value and
/// limb bit for bit, with the counts), for telling messages apart in memory: equal messages
/// hash equal, and distinct ones collide with probability about 2⁻⁶⁴. Word-wise multiply–xor
/// mixing, several times faster than PayloadHash (which encodes first and hashes bytes), and
/// integer arithmetic only, so it is the same on every compiler. Not a wire or trace value.
[[nodiscard]] std::uint64_t ContentHash(const Message& message);

}  // namespace cuvtrack::messages
