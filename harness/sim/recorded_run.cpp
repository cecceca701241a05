#include "harness/sim/recorded_run.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "core/messages/wire.h"
#include "onboard/team_file.h"
#include "harness/network/deadlock.h"
#include "harness/network/protocol_model.h"
#include "harness/network/scenario.h"
#include "harness/network/world.h"
#include "core/robot/tick.h"
#include "harness/sim/closed_loop.h"
#include "harness/sim/sim_scenario.h"

namespace cuvtrack::sim {
namespace {

namespace net = cuvtrack::network;

[[noreturn]] void Bad(const std::string& what) { throw std::invalid_argument(what); }

// recorded_run.KEY, an integer that fits an int: a larger one is refused, never wrapped (a team
// of 2^32 + 1 read as 1 replayed as "identical").
int IntAt(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number_integer()) Bad(where + ": recorded_run." + key + ": missing or not an integer");
  const bool fits = it->is_number_unsigned() ? it->get<std::uint64_t>() <= std::uint64_t{INT32_MAX}
                                             : it->get<std::int64_t>() >= INT32_MIN && it->get<std::int64_t>() <= INT32_MAX;
  if (!fits) Bad(where + ": recorded_run." + key + ": " + it->dump() + " is outside [-2^31, 2^31 - 1]");
  return static_cast<int>(it->get<std::int64_t>());
}

// recorded_run.KEY, a boolean when present (a string there is bad input, not an internal error).
bool BoolAt(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) return false;
  if (!it->is_boolean()) Bad(where + ": recorded_run." + key + ": not a boolean");
  return it->get<bool>();
}

// The robots a broadcast reaches on the robots' one network, and, for a model to explore, the
// recorded starts still to come: robot r's next one is handed out when the network is quiet,
// a tick only once r finished its epoch (cuvtrack_node ticks only then), a timer at once.
class RecordedTicks final : public net::Driver {
 public:
  RecordedTicks(int team, std::vector<std::vector<messages::Message>> ticks) : team_(team), ticks_(std::move(ticks)), next_(ticks_.size(), 0) {}

  [[nodiscard]] std::unique_ptr<net::Driver> Clone() const override { return std::make_unique<RecordedTicks>(*this); }
  [[nodiscard]] std::vector<int> Reach(int sender) const override {
    std::vector<int> others;
    for (int k = 0; k < team_; ++k) {
      if (k != sender) others.push_back(k);
    }
    return others;
  }
  [[nodiscard]] std::vector<messages::Message> OnQuiet(const net::World& world) override {
    std::vector<messages::Message> due;
    if (!armed_) return due;
    for (std::size_t r = 0; r < ticks_.size(); ++r) {
      if (next_[r] >= ticks_[r].size()) continue;
      const auto* robot = dynamic_cast<const robot::RobotAgent*>(&world.agent(static_cast<int>(r)));
      const messages::Message& next = ticks_[r][next_[r]];
      // A timer or deadline belongs to the epoch under way; a tick waits for its end.
      const bool tick = robot::StartKindOf(next) == robot::StartKind::kTick;
      if (tick && robot != nullptr && robot->epoch() >= 0 && !robot->epoch_done()) continue;
      due.push_back(next);
      ++next_[r];
    }
    return due;
  }
  void AppendState(std::string* out) const override {
    messages::ByteWriter w(out);
    for (const std::size_t n : next_) w.U32(static_cast<std::uint32_t>(n));
  }

  // The prefix hands the recorded ticks itself, in its order.
  void Skip(int robot) { ++next_[static_cast<std::size_t>(robot)]; }
  void Arm() { armed_ = true; }

 private:
  int team_;
  std::vector<std::vector<messages::Message>> ticks_;
  std::vector<std::size_t> next_;
  bool armed_ = false;
};

// Wraps an agent to keep what it sent in its last event.
class Capturing final : public agent::Agent {
 public:
  Capturing(std::unique_ptr<agent::Agent> inner, agent::Outbox* sink) : inner_(std::move(inner)), sink_(sink) {}
  [[nodiscard]] int id() const override { return inner_->id(); }
  [[nodiscard]] agent::Outbox OnStart() override { return *sink_ = inner_->OnStart(); }
  [[nodiscard]] agent::Outbox OnTick(const messages::Message& tick) override { return *sink_ = inner_->OnTick(tick); }
  [[nodiscard]] agent::Outbox OnMessage(const messages::Message& message) override { return *sink_ = inner_->OnMessage(message); }
  [[nodiscard]] std::vector<agent::Wait> waiting_for() const override { return inner_->waiting_for(); }
  [[nodiscard]] bool finished() const override { return inner_->finished(); }
  [[nodiscard]] std::unique_ptr<agent::Agent> Clone() const override { return std::make_unique<Capturing>(inner_->Clone(), sink_); }
  void AppendState(std::string* out) const override { inner_->AppendState(out); }
  [[nodiscard]] const agent::Agent& inner() const { return *inner_; }

 private:
  std::unique_ptr<agent::Agent> inner_;
  agent::Outbox* sink_;
};

messages::Message DecodeRecorded(const net::RecordedEvent& event, std::int64_t step) {
  messages::DecodeResult decoded = messages::Decode(event.bytes);
  if (!decoded) Bad("step " + std::to_string(step) + ": bytes: " + decoded.error);
  return std::move(*decoded.message);
}

// The recorded ticks of every robot, in order.
std::vector<std::vector<messages::Message>> TicksOf(const net::TraceFile& trace, int team) {
  std::vector<std::vector<messages::Message>> ticks(static_cast<std::size_t>(team));
  for (std::size_t k = 0; k < trace.entries.size(); ++k) {
    const net::TraceEntry& e = trace.entries[k];
    if (e.to < 0 || e.to >= team) Bad("step " + std::to_string(k) + ": to: robot outside the team");
    if (e.from == messages::kDriverId && e.kind == messages::Kind::kStart) {
      ticks[static_cast<std::size_t>(e.to)].push_back(DecodeRecorded(trace.recorded[k], static_cast<std::int64_t>(k)));
    }
  }
  return ticks;
}

int TeamOf(const net::TraceFile& trace) {
  if (trace.recorded.size() != trace.entries.size()) Bad("not a recorded trace (cuv_trace 2)");
  const auto run = trace.header.find("recorded_run");
  if (run == trace.header.end() || !run->is_object()) Bad("line 1: recorded_run: missing");
  if (!trace.header.contains("scenario")) Bad("line 1: scenario: missing");
  return IntAt(*run, "team", "line 1");
}

// The world of a team trace with its agents wrapped (sink != null) or not, and its driver.
struct ReplayWorld {
  std::unique_ptr<net::World> world;
  RecordedTicks* ticks = nullptr;  // owned by world
};

ReplayWorld MakeReplayWorld(const net::TraceFile& trace, agent::Outbox* sink) {
  const int team = TeamOf(trace);
  std::vector<std::unique_ptr<agent::Agent>> agents = MakeTeamAgents(trace.header["scenario"]);
  if (static_cast<int>(agents.size()) != team) Bad("line 1: recorded_run.team: the scenario has " + std::to_string(agents.size()) + " robots");
  if (sink != nullptr) {
    for (auto& a : agents) a = std::make_unique<Capturing>(std::move(a), sink);
  }
  auto driver = std::make_unique<RecordedTicks>(team, TicksOf(trace, team));
  ReplayWorld w;
  w.ticks = driver.get();
  w.world = std::make_unique<net::World>(std::move(agents), std::move(driver));
  return w;
}

// Puts a recorded tick in flight when it is the step's event; the step's channel.
net::ChannelKey Prepare(ReplayWorld& w, const net::TraceEntry& e, const net::RecordedEvent& event, std::int64_t step) {
  const net::ChannelKey channel{e.from, e.to};
  if (e.from == messages::kDriverId && e.kind == messages::Kind::kStart) {
    w.ticks->Skip(e.to);
    if (!w.world->IsEnabled(channel)) w.world->Tick(DecodeRecorded(event, step));
  }
  return channel;
}

const agent::Agent& Unwrapped(const agent::Agent& a) {
  const auto* c = dynamic_cast<const Capturing*>(&a);
  return c != nullptr ? c->inner() : a;
}

std::string HexOf(std::uint64_t value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

std::string Describe(const std::optional<net::EpochEnd>& end) {
  if (!end) return "no epoch end";
  const net::EpochEnd& e = *end;
  return "epoch " + std::to_string(e.epoch) + " velocity " + HexOf(e.velocity_x) + " " + HexOf(e.velocity_y) + " mode " +
         std::to_string(e.mode) + " particles " + std::to_string(e.particles) + " weights " + HexOf(e.weights);
}

std::string DescribeMessage(const std::vector<std::uint8_t>& bytes) {
  const messages::DecodeResult d = messages::Decode(bytes);
  std::string text = d ? std::string(messages::KindName(d.message->kind)) + " " + std::to_string(d.message->from) + ">" +
                             std::to_string(d.message->to) + " session " + std::to_string(d.message->session) + ", "
                       : std::string("undecodable, ");
  return text + std::to_string(bytes.size()) + " bytes " + net::HexBytes(bytes);
}

// "message k of n: <description>" of the first message that differs.
std::pair<std::string, std::string> FirstDifference(const std::vector<std::vector<std::uint8_t>>& recorded,
                                                    const std::vector<std::vector<std::uint8_t>>& replayed) {
  std::size_t k = 0;
  while (k < recorded.size() && k < replayed.size() && recorded[k] == replayed[k]) ++k;
  const auto side = [k](const std::vector<std::vector<std::uint8_t>>& list) {
    const std::string head = std::to_string(list.size()) + " messages";
    return k < list.size() ? head + "; message " + std::to_string(k) + ": " + DescribeMessage(list[k]) : head;
  };
  return {side(recorded), side(replayed)};
}

// The first byte at which two encodings differ (or the shorter length).
std::size_t FirstByte(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  return k;
}

// What the flight recorder would have written for the step just applied to robot `to`.
net::RecordedEvent Observe(const net::World& world, int to, std::vector<std::uint8_t> bytes, const agent::Outbox& sink, std::vector<int>* reported);

}  // namespace

std::vector<std::unique_ptr<agent::Agent>> MakeTeamAgents(const nlohmann::json& document) {
  if (document.is_object() && document.contains("cuv_team")) {
    std::vector<std::unique_ptr<agent::Agent>> agents;
    try {
      for (robot::RobotAgent& a : onboard::MakeTeamRobots(onboard::ParseTeamFile(document.dump()))) {
        agents.push_back(std::make_unique<robot::RobotAgent>(std::move(a)));
      }
    } catch (const onboard::TeamFileError& e) {
      throw net::ScenarioError("team file", e.what());  // bad input, as a bad scenario is
    }
    return agents;
  }
  if (document.is_object() && document.contains("task")) {
    return MakeTeamAgents(ParseSimScenarioJson(document));
  }
  const net::Model model = net::BuildModel(net::ParseScenarioJson(document));
  std::vector<std::unique_ptr<agent::Agent>> agents;
  for (const auto& a : model.initial.agents()) agents.push_back(a->Clone());
  return agents;
}

std::vector<std::unique_ptr<agent::Agent>> MakeTeamAgents(const SimScenario& scenario) {
  LoopOptions options;
  options.record_frames = false;
  options.real_radio = true;
  return ClosedLoop(std::make_shared<const SimScenario>(scenario), options).MakeAgents();
}

TeamRecording GroupRecordings(const std::vector<std::pair<std::string, net::TraceFile>>& files) {
  if (files.empty()) Bad("no recording given");
  TeamRecording team;
  // robot -> part -> file
  std::map<int, std::map<int, const std::pair<std::string, net::TraceFile>*>> parts;
  for (const auto& file : files) {
    const std::string& name = file.first;
    const net::TraceFile& trace = file.second;
    const auto run = trace.header.find("recorded_run");
    if (run == trace.header.end() || !run->is_object() || trace.recorded.size() != trace.entries.size()) {
      Bad(name + ": not a recorded run (no recorded_run header, or not cuv_trace 2)");
    }
    const int size = IntAt(*run, "team", name);
    if (!trace.header.contains("scenario")) Bad(name + ": line 1: scenario: missing");
    if (&file == &files.front()) {
      team.team = size;
      team.scenario = trace.header["scenario"];
    } else if (size != team.team || trace.header["scenario"] != team.scenario) {
      Bad(name + ": a recording of another run (team or scenario differs from " + files.front().first + ")");
    }
    if (BoolAt(*run, "merged", name)) {
      if (files.size() != 1) Bad(name + ": a merged team trace is replayed alone");
      team.merged = trace;
      return team;
    }
    const int robot = IntAt(*run, "robot", name);
    const int part = IntAt(*run, "part", name);
    if (robot < 0 || robot >= size) Bad(name + ": recorded_run.robot: outside the team");
    if (!parts[robot].emplace(part, &file).second) Bad(name + ": robot " + std::to_string(robot) + " part " + std::to_string(part) + " given twice");
  }
  for (int r = 0; r < team.team; ++r) {
    if (!parts.contains(r)) Bad("robot " + std::to_string(r) + ": no recording given");
    RobotRecording rec;
    rec.robot = r;
    int expected = 0;
    for (const auto& [part, file] : parts[r]) {
      if (part != expected) Bad("robot " + std::to_string(r) + ": part " + std::to_string(expected) + " missing");
      const int first = IntAt(file->second.header["recorded_run"], "first_index", file->first);
      if (first != static_cast<int>(rec.entries.size())) Bad(file->first + ": recorded_run.first_index: does not follow the previous part");
      for (std::size_t k = 0; k < file->second.entries.size(); ++k) {
        if (file->second.entries[k].to != r) Bad(file->first + ": line " + std::to_string(k + 2) + ": to: not robot " + std::to_string(r));
        rec.entries.push_back(file->second.entries[k]);
        rec.events.push_back(file->second.recorded[k]);
      }
      ++expected;
    }
    team.robots.push_back(std::move(rec));
  }
  return team;
}

net::TraceFile MergeRecordings(const TeamRecording& team) {
  if (team.merged) return *team.merged;
  const auto n = static_cast<std::size_t>(team.team);
  std::vector<std::size_t> next(n, 0);
  // sent[j][i]: messages j sent that robot i hears; received[j][i]: those i got so far.
  std::vector<std::vector<std::int64_t>> sent(n, std::vector<std::int64_t>(n, 0)), received = sent;
  net::TraceFile merged;
  merged.header["recorded_run"] = {{"team", team.team}, {"merged", true}};
  merged.header["scenario"] = team.scenario;
  merged.header["cuv_trace"] = net::kRecordedTraceVersion;
  std::size_t total = 0;
  for (const RobotRecording& r : team.robots) total += r.entries.size();
  while (merged.entries.size() < total) {
    bool progressed = false;
    for (std::size_t i = 0; i < n && !progressed; ++i) {
      const RobotRecording& r = team.robots[i];
      if (next[i] >= r.entries.size()) continue;
      const net::TraceEntry& e = r.entries[next[i]];
      const bool from_peer = e.from >= 0;
      if (from_peer && (e.from >= team.team || sent[static_cast<std::size_t>(e.from)][i] <= received[static_cast<std::size_t>(e.from)][i])) continue;
      if (from_peer) ++received[static_cast<std::size_t>(e.from)][i];
      const net::RecordedEvent& event = r.events[next[i]];
      for (const std::vector<std::uint8_t>& bytes : event.sent) {
        const messages::DecodeResult d = messages::Decode(bytes);
        if (!d) Bad("robot " + std::to_string(i) + " event " + std::to_string(next[i]) + ": sent: " + d.error);
        for (std::size_t k = 0; k < n; ++k) {
          if (k != i && (d.message->to == messages::kBroadcastId || d.message->to == static_cast<int>(k))) ++sent[i][k];
        }
      }
      net::TraceEntry entry = e;
      entry.index = static_cast<std::int64_t>(merged.entries.size());
      merged.entries.push_back(entry);
      merged.recorded.push_back(event);
      ++next[i];
      progressed = true;
    }
    if (!progressed) break;
  }
  // Recordings that stop at different points (max_bytes, a killed node) merge up to where a
  // robot would need what a peer's recording no longer holds.
  merged.header["recorded_run"]["unmerged_events"] = static_cast<std::int64_t>(total - merged.entries.size());
  return merged;
}

std::string FormatRecordedTrace(const net::TraceFile& trace) {
  std::string text = net::FormatRecordedHeader(trace.header) + "\n";
  for (std::size_t k = 0; k < trace.entries.size(); ++k) text += net::FormatTraceEntry(trace.entries[k], trace.recorded[k]) + "\n";
  return text;
}

RecordedReplay ReplayRecording(const net::TraceFile& trace) {
  agent::Outbox sink;
  ReplayWorld w = MakeReplayWorld(trace, &sink);
  net::World& world = *w.world;
  const auto team = static_cast<std::size_t>(TeamOf(trace));
  std::vector<int> reported(team, -1);
  std::vector<std::int64_t> own(team, 0);
  RecordedReplay result;
  for (std::size_t k = 0; k < trace.entries.size() && !result.divergence; ++k) {
    const net::TraceEntry& e = trace.entries[k];
    const net::RecordedEvent& event = trace.recorded[k];
    const auto step = static_cast<std::int64_t>(k);
    const auto r = static_cast<std::size_t>(e.to);
    const auto diverge = [&](std::string what, std::string recorded, std::string replayed) {
      result.divergence = RecordedDivergence{step, e.to, own[r], std::move(what), std::move(recorded), std::move(replayed)};
    };
    const net::ChannelKey channel = Prepare(w, e, event, step);
    if (!world.IsEnabled(channel)) {
      diverge("event", net::FormatTraceEntry(e), "nothing in flight from " + std::to_string(e.from) + " to " + std::to_string(e.to));
      break;
    }
    const std::vector<std::uint8_t> head = messages::Encode(world.Head(channel));
    if (head != event.bytes) {
      diverge("received message (first differing byte " + std::to_string(FirstByte(event.bytes, head)) + ")", DescribeMessage(event.bytes),
              DescribeMessage(head));
      break;
    }
    sink.clear();
    const net::TraceEntry replayed = world.Apply(net::Step{channel, net::Action::kDeliver});
    ++result.steps;
    net::TraceEntry expected = e;
    expected.index = replayed.index;
    if (replayed != expected) {
      diverge("entry", net::FormatTraceEntry(e), net::FormatTraceEntry(replayed));
      break;
    }
    const net::RecordedEvent observed = Observe(world, e.to, head, sink, &reported);
    if (observed.sent != event.sent) {
      auto [rec, rep] = FirstDifference(event.sent, observed.sent);
      diverge("sent messages", std::move(rec), std::move(rep));
      break;
    }
    const std::optional<net::EpochEnd>& end = observed.epoch_end;
    if (end != event.epoch_end) {
      const bool motion = end && event.epoch_end && end->weights == event.epoch_end->weights;
      diverge(motion ? "motion command" : "epoch end (particle weights)", Describe(event.epoch_end), Describe(end));
      break;
    }
    ++own[r];
  }
  if (!result.divergence) {
    for (const net::ChannelKey& c : world.Enabled()) result.in_flight += static_cast<std::int64_t>(world.Pending(c));
    result.deadlock = net::FindDeadlock(world);
  }
  return result;
}

namespace {

net::RecordedEvent Observe(const net::World& world, int to, std::vector<std::uint8_t> bytes, const agent::Outbox& sink, std::vector<int>* reported) {
  net::RecordedEvent observed;
  observed.bytes = std::move(bytes);
  for (const messages::Message& m : sink) observed.sent.push_back(messages::Encode(m));
  if (const auto* robot = dynamic_cast<const robot::RobotAgent*>(&Unwrapped(world.agent(to)))) {
    int& last = (*reported)[static_cast<std::size_t>(to)];
    if (robot->epoch() > last && robot->epoch_done()) {
      last = robot->epoch();
      observed.epoch_end = onboard::EpochEndOf(*robot);
    }
  }
  return observed;
}

// The recorded prefix applied without checks; then the recorded ticks are handed out at
// quiet moments.
ReplayWorld PrefixWorld(const net::TraceFile& trace, std::int64_t prefix, agent::Outbox* sink) {
  if (prefix < 0 || prefix > static_cast<std::int64_t>(trace.entries.size())) {
    Bad("--from-step " + std::to_string(prefix) + " is outside the trace's 0 … " + std::to_string(trace.entries.size()) + " steps");
  }
  ReplayWorld w = MakeReplayWorld(trace, sink);
  for (std::int64_t k = 0; k < prefix; ++k) {
    const auto u = static_cast<std::size_t>(k);
    const net::ChannelKey channel = Prepare(w, trace.entries[u], trace.recorded[u], k);
    if (!w.world->IsEnabled(channel)) Bad("step " + std::to_string(k) + ": nothing in flight from " + std::to_string(channel.from) + " to " + std::to_string(channel.to));
    (void)w.world->Apply(net::Step{channel, net::Action::kDeliver});
  }
  w.ticks->Arm();
  // Arming does not refill by itself: hand out what is due when the prefix ends quiet.
  if (w.world->Quiescent()) {
    for (messages::Message& tick : w.ticks->OnQuiet(*w.world)) w.world->Tick(std::move(tick));
  }
  return w;
}

}  // namespace

net::TraceFile RecordSchedule(const net::TraceFile& trace, std::int64_t prefix, std::span<const net::Step> schedule,
                              const nlohmann::json& header) {
  agent::Outbox sink;
  ReplayWorld w = PrefixWorld(trace, prefix, &sink);
  net::TraceFile out;
  out.header = trace.header;
  for (const auto& [key, value] : header.items()) out.header[key] = value;
  out.entries.assign(trace.entries.begin(), trace.entries.begin() + prefix);
  out.recorded.assign(trace.recorded.begin(), trace.recorded.begin() + prefix);
  // Epochs the prefix finished are reported already.
  std::vector<int> reported(static_cast<std::size_t>(TeamOf(trace)), -1);
  for (std::size_t k = 0; k < out.entries.size(); ++k) {
    if (out.recorded[k].epoch_end) reported[static_cast<std::size_t>(out.entries[k].to)] = out.recorded[k].epoch_end->epoch;
  }
  for (const net::Step& step : schedule) {
    if (step.action != net::Action::kDeliver) Bad("a recorded run is explored without faults");
    if (!w.world->IsEnabled(step.channel)) Bad("nothing in flight from " + std::to_string(step.channel.from) + " to " + std::to_string(step.channel.to));
    std::vector<std::uint8_t> bytes = messages::Encode(w.world->Head(step.channel));
    sink.clear();
    net::TraceEntry entry = w.world->Apply(step);
    entry.index = static_cast<std::int64_t>(out.entries.size());
    out.recorded.push_back(Observe(*w.world, step.channel.to, std::move(bytes), sink, &reported));
    out.entries.push_back(entry);
  }
  return out;
}

net::Model RecordedModel(const net::TraceFile& trace, std::int64_t prefix) {
  ReplayWorld w = PrefixWorld(trace, prefix, nullptr);
  net::Model model{.initial = std::move(*w.world), .properties = {net::kDeadlockFree}, .check = [](const net::World&) {
                     return std::vector<net::Finding>{};
                   }};
  return model;
}

}  // namespace cuvtrack::sim
