#pragma once
// Node-adapter helper: a registration's report as metrics (the names every
// node that registers uses), with a warning in the node's log when many
// source vertices found no match.
#include <fmt/format.h>

#include <string>

#include "graph/node.h"
#include "graph/types/metrics.h"
#include "nodes/registration/nonrigid_icp.h"

namespace furrow {

inline void report_registration(Metrics& m, Logger& log, const RegistrationReport& r) {
  m.set("registration_marker_rms", r.marker_rms);
  m.set("registration_surface_rms", r.surface_rms);
  m.set("registration_surface_max", r.surface_max);
  m.set("registration_rejected_fraction", r.rejected_fraction);
  m.set("registration_accepted_rms", r.accepted_rms);
  if (r.rejected_fraction <= kLargeRejectedFraction) return;
  log.warn(fmt::format(
      "registration: {:.0f}% of the source's vertices have no accepted match ({:.0f}% beyond the target's border); they "
      "follow their neighbours only (surface RMS over all vertices {:.3g}, largest {:.3g}, target units). A source much "
      "larger than the target, or markers off?",
      100 * r.rejected_fraction, 100 * r.beyond_border_fraction, r.surface_rms, r.surface_max));
}

}  // namespace furrow
