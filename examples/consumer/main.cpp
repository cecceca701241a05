// Two robots in a 10 m square: their CUV cells, and a message through the wire encoding.
// Prints "cells 2 areas A0 A1 wire ok" and exits 0 when the installed library behaves.
#include <iostream>
#include <vector>

#include "core/geometry/convex_polygon.h"
#include "core/geometry/diagram.h"
#include "core/messages/message.h"

int main() {
  using cuvtrack::geometry::Vec2;
  const cuvtrack::geometry::Environment square({Vec2(0, 0), Vec2(10, 0), Vec2(10, 10), Vec2(0, 10)});
  const std::vector<cuvtrack::geometry::RobotEstimate> team = {{0, Vec2(2, 5), 0.5}, {1, Vec2(8, 5), 0.5}};
  const auto cells = cuvtrack::geometry::ComputeDiagram(square, team, 0.0);
  cuvtrack::messages::Message message;
  message.kind = cuvtrack::messages::Kind::kBeacon;
  message.from = 0;
  message.values = {2.0, 5.0, 0.5};
  const auto decoded = cuvtrack::messages::Decode(cuvtrack::messages::Encode(message));
  const bool wire_ok = decoded && *decoded.message == message;
  std::cout << "cells " << cells.size() << " areas " << cuvtrack::geometry::Area(cells[0].cuv) << " "
            << cuvtrack::geometry::Area(cells[1].cuv) << " wire " << (wire_ok ? "ok" : "broken") << "\n";
  return wire_ok && cells.size() == 2 ? 0 : 1;
}
