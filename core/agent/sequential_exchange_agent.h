#pragma once
/// @file
/// Sequential information exchange (Alg. 7): robots of an exchange set take turns in id order.
///
/// Each robot r walks its exchange set E_r (r included) in ascending id order; for each member
/// m in turn:
///  - m = r: r sends kRequest to every other member and waits for all kReply (its turn);
///  - m ≠ r: r waits until m is done with it.
///
/// kPaper (Alg. 7 as printed, with ROS-service semantics): "waits until m is done with it"
/// means "waits for m's kRequest" (line 8) and answers it; a request from anyone else is held
/// until its sender becomes r_min, and a robot that has finished answers nobody. With
/// asymmetric exchange sets (r ∈ E_m does not follow from m ∈ E_r) this deadlocks: r can wait
/// for a request m never sends, and m can wait for a reply r never gives.
///
/// kFixed (the protocol that ships): requests are answered at once in every state (a service
/// never blocks), and "m is done with r" is an explicit handshake: r sends kTurnQuery to m and
/// waits for kTurnDone, which m sends once its own turn is over (at once if it already is).
/// Deadlock-free for every delivery order: the robot with the smallest id whose turn is not
/// over waits only for replies, and replies are never withheld. Turn order is kept: for
/// every m ∈ E_r with m < r, m's turn ends before r's begins.

#include <cstdint>
#include <vector>

#include "core/agent/agent.h"

namespace cuvtrack::agent {

/// Which version of Alg. 7 to run.
enum class SequentialVariant : std::uint8_t { kFixed = 0, kPaper = 1 };

/// What one robot knows.
struct SequentialConfig {
  int id = 0;
  std::vector<std::int32_t> exchange_set;  ///< E_r; r is added if missing.
  SequentialVariant variant = SequentialVariant::kFixed;
};

/// One robot running Alg. 7.
class SequentialExchangeAgent final : public Agent {
 public:
  explicit SequentialExchangeAgent(SequentialConfig config);

  [[nodiscard]] int id() const override { return id_; }
  [[nodiscard]] Outbox OnStart() override;
  [[nodiscard]] Outbox OnMessage(const messages::Message& message) override;
  void OnMessageInto(const messages::Message& message, Outbox* out) override;
  [[nodiscard]] std::vector<Wait> waiting_for() const override;
  [[nodiscard]] bool finished() const override { return started_ && pending_.empty(); }
  [[nodiscard]] std::unique_ptr<Agent> Clone() const override {
    return std::make_unique<SequentialExchangeAgent>(*this);
  }
  /// Copy assignment: the id sets keep their capacity, so a reused agent allocates nothing.
  [[nodiscard]] bool AssignFrom(const Agent& other) override {
    const auto* same = dynamic_cast<const SequentialExchangeAgent*>(&other);
    if (same == nullptr) return false;
    *this = *same;
    return true;
  }
  void AppendState(std::string* out) const override;

  /// E_r with r, ascending.
  [[nodiscard]] const std::vector<std::int32_t>& exchange_set() const { return exchange_set_; }
  /// Robots whose kReply (data) this robot has received, ascending.
  [[nodiscard]] const std::vector<std::int32_t>& received() const { return received_; }

 private:
  // Works through pending_ until blocked or done, appending what it sends to `*out`.
  void Step(Outbox* out);
  void Send(Outbox* out, messages::Kind kind, std::int32_t to) const;

  int id_ = 0;
  SequentialVariant variant_ = SequentialVariant::kFixed;
  std::vector<std::int32_t> exchange_set_;
  bool started_ = false;
  std::vector<std::int32_t> pending_;     // members whose turn is not yet over for us (L's complement)
  bool turn_started_ = false;
  bool turn_over_ = false;
  std::vector<std::int32_t> awaiting_;    // replies outstanding during our turn
  std::vector<std::int32_t> received_;    // replies received
  std::vector<std::int32_t> held_;        // kPaper: requests not yet answered
  std::vector<std::int32_t> queried_;     // kFixed: members we sent kTurnQuery
  std::vector<std::int32_t> turn_done_;   // kFixed: members whose kTurnDone arrived
  std::vector<std::int32_t> queriers_;    // kFixed: robots to tell when our turn is over
};

}  // namespace cuvtrack::agent
