#pragma once
// Node-adapter helper: a registration's report as metrics (the names every
// node that registers uses) and the warning for a large rejected fraction.
#include <fmt/format.h>

#include <string>

#include "graph/types/metrics.h"
#include "nodes/registration/nonrigid_icp.h"

namespace furrow {

inline void set_registration_metrics(Metrics& m, const RegistrationReport& r, const std::string& prefix = "") {
  m.set(prefix + "registration_marker_rms", r.marker_rms);
  m.set(prefix + "registration_surface_rms", r.surface_rms);
  m.set(prefix + "registration_surface_max", r.surface_max);
  m.set(prefix + "registration_rejected_fraction", r.rejected_fraction);
  m.set(prefix + "registration_accepted_rms", r.accepted_rms);
}

inline std::string rejected_warning(const RegistrationReport& r) {
  return fmt::format(
      "registration: {:.0f}% of the source's vertices have no accepted match ({:.0f}% beyond the target's border); they "
      "follow their neighbours only (surface RMS over all vertices {:.3g}, largest {:.3g}, target units). A source much "
      "larger than the target, or markers off?",
      100 * r.rejected_fraction, 100 * r.beyond_border_fraction, r.surface_rms, r.surface_max);
}

}  // namespace furrow
