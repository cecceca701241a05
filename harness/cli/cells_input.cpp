#include "harness/cli/cells_input.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <utility>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/geometry/uncertainty.h"
#include "core/geometry/voronoi.h"

namespace cuvtrack::cli {
namespace {

using nlohmann::json;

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
  for (std::size_t k = 0; k < array.size(); ++k) vertices.push_back(RequirePoint(array[k], IndexPath(path, k)));
  try {
    return geometry::Environment(std::move(vertices));
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
}

Eigen::Matrix2d RequireMatrix2(const json& value, const std::string& path) {
  if (!value.is_array() || value.size() != 2) {
    throw InputError(path, "expected a 2x2 matrix [[a, b], [c, d]], got " +
                               (value.is_array() ? "an array of " + std::to_string(value.size()) : JsonTypeName(value)));
  }
  Eigen::Matrix2d matrix;
  for (std::size_t row = 0; row < 2; ++row) {
    const std::string row_path = IndexPath(path, row);
    const json& row_value = value[row];
    if (!row_value.is_array() || row_value.size() != 2) {
      throw InputError(row_path, "expected a matrix row [a, b], got " +
                                     (row_value.is_array() ? "an array of " + std::to_string(row_value.size())
                                                           : JsonTypeName(row_value)));
    }
    for (std::size_t col = 0; col < 2; ++col) {
      matrix(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(col)) =
          RequireFiniteNumber(row_value[col], IndexPath(row_path, col));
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
    const std::string rho_path = MemberPath(path, "rho");
    const double value = RequireFiniteNumber(*rho, rho_path);
    if (value < 0.0) throw InputError(rho_path, "negative (must be >= 0)");
    return value;
  }
  const std::string covariance_path = MemberPath(path, "covariance");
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
  robot.id = RequireId(RequireMember(value, "id", path), MemberPath(path, "id"));
  robot.position = RequirePoint(RequireMember(value, "position", path), MemberPath(path, "position"));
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
    const std::string robot_path = IndexPath(path, k);
    const auto [id_it, id_is_new] = index_of_id.emplace(robots[k].id, k);
    if (!id_is_new) {
      throw InputError(MemberPath(robot_path, "id"), "duplicate id " + std::to_string(robots[k].id) + " (also " +
                                                     IndexPath(path, id_it->second) + ")");
    }
    if (!environment.Contains(robots[k].position)) {
      throw InputError(MemberPath(robot_path, "position"), "outside the environment");
    }
    // +0.0 turns -0.0 into 0.0, so the two spellings of the origin coincide.
    const std::pair<double, double> key{robots[k].position.x() + 0.0, robots[k].position.y() + 0.0};
    const auto [position_it, position_is_new] = index_of_position.emplace(key, k);
    if (!position_is_new) {
      throw InputError(MemberPath(robot_path, "position"), "coincides with " + IndexPath(path, position_it->second));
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

}  // namespace

CellsInput ParseCellsInput(std::string_view json_text) {
  const json root = ParseStrictJson(json_text);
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
    robots.push_back(ParseRobot(robots_json[k], IndexPath("robots", k), c));
  }
  CheckTeam(environment, robots, "robots");

  return CellsInput{.environment = std::move(environment), .robots = std::move(robots), .c = c, .b_buffer = b_buffer};
}

CellsInput ReadCellsInput(const std::string& path) { return ReadAndParseInput(path, ParseCellsInput); }

}  // namespace cuvtrack::cli
