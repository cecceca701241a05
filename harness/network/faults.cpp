#include "harness/network/faults.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/messages/message.h"
#include "core/phd/random.h"
#include "harness/io/decimal.h"
#include "harness/io/input_error.h"
#include "harness/network/draws.h"

namespace cuvtrack::network {
namespace {

// The problem alone: ParseFaultSpec names the field, whichever it is ("--faults", "faults").
[[noreturn]] void BadFaults(const std::string& what) { throw io::InputError(what); }

// Robot ids and epochs: plain decimal integers of at most 9 digits.
constexpr std::uint64_t kMaxSmallInt = 999'999'999;

int SmallInt(const std::string& text, const std::string& what) {
  const std::optional<std::uint64_t> v = io::ParseDecimal(text, kMaxSmallInt);
  if (!v) BadFaults(what + " '" + text + "' is not a decimal integer in [0, 999999999]");
  return static_cast<int>(*v);
}

std::string RateText(double p) {
  std::ostringstream s;
  s.precision(17);
  s << p;
  return s.str();
}

// dup and delay at rate 1 never end a run (every copy is copied again, every message waits
// behind another forever). At 0.99 runs end but can run away: harness/network/README.md
// ("What the maxima cost") has the measured worst cases and the budgets that bound them.
constexpr double kMaxRepeatRate = 0.99;

double Rate(const std::string& key, const std::string& value, double max = 1.0) {
  std::size_t used = 0;
  double p = 0.0;
  // stod accepts leading blanks, hex and "inf"; the grammar takes plain decimals only, and
  // no leading zero before a digit ("00.5", "01"), which other readers take as octal.
  const bool leading_zero = value.size() > 1 && value[0] == '0' && value[1] >= '0' && value[1] <= '9';
  const bool plain = !value.empty() && !leading_zero && value.find_first_not_of("0123456789.eE+-") == std::string::npos;
  try {
    if (plain) p = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(p)) BadFaults(key + " '" + value + "' is not a number");
  if (p < 0.0 || p > max) BadFaults(key + " must be in [0, " + (max == 1.0 ? "1" : "0.99") + "], got " + value);
  return p;
}

// Every piece of `text` between separators, empty ones included ("a::b" has three).
std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> pieces(1);
  for (const char c : text) {
    if (c == separator) {
      pieces.emplace_back();
    } else {
      pieces.back() += c;
    }
  }
  return pieces;
}

// "R+R+…@A-B".
Partition ParsePartition(const std::string& value) {
  const std::size_t at = value.find('@');
  const std::size_t dash = value.find('-', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || dash == std::string::npos) BadFaults("partition '" + value + "' is not ROBOT+ROBOT...@FIRST-LAST");
  Partition p;
  const std::string robots = value.substr(0, at);
  if (robots.empty()) BadFaults("partition '" + value + "' names no robot");
  // Every piece between '+' is a robot: "1++2" and "1+2+" are malformed, not "1+2".
  for (const std::string& robot : Split(robots, '+')) p.robots.push_back(SmallInt(robot, "partition robot"));
  std::sort(p.robots.begin(), p.robots.end());
  if (std::adjacent_find(p.robots.begin(), p.robots.end()) != p.robots.end()) BadFaults("partition '" + value + "' repeats a robot");
  p.first = SmallInt(value.substr(at + 1, dash - at - 1), "partition first epoch");
  p.last = SmallInt(value.substr(dash + 1), "partition last epoch");
  if (p.last < p.first) BadFaults("partition '" + value + "' ends before it starts");
  return p;
}

// "R@E".
Crash ParseCrash(const std::string& value) {
  const std::size_t at = value.find('@');
  if (at == std::string::npos) BadFaults("crash '" + value + "' is not ROBOT@EPOCH");
  return Crash{SmallInt(value.substr(0, at), "crash robot"), SmallInt(value.substr(at + 1), "crash epoch")};
}

// "P" or "P@K".
LateDelivery ParseLate(const std::string& value) {
  const std::size_t at = value.find('@');
  LateDelivery late{.rate = Rate("late", value.substr(0, at)), .epochs = 1};
  if (at != std::string::npos) late.epochs = SmallInt(value.substr(at + 1), "late epochs");
  if (late.epochs < 1) BadFaults("late '" + value + "' must wait at least 1 epoch");
  return late;
}

// "X:Y", two rates in [0, 1]; errors call them `key first` and `key second`.
std::pair<double, double> RatePair(const std::string& key, const std::string& value, const std::string& first,
                                   const std::string& second) {
  const std::vector<std::string> parts = Split(value, ':');
  if (parts.size() != 2) BadFaults(key + " '" + value + "' is not " + first + ":" + second);
  const double x = Rate(key + " " + first, parts[0]);
  return {x, Rate(key + " " + second, parts[1])};
}

// "A>B:P+C>D:Q+…".
std::map<ChannelKey, double> ParseLinks(const std::string& value) {
  std::map<ChannelKey, double> links;
  for (const std::string& item : Split(value, '+')) {
    const std::size_t arrow = item.find('>');
    const std::size_t colon = item.find(':', arrow == std::string::npos ? 0 : arrow);
    if (arrow == std::string::npos || colon == std::string::npos) BadFaults("link '" + item + "' is not FROM>TO:P");
    const std::string name = item.substr(0, colon);
    const ChannelKey link{SmallInt(item.substr(0, arrow), "link robot"), SmallInt(item.substr(arrow + 1, colon - arrow - 1), "link robot")};
    if (link.from == link.to) BadFaults("link '" + name + "' leads from a robot to itself");
    const double p = Rate("link " + name, item.substr(colon + 1));
    if (!links.emplace(link, p).second) BadFaults("link '" + name + "' given twice");
  }
  return links;
}

std::string LinksText(const std::map<ChannelKey, double>& links) {
  std::string text;
  for (const auto& [link, p] : links) {
    text += (text.empty() ? "" : "+") + std::to_string(link.from) + ">" + std::to_string(link.to) + ":" + RateText(p);
  }
  return text;
}

std::string RatePairText(double x, double y) { return RateText(x) + ":" + RateText(y); }

// The `--faults` grammar, item by item (ParseFaultSpec names the field of its errors).
FaultSpec ParseFaultItems(const std::string& text) {
  FaultSpec spec;
  std::optional<std::pair<double, double>> burst_loss;
  std::vector<std::string> seen;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) BadFaults("'" + item + "' is not KEY=VALUE");
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) BadFaults("key '" + key + "' given twice");
    seen.push_back(key);
    if (key == "seed") {
      const std::optional<std::uint64_t> seed = io::ParseDecimal(value);
      if (!seed) BadFaults("seed '" + value + "' is not a decimal integer in [0, 2^64 - 1]");
      spec.seed = *seed;
    } else if (key == "drop") {
      spec.drop = Rate(key, value);
    } else if (key == "dup") {
      spec.duplicate = Rate(key, value, kMaxRepeatRate);
    } else if (key == "delay") {
      spec.delay = Rate(key, value, kMaxRepeatRate);
    } else if (key == "link") {
      spec.links = ParseLinks(value);
    } else if (key == "burst") {
      const auto [good_to_bad, bad_to_good] = RatePair(key, value, "PGB", "PBG");
      spec.burst = BurstLoss{.good_to_bad = good_to_bad, .bad_to_good = bad_to_good};
    } else if (key == "burst_loss") {
      burst_loss = RatePair(key, value, "LG", "LB");
    } else if (key == "late") {
      spec.late = ParseLate(value);
    } else if (key == "partition") {
      spec.partition = ParsePartition(value);
    } else if (key == "crash") {
      spec.crash = ParseCrash(value);
    } else {
      BadFaults("unknown key '" + key + "' (expected drop, dup, delay, link, burst, burst_loss, late, partition, crash, seed)");
    }
  }
  if (!text.empty() && text.back() == ',') BadFaults("trailing ','");
  if (burst_loss) {
    if (!spec.burst) BadFaults("burst_loss needs burst");
    std::tie(spec.burst->loss_good, spec.burst->loss_bad) = *burst_loss;
  }
  return spec;
}

}  // namespace

double BurstLoss::MeanLoss() const {
  if (good_to_bad == 0.0) return loss_good;
  const double bad = good_to_bad / (good_to_bad + bad_to_good);
  return (1.0 - bad) * loss_good + bad * loss_bad;
}

void CheckFaultsNameTeam(const FaultSpec& spec, std::span<const int> team, const std::string& field) {
  const auto check = [&team, &field](int robot, const std::string& item) {
    if (!std::binary_search(team.begin(), team.end(), robot)) {
      throw io::InputError(field, item + ": robot " + std::to_string(robot) + " does not exist (" + std::to_string(team.size()) + " robots)");
    }
  };
  if (spec.crash) check(spec.crash->robot, "crash=" + std::to_string(spec.crash->robot) + "@" + std::to_string(spec.crash->epoch));
  if (spec.partition) {
    for (const int r : spec.partition->robots) check(r, "partition");
  }
  for (const auto& [link, rate] : spec.links) {
    const std::string item = "link " + std::to_string(link.from) + ">" + std::to_string(link.to);
    check(link.from, item);
    check(link.to, item);
  }
}

bool FaultSpec::Cut(int from, int to, int epoch) const {
  if (Crashed(from, epoch) || Crashed(to, epoch)) return true;
  if (!partition || epoch < partition->first || epoch > partition->last) return false;
  const auto inside = [this](int robot) { return std::binary_search(partition->robots.begin(), partition->robots.end(), robot); };
  return inside(from) != inside(to);
}

FaultSpec ParseFaultSpec(const std::string& text, const std::string& field) {
  try {
    return ParseFaultItems(text);
  } catch (const io::InputError& e) {
    throw io::InputError(field, e.problem());
  }
}

FaultSpec ParseFaultSpec(const std::string& text, std::span<const int> team, const std::string& field) {
  FaultSpec spec = ParseFaultSpec(text, field);
  CheckFaultsNameTeam(spec, team, field);
  return spec;
}

std::string FormatFaultSpec(const FaultSpec& spec) {
  std::vector<std::string> items;
  if (spec.drop > 0.0) items.push_back("drop=" + RateText(spec.drop));
  if (spec.duplicate > 0.0) items.push_back("dup=" + RateText(spec.duplicate));
  if (spec.delay > 0.0) items.push_back("delay=" + RateText(spec.delay));
  if (!spec.links.empty()) items.push_back("link=" + LinksText(spec.links));
  if (const std::optional<BurstLoss>& b = spec.burst) {
    items.push_back("burst=" + RatePairText(b->good_to_bad, b->bad_to_good));
    if (b->loss_good != BurstLoss{}.loss_good || b->loss_bad != BurstLoss{}.loss_bad) {
      items.push_back("burst_loss=" + RatePairText(b->loss_good, b->loss_bad));
    }
  }
  if (spec.late) items.push_back("late=" + RateText(spec.late->rate) + "@" + std::to_string(spec.late->epochs));
  if (spec.partition) {
    std::string robots;
    for (const int r : spec.partition->robots) robots += (robots.empty() ? "" : "+") + std::to_string(r);
    items.push_back("partition=" + robots + "@" + std::to_string(spec.partition->first) + "-" + std::to_string(spec.partition->last));
  }
  if (spec.crash) items.push_back("crash=" + std::to_string(spec.crash->robot) + "@" + std::to_string(spec.crash->epoch));
  if (spec.seed) items.push_back("seed=" + std::to_string(*spec.seed));
  std::string text;
  for (const std::string& i : items) text += (text.empty() ? "" : ",") + i;
  return text;
}

std::uint64_t FaultStreamSeed(const FaultSpec& spec, std::uint64_t run_seed) {
  return Mix64(spec.seed.value_or(run_seed) ^ 0xfa17fa17fa17fa17ULL);
}

void ConfigureWorld(const FaultSpec& spec, World* world) {
  std::vector<int> team;
  for (const auto& a : world->agents()) team.push_back(a->id());  // ascending
  CheckFaultsNameTeam(spec, team);
  world->set_late_epochs(spec.late ? spec.late->epochs : 1);
}

bool FaultInjector::Chance(double p) { return p > 0.0 && phd::UniformUnit(rng_) < p; }

bool FaultInjector::BurstLoses(const ChannelKey& channel) {
  const BurstLoss& chain = *spec_.burst;
  bool& bad = bad_[channel];  // a new link starts Good
  const bool lost = Chance(bad ? chain.loss_bad : chain.loss_good);
  if (Chance(bad ? chain.bad_to_good : chain.good_to_bad)) bad = !bad;
  return lost;
}

Action FaultInjector::Decide(const World& world, const ChannelKey& channel) {
  if (!spec_.any() || channel.from == messages::kDriverId) return Action::kDeliver;  // starts are not network traffic
  if (spec_.Cut(channel.from, channel.to, world.Head(channel).session)) return Action::kDrop;
  // Both losses are drawn, in this order, so that the chain steps once per attempt.
  const bool dropped = Chance(spec_.DropRate(channel));
  const bool burst_lost = spec_.burst && BurstLoses(channel);
  if (dropped || burst_lost) return Action::kDrop;
  if (spec_.late && Chance(spec_.late->rate)) return Action::kLate;
  if (Chance(spec_.duplicate)) return Action::kDuplicate;
  if (world.Pending(channel) > 1 && Chance(spec_.delay)) return Action::kDelay;
  return Action::kDeliver;
}

}  // namespace cuvtrack::network
