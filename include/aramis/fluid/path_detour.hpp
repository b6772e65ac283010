#pragma once
// Stirring points outside the fluid (thesis 5.7.4: "projected to the nearest valid point within the fluid").
// Projecting every blocked point on its own leaves a straight path that runs into an obstacle pushing the
// fluid head-on against it, where the no-slip wall stops the particle at the stagnation point. So a run of
// the path that comes closer than `clearance_cells` to an obstacle is replaced by the shortest 8-connected
// route through the cells that keep that clearance, from the last free sample before the run to the first
// free one after it, traversed in the same time span. The fluid is stirred along the detour and flows
// around the obstacle; the particle follows it.
#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/stirring_path.hpp"

namespace aramis::fluid {

StirringPath detourAroundObstacles(const StirringPath& path, const FlagGrid& flags, double clearance_cells = 1.0);

}  // namespace aramis::fluid
