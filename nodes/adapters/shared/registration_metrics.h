#pragma once
// Node-adapter helper: a registration's report as metrics (the names every
// node that registers uses), with a warning in the node's log when many
// source vertices found no match, or when the two faces' sizes say their
// units differ.
#include <fmt/format.h>

#include <string>

#include "graph/api/node.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/registration/nonrigid_icp.h"
#include "base/geometry/unit_ratio.h"

namespace furrow {

inline void report_registration(Metrics& m, Logger& log, const RegistrationReport& r) {
  m.set("registration_marker_rms", r.marker_rms);
  m.set("registration_surface_rms", r.surface_rms);
  m.set("registration_surface_max", r.surface_max);
  m.set("registration_rejected_fraction", r.rejected_fraction);
  m.set("registration_accepted_rms", r.accepted_rms);
  m.set("registration_scale", r.scale);
  m.set("registration_marker_misfit", r.marker_misfit);
  const UnitRatio units = unit_ratio(r.scale);
  m.set("registration_unit_ratio", units.ratio);
  if (units.ratio != 1)
    log.warn(units.known()
                 ? fmt::format("registration: the target measures {:.3g} times the source's size: {} (thresholds given in "
                               "the source's units are scaled by {:.4g} where a node takes units_scale; where it is in "
                               "another unit, state it: the transfer graphs' --set target_units=mm, cm, m, in or ft)",
                               r.scale, units.reading, units.ratio)
                 : fmt::format("registration: units unknown: the target measures {:.3g} times the source's size{}; going "
                               "on in the source's units, thresholds scaled by {:.3g} (where it has a unit, state it: the "
                               "transfer graphs' --set target_units=mm, cm, m, in or ft; if it is a face of the usual size, "
                               "are the markers on the same points of both faces?)",
                               r.scale, units.maybe.empty() ? "" : " (as it would with " + units.maybe + ")", units.ratio));
  if (r.marker_misfit > kMarkerMisfitWarning)
    log.warn(fmt::format("registration: the markers stay {:.2f} of their spread apart after the best similarity (the same "
                         "points on two people: 0.03-0.12; marker {} the farthest): are some landmarks on other points?",
                         r.marker_misfit, r.worst_marker));
  if (r.rejected_fraction <= kLargeRejectedFraction) return;
  log.warn(fmt::format(
      "registration: {:.0f}% of the source's vertices have no accepted match ({:.0f}% beyond the target's border); they "
      "follow their neighbours only (surface RMS over all vertices {:.3g}, largest {:.3g}, target units). A source much "
      "larger than the target (a whole head onto a face: expected), or markers off?",
      100 * r.rejected_fraction, 100 * r.beyond_border_fraction, r.surface_rms, r.surface_max));
}

}  // namespace furrow
