#include "harness/network/faults.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/messages/message.h"
#include "harness/io/input_error.h"
#include "harness/network/scheduler.h"

namespace cuvtrack::network {
namespace {

[[noreturn]] void BadFaults(const std::string& what) { throw io::InputError("--faults", what); }

// A whole-string non-negative integer of at most 9 digits (robot ids, epochs).
int SmallInt(const std::string& text, const std::string& what) {
  int v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || text.size() > 9 || ec != std::errc() || ptr != text.data() + text.size() || v < 0) {
    BadFaults(what + " '" + text + "' is not a non-negative integer");
  }
  return v;
}

std::string RateText(double p) {
  std::ostringstream s;
  s.precision(17);
  s << p;
  return s.str();
}

// dup and delay at rate 1 never end a run (every copy is copied again, every message waits
// behind another forever), and near 1 the run grows as 1/(1 − p); 0.99 is still seconds.
constexpr double kMaxRepeatRate = 0.99;

double Rate(const std::string& key, const std::string& value, double max = 1.0) {
  std::size_t used = 0;
  double p = 0.0;
  // stod accepts leading blanks, hex and "inf"; the grammar takes plain decimals only.
  const bool plain = !value.empty() && value.find_first_not_of("0123456789.eE+-") == std::string::npos;
  try {
    if (plain) p = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(p)) BadFaults(key + " '" + value + "' is not a number");
  if (p < 0.0 || p > max) BadFaults(key + " must be in [0, " + (max == 1.0 ? "1" : "0.99") + "], got " + value);
  return p;
}

// "R+R+…@A-B".
Partition ParsePartition(const std::string& value) {
  const std::size_t at = value.find('@');
  const std::size_t dash = value.find('-', at == std::string::npos ? 0 : at);
  if (at == std::string::npos || dash == std::string::npos) BadFaults("partition '" + value + "' is not ROBOT+ROBOT...@FIRST-LAST");
  Partition p;
  std::stringstream robots(value.substr(0, at));
  std::string robot;
  while (std::getline(robots, robot, '+')) p.robots.push_back(SmallInt(robot, "partition robot"));
  if (p.robots.empty()) BadFaults("partition '" + value + "' names no robot");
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


}  // namespace

bool FaultSpec::Cut(int from, int to, int epoch) const {
  if (Crashed(from, epoch) || Crashed(to, epoch)) return true;
  if (!partition || epoch < partition->first || epoch > partition->last) return false;
  const auto inside = [this](int robot) { return std::binary_search(partition->robots.begin(), partition->robots.end(), robot); };
  return inside(from) != inside(to);
}

FaultSpec ParseFaultSpec(const std::string& text) {
  FaultSpec spec;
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
      std::uint64_t seed = 0;
      const auto [ptr, ec] = std::from_chars(value.data(), value.data() + value.size(), seed);
      if (value.empty() || ec != std::errc() || ptr != value.data() + value.size()) BadFaults("seed '" + value + "' is not an unsigned integer");
      spec.seed = seed;
    } else if (key == "drop") {
      spec.drop = Rate(key, value);
    } else if (key == "dup") {
      spec.duplicate = Rate(key, value, kMaxRepeatRate);
    } else if (key == "delay") {
      spec.delay = Rate(key, value, kMaxRepeatRate);
    } else if (key == "partition") {
      spec.partition = ParsePartition(value);
    } else if (key == "crash") {
      spec.crash = ParseCrash(value);
    } else {
      BadFaults("unknown key '" + key + "' (expected drop, dup, delay, partition, crash, seed)");
    }
  }
  if (!text.empty() && text.back() == ',') BadFaults("trailing ','");
  return spec;
}

std::string FormatFaultSpec(const FaultSpec& spec) {
  std::vector<std::string> items;
  if (spec.drop > 0.0) items.push_back("drop=" + RateText(spec.drop));
  if (spec.duplicate > 0.0) items.push_back("dup=" + RateText(spec.duplicate));
  if (spec.delay > 0.0) items.push_back("delay=" + RateText(spec.delay));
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

Action FaultInjector::Decide(const World& world, const ChannelKey& channel) {
  if (!spec_.any() || channel.from == messages::kHarnessId) return Action::kDeliver;  // starts are not network traffic
  if (spec_.Cut(channel.from, channel.to, world.Head(channel).session)) return Action::kDrop;
  if (spec_.drop > 0.0 && UnitDraw(rng_) < spec_.drop) return Action::kDrop;
  if (spec_.duplicate > 0.0 && UnitDraw(rng_) < spec_.duplicate) return Action::kDuplicate;
  if (spec_.delay > 0.0 && world.Pending(channel) > 1 && UnitDraw(rng_) < spec_.delay) return Action::kDelay;
  return Action::kDeliver;
}

}  // namespace cuvtrack::network
