#include "harness/sim/loop_examined.h"

#include <algorithm>
#include <utility>

#include "harness/network/phd_model.h"
#include "harness/sim/closed_loop.h"

namespace cuvtrack::sim {
namespace {

// Faults that only crash one robot: no loss, no cut, so every epoch after the survivors gave
// up on it completes, and what they must bound for it is fixed by the crash alone.
bool OnlyCrash(const network::FaultSpec& f) {
  network::FaultSpec crash_only;
  crash_only.crash = f.crash;
  crash_only.seed = f.seed;
  return f.crash && f == crash_only;
}

// The properties that look at a crashed robot from its survivors' side, by when they must
// have seen it: silent from its crash epoch on, gone kSilentEpochs later, and the survivors'
// cells complete once nobody waits for it any more (the epoch after it was declared gone).
void AddCrashProperties(const SimScenario& s, const network::FaultSpec& f, int steps, std::vector<std::string>* must) {
  if (!OnlyCrash(f) || f.crash->robot >= s.robots.count || s.robots.count < 2 || s.comm_range) return;
  const int c = f.crash->epoch;
  if (c < 1 || steps < c) return;  // crashed before anyone heard it, or after the run
  must->push_back(kSilentBounds);
  must->push_back(kSilenceBound);
  if (s.method == Method::kCuv && steps >= c + kSilentEpochs + 1) must->push_back(kGoneObstacleClear);
  if (steps >= c + kSilentEpochs + 2) must->push_back(kCrashCoverage);
}

}  // namespace

const char* ExaminedUnit(std::string_view p) {
  if (p == kCarSeparation) return "robot_pairs";
  if (p == network::kNoDoubleCounting) return "particle_copies";
  if (p == network::kPhdMatchesCentralized || p == kCrashCoverage || p == kRegatherConverges) return "epochs";
  if (p == kSilentBounds || p == kSilenceBound) return "silent_balls";
  if (p == kGoneObstacleClear) return "gone_obstacles";
  return "robot_epochs";
}

std::vector<std::string> PropertiesThatMustExamine(const SimScenario& s, const network::FaultSpec& f, int steps) {
  const bool cuv = s.method == Method::kCuv;
  const bool tracking = s.task == Task::kTracking;
  // Every robot-epoch is looked at by these, whatever happens.
  std::vector<std::string> must = {network::kDeadlockFree, kEpochsProgress};
  if (cuv) must.push_back(kCuvCoverage);
  // Without faults and with a radio reaching across E every cell is certified, every epoch
  // complete, and every robot plans in its CAR unless the CAR is empty.
  if (!f.any() && !s.comm_range) must.push_back(kCellsMatchCentralized);
  if (!f.any() && cuv && s.robots.count >= 2 && steps >= 1) must.push_back(kCarSeparation);
  if (!f.any() && tracking && steps >= 1) {
    for (const char* p : {kExchangeSetsComplete, network::kNoDoubleCounting, network::kParticlesConserved, network::kPhdMatchesCentralized}) {
      must.push_back(p);
    }
  }
  if (tracking && steps >= 1) must.push_back(kMassAccounted);
  AddCrashProperties(s, f, steps, &must);
  std::sort(must.begin(), must.end());
  return must;
}

std::vector<network::Finding> UnexaminedFindings(const std::vector<std::string>& must, const std::map<std::string, std::int64_t>& examined) {
  std::vector<network::Finding> findings;
  for (const std::string& p : must) {
    const auto it = examined.find(p);
    if (it != examined.end() && it->second > 0) continue;
    findings.push_back({p, std::string("examined no ") + ExaminedUnit(p) + " in a run whose world gave it some: its check passes vacuously"});
  }
  return findings;
}

}  // namespace cuvtrack::sim
