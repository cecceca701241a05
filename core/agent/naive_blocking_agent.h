#pragma once
/// @file
/// `naive_blocking`: the communication pattern Sec. 6.1 reports deadlocking on the robots.
///
/// On start, a robot calls the "service" of each target in ascending id order: it sends
/// kRequest and blocks until the kReply arrives. While blocked it serves no one: requests
/// that arrive are queued and answered (in arrival order) only after its last call returned.
/// Before its start and after its calls it answers requests at once. Two robots that call each
/// other before either has answered wait for each other forever.

#include <cstdint>
#include <vector>

#include "core/agent/agent.h"

namespace cuvtrack::agent {

/// What one robot knows.
struct NaiveBlockingConfig {
  int id = 0;
  std::vector<std::int32_t> targets;  ///< Robots whose service it calls; itself is ignored.
};

/// One robot calling its neighbours' services with blocking calls.
class NaiveBlockingAgent final : public Agent {
 public:
  explicit NaiveBlockingAgent(NaiveBlockingConfig config);

  [[nodiscard]] int id() const override { return id_; }
  [[nodiscard]] Outbox OnStart() override;
  [[nodiscard]] Outbox OnMessage(const messages::Message& message) override;
  [[nodiscard]] std::vector<Wait> waiting_for() const override;
  [[nodiscard]] bool finished() const override;
  [[nodiscard]] std::unique_ptr<Agent> Clone() const override { return std::make_unique<NaiveBlockingAgent>(*this); }
  void AppendState(std::string* out) const override;

  /// The targets, ascending, without this robot.
  [[nodiscard]] const std::vector<std::int32_t>& targets() const { return targets_; }
  /// Targets whose reply arrived, ascending.
  [[nodiscard]] const std::vector<std::int32_t>& received() const { return received_; }

 private:
  // Calls the next target, or (after the last) answers every queued request.
  Outbox CallNext();

  int id_ = 0;
  std::vector<std::int32_t> targets_;
  bool started_ = false;
  std::size_t next_ = 0;
  std::int32_t blocked_on_ = messages::kNoRobot;
  std::vector<std::int32_t> queued_;  // in arrival order
  std::vector<std::int32_t> received_;
};

}  // namespace cuvtrack::agent
