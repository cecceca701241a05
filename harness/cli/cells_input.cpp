#include "harness/cli/cells_input.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <span>
#include <utility>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/geometry/uncertainty.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::json;

// ---- Field paths -------------------------------------------------------------------------

std::string Member(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string Index(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

// ---- Strict parsing ----------------------------------------------------------------------

// Tracks where the parser is, so that a duplicate key can be reported by its field path.
// nlohmann::json keeps the last of repeated keys silently; other parsers keep the first, so a
// file with repeated keys means different things to different tools and is rejected.
// The path is assembled only on error: building it per value would cost O(depth²) on deeply
// nested (hostile) input.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.push_back(Frame{.is_array = false, .index = 0, .key = {}, .keys = {}});
        break;
      case json::parse_event_t::array_start:
        frames_.push_back(Frame{.is_array = true, .index = 0, .key = {}, .keys = {}});
        break;
      case json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.keys.insert(frame.key).second) throw InputError(CurrentPath(), "duplicate key");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        ElementDone();
        break;
      case json::parse_event_t::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;  // Of the array element being parsed.
    std::string key;        // Of the object member being parsed.
    std::set<std::string> keys;
  };

  // Path of the value being parsed in the innermost container.
  [[nodiscard]] std::string CurrentPath() const {
    std::string path;
    for (const Frame& frame : frames_) path = frame.is_array ? Index(path, frame.index) : Member(path, frame.key);
    return path;
  }

  void ElementDone() {
    if (!frames_.empty() && frames_.back().is_array) ++frames_.back().index;
  }

  std::vector<Frame> frames_;
};

// nlohmann's messages start with "[json.exception.parse_error.101] "; the tag means nothing
// to a user.
std::string WithoutExceptionTag(const char* what) {
  const std::string message = what;
  const std::size_t end = message.find("] ");
  return message.rfind("[json.exception.", 0) == 0 && end != std::string::npos ? message.substr(end + 2) : message;
}

json ParseJson(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end(), DuplicateKeyGuard{});
  } catch (const json::exception& e) {
    // Syntax errors (parse_error) and numbers beyond double range (out_of_range.406).
    throw InputError("", "invalid JSON: " + WithoutExceptionTag(e.what()));
  }
}

// An error from a geometry check about `path`. Geometry messages that already name the element
// ("robots[1] (id 1): position coincides with ...") keep their own location, rather than
// being prefixed with the path a second time.
InputError LocatedError(const std::string& path, const std::string& message) {
  const std::size_t colon = message.find(": ");
  if (message.rfind(path + "[", 0) == 0 && colon != std::string::npos) {
    return InputError(message.substr(0, colon), message.substr(colon + 2));
  }
  return InputError(path, message);
}

// ---- Typed access ------------------------------------------------------------------------

std::string TypeName(const json& value) {
  if (value.is_number()) return "a number";
  if (value.is_boolean()) return "a boolean";
  if (value.is_string()) return "a string";
  if (value.is_array()) return "an array";
  if (value.is_object()) return "an object";
  return "null";
}

std::string AllowedKeys(std::span<const std::string_view> allowed) {
  std::string list;
  for (const std::string_view key : allowed) list += (list.empty() ? "" : ", ") + std::string(key);
  return list;
}

void RequireObject(const json& value, const std::string& path, std::span<const std::string_view> allowed) {
  if (!value.is_object()) throw InputError(path, "expected an object, got " + TypeName(value));
  for (const auto& [key, member] : value.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw InputError(Member(path, key), "unknown key (allowed: " + AllowedKeys(allowed) + ")");
    }
  }
}

const json& RequireMember(const json& object, std::string_view key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) throw InputError(Member(path, key), "missing");
  return *it;
}

const json* OptionalMember(const json& object, std::string_view key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

double RequireFiniteNumber(const json& value, const std::string& path) {
  if (!value.is_number()) throw InputError(path, "expected a number, got " + TypeName(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) throw InputError(path, "not a finite number");
  return number;
}

const json& RequireArray(const json& value, const std::string& path) {
  if (!value.is_array()) throw InputError(path, "expected an array, got " + TypeName(value));
  return value;
}

// Exactly [x, y] with finite numbers.
geometry::Vec2 RequirePoint(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) {
    throw InputError(path, "expected a point [x, y], got " +
                               (value.is_array() ? "an array of " + std::to_string(value.size()) : TypeName(value)));
  }
  return {RequireFiniteNumber(value[0], Index(path, 0)), RequireFiniteNumber(value[1], Index(path, 1))};
}

// JSON does not tell integers from reals, and writers differ (Python's json writes 2.0 for a
// float), so any number with an integral value in int range is an id.
int RequireId(const json& value, const std::string& path) {
  if (value.is_number_integer()) {
    // is_number_integer covers unsigned; compare in the widest signed/unsigned type.
    const bool fits = value.is_number_unsigned()
                          ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                          : value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                value.get<std::int64_t>() <= std::numeric_limits<int>::max();
    if (!fits) throw InputError(path, "out of range for a 32-bit integer");
    return static_cast<int>(value.get<std::int64_t>());
  }
  const double number = RequireFiniteNumber(value, path);
  if (number != std::floor(number)) throw InputError(path, "expected an integer, got " + value.dump());
  if (number < std::numeric_limits<int>::min() || number > std::numeric_limits<int>::max()) {
    throw InputError(path, "out of range for a 32-bit integer");
  }
  return static_cast<int>(number);
}

// ---- Fields ------------------------------------------------------------------------------

geometry::Environment ParseEnvironment(const json& value, const std::string& path) {
  const json& array = RequireArray(value, path);
  if (array.size() < 3) {
    throw InputError(path, "expected at least 3 vertices, got " + std::to_string(array.size()));
  }
  std::vector<geometry::Vec2> vertices;
  vertices.reserve(array.size());
  for (std::size_t k = 0; k < array.size(); ++k) vertices.push_back(RequirePoint(array[k], Index(path, k)));
  try {
    return geometry::Environment(std::move(vertices));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

Eigen::Matrix2d RequireMatrix2(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) {
    throw InputError(path, "expected a 2x2 matrix [[a, b], [c, d]], got " +
                               (value.is_array() ? "an array of " + std::to_string(value.size()) : TypeName(value)));
  }
  Eigen::Matrix2d matrix;
  for (std::size_t row = 0; row < 2; ++row) {
    const std::string row_path = Index(path, row);
    const json& row_value = value[row];
    if (!row_value.is_array() || row_value.size() != 2) {
      throw InputError(row_path, "expected a matrix row [a, b], got " +
                                     (row_value.is_array() ? "an array of " + std::to_string(row_value.size())
                                                           : TypeName(row_value)));
    }
    for (std::size_t col = 0; col < 2; ++col) {
      matrix(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) =
          RequireFiniteNumber(row_value[col], Index(row_path, col));
    }
  }
  return matrix;
}

// Same tolerances as geometry::CheckCovariance documents, checked here to give a precise
// message; geometry's own check still runs afterwards and stays the authority.
void CheckCovarianceField(const Eigen::Matrix2d& sigma, const std::string& path) {
  const double scale = sigma.cwiseAbs().maxCoeff();
  if (std::abs(sigma(0, 1) - sigma(1, 0)) > 1e-9 * scale) throw InputError(path, "not symmetric");
  // Smallest eigenvalue of the symmetric part, in closed form.
  const double mean = 0.5 * (sigma(0, 0) + sigma(1, 1));
  const double half_gap = std::hypot(0.5 * (sigma(0, 0) - sigma(1, 1)), 0.5 * (sigma(0, 1) + sigma(1, 0)));
  if (mean - half_gap < -1e-12 * scale) throw InputError(path, "not positive semi-definite");
}

double ParseRho(const json& robot, const std::string& path, double c) {
  const json* rho = OptionalMember(robot, "rho");
  const json* covariance = OptionalMember(robot, "covariance");
  if (rho != nullptr && covariance != nullptr) throw InputError(path, "give exactly one of rho or covariance, not both");
  if (rho == nullptr && covariance == nullptr) throw InputError(path, "missing rho or covariance (give exactly one)");
  if (rho != nullptr) {
    const std::string rho_path = Member(path, "rho");
    const double value = RequireFiniteNumber(*rho, rho_path);
    if (value < 0.0) throw InputError(rho_path, "negative (must be >= 0)");
    return value;
  }
  const std::string covariance_path = Member(path, "covariance");
  const Eigen::Matrix2d sigma = RequireMatrix2(*covariance, covariance_path);
  CheckCovarianceField(sigma, covariance_path);
  try {
    return geometry::UncertaintyRadius(sigma, c);
  } catch (const std::invalid_argument& e) {
    throw InputError(covariance_path, e.what());
  }
}

geometry::RobotEstimate ParseRobot(const json& value, const std::string& path, double c) {
  RequireObject(value, path, kRobotKeys);
  geometry::RobotEstimate robot;
  robot.id = RequireId(RequireMember(value, "id", path), Member(path, "id"));
  robot.position = RequirePoint(RequireMember(value, "position", path), Member(path, "position"));
  robot.rho = ParseRho(value, path, c);
  return robot;
}

// Team-level rules, checked here so that the message names the robot's field; geometry's
// ValidateRobots runs afterwards as the authority (e.g. for its own notion of "outside").
void CheckTeam(const geometry::Environment& environment, std::span<const geometry::RobotEstimate> robots,
               const std::string& path) {
  std::map<int, std::size_t> index_of_id;
  std::map<std::pair<double, double>, std::size_t> index_of_position;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    const std::string robot_path = Index(path, k);
    const auto [id_it, id_is_new] = index_of_id.emplace(robots[k].id, k);
    if (!id_is_new) {
      throw InputError(Member(robot_path, "id"), "duplicate id " + std::to_string(robots[k].id) + " (also " +
                                                     Index(path, id_it->second) + ")");
    }
    if (!environment.Contains(robots[k].position)) {
      throw InputError(Member(robot_path, "position"), "outside the environment");
    }
    // +0.0 turns -0.0 into 0.0, so the two spellings of the origin coincide.
    const std::pair<double, double> key{robots[k].position.x() + 0.0, robots[k].position.y() + 0.0};
    const auto [position_it, position_is_new] = index_of_position.emplace(key, k);
    if (!position_is_new) {
      throw InputError(Member(robot_path, "position"), "coincides with " + Index(path, position_it->second));
    }
  }
  try {
    geometry::ValidateRobots(environment, robots);
  } catch (const std::invalid_argument& e) {
    throw LocatedError(path, e.what());
  }
}

double ParseOptionalScalar(const json& root, std::string_view key, double fallback) {
  const json* value = OptionalMember(root, key);
  return value == nullptr ? fallback : RequireFiniteNumber(*value, std::string(key));
}

std::string ReadAll(std::istream& in) {
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string ReadFileText(const std::string& path) {
  if (path == "-") {
    std::string text = ReadAll(std::cin);
    if (std::cin.bad()) throw InputError("<stdin>", "cannot read");
    return text;
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "cannot read: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  std::string text = ReadAll(in);
  if (in.bad()) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  return text;
}

}  // namespace

InputError::InputError(std::string field, std::string problem)
    : std::runtime_error(field.empty() ? problem : field + ": " + problem),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

CellsInput ParseCellsInput(std::string_view json_text) {
  const json root = ParseJson(json_text);
  RequireObject(root, "", kTopLevelKeys);

  const double c = ParseOptionalScalar(root, "c", 3.0);
  if (c <= 0.0) throw InputError("c", "must be > 0");
  const double b_buffer = ParseOptionalScalar(root, "b_buffer", 0.0);
  if (b_buffer < 0.0) throw InputError("b_buffer", "negative (must be >= 0)");

  geometry::Environment environment = ParseEnvironment(RequireMember(root, "environment", ""), "environment");

  const json& robots_json = RequireArray(RequireMember(root, "robots", ""), "robots");
  if (robots_json.empty()) throw InputError("robots", "expected at least one robot");
  std::vector<geometry::RobotEstimate> robots;
  robots.reserve(robots_json.size());
  for (std::size_t k = 0; k < robots_json.size(); ++k) {
    robots.push_back(ParseRobot(robots_json[k], Index("robots", k), c));
  }
  CheckTeam(environment, robots, "robots");

  return CellsInput{.environment = std::move(environment), .robots = std::move(robots), .c = c, .b_buffer = b_buffer};
}

CellsInput ReadCellsInput(const std::string& path) {
  const std::string text = ReadFileText(path);
  try {
    return ParseCellsInput(text);
  } catch (const InputError& e) {
    // Whole-document problems (syntax) are located by the file; field problems by the field.
    if (e.field().empty()) throw InputError(path == "-" ? "<stdin>" : path, e.problem());
    throw;
  }
}

}  // namespace cuvtrack::cli
