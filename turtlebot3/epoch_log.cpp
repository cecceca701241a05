#include "turtlebot3/epoch_log.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace cuvtrack::tb3 {
namespace {

void Real(std::string* out, double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, " %a", x);
  *out += buffer;
}

void Word(std::string* out, std::string_view word, long long n) {
  *out += ' ';
  *out += word;
  *out += ' ';
  *out += std::to_string(n);
}

void Points(std::string* out, std::string_view word, const std::vector<geometry::Vec2>& points) {
  Word(out, word, static_cast<long long>(points.size()));
  for (const geometry::Vec2& p : points) {
    Real(out, p.x());
    Real(out, p.y());
  }
}

// Reads the tokens of one line; any failure sticks.
class Reader {
 public:
  explicit Reader(std::string_view line) : in_(std::string(line)) {}
  bool Expect(std::string_view word) {
    std::string w;
    ok_ = ok_ && (in_ >> w) && w == word;
    return ok_;
  }
  double Real() {
    std::string w;
    ok_ = ok_ && (in_ >> w);
    if (!ok_) return 0.0;
    char* end = nullptr;
    const double x = std::strtod(w.c_str(), &end);
    ok_ = end == w.c_str() + w.size();
    return x;
  }
  long long Int() {
    long long n = 0;
    ok_ = ok_ && (in_ >> n);
    return n;
  }
  std::size_t Count() {
    const long long n = Int();
    ok_ = ok_ && n >= 0 && n < (1 << 24);
    return ok_ ? static_cast<std::size_t>(n) : 0;
  }
  std::vector<geometry::Vec2> Points(std::string_view word) {
    std::vector<geometry::Vec2> points;
    if (!Expect(word)) return points;
    const std::size_t n = Count();
    for (std::size_t k = 0; k < n && ok_; ++k) {
      const double x = Real();
      const double y = Real();
      points.emplace_back(x, y);
    }
    return points;
  }
  [[nodiscard]] bool done() {
    std::string w;
    return ok_ && !(in_ >> w);
  }

 private:
  std::istringstream in_;
  bool ok_ = true;
};

}  // namespace

std::string FormatEpochRecord(const EpochRecord& r) {
  std::string out = "robot " + std::to_string(r.robot);
  Word(&out, "epoch", r.epoch);
  out += " tick";
  Real(&out, r.tick_time);
  out += " pose";
  Real(&out, r.pose_stamp);
  out += " scan";
  Real(&out, r.scan_stamp);
  out += " est";
  Real(&out, r.estimate.x());
  Real(&out, r.estimate.y());
  out += " rho";
  Real(&out, r.rho);
  Word(&out, "certified", r.certified ? 1 : 0);
  Word(&out, "z", static_cast<long long>(r.scan.size()));
  for (const phd::Measurement& z : r.scan) {
    Real(&out, z.range);
    Real(&out, z.bearing);
  }
  Word(&out, "p", static_cast<long long>(r.ids.size()));
  for (std::size_t k = 0; k < r.ids.size(); ++k) {
    out += ' ' + std::to_string(r.ids[k]);
    Real(&out, k < r.weights.size() ? r.weights[k] : 0.0);
  }
  return out;
}

std::string FormatWorldRecord(const WorldRecord& r) {
  std::string out = "world " + std::to_string(r.epoch) + " time";
  Real(&out, r.time);
  Points(&out, "robots", r.robots);
  Points(&out, "targets", r.targets);
  return out;
}

std::optional<EpochRecord> ParseEpochRecord(std::string_view line) {
  Reader in(line);
  EpochRecord r;
  if (!in.Expect("robot")) return std::nullopt;
  r.robot = static_cast<int>(in.Int());
  in.Expect("epoch");
  r.epoch = static_cast<int>(in.Int());
  in.Expect("tick");
  r.tick_time = in.Real();
  in.Expect("pose");
  r.pose_stamp = in.Real();
  in.Expect("scan");
  r.scan_stamp = in.Real();
  in.Expect("est");
  const double x = in.Real();
  const double y = in.Real();
  r.estimate = geometry::Vec2(x, y);
  in.Expect("rho");
  r.rho = in.Real();
  in.Expect("certified");
  r.certified = in.Int() != 0;
  in.Expect("z");
  const std::size_t nz = in.Count();
  for (std::size_t k = 0; k < nz; ++k) {
    const double range = in.Real();
    const double bearing = in.Real();
    r.scan.push_back({range, bearing});
  }
  in.Expect("p");
  const std::size_t np = in.Count();
  for (std::size_t k = 0; k < np; ++k) {
    r.ids.push_back(static_cast<std::int32_t>(in.Int()));
    r.weights.push_back(in.Real());
  }
  if (!in.done()) return std::nullopt;
  return r;
}

std::optional<WorldRecord> ParseWorldRecord(std::string_view line) {
  Reader in(line);
  WorldRecord r;
  if (!in.Expect("world")) return std::nullopt;
  r.epoch = static_cast<int>(in.Int());
  in.Expect("time");
  r.time = in.Real();
  r.robots = in.Points("robots");
  r.targets = in.Points("targets");
  if (!in.done()) return std::nullopt;
  return r;
}

}  // namespace cuvtrack::tb3
