#pragma once
// The `gains` param that names per-region wrinkle gains (map.region_gain,
// transfer.wrinkles, mesh.region_gain_check): region=gain entries, or a YAML
// map {forehead: 1.5, nasolabial_L: 0}. Node adapters only.
#include <string>
#include <utility>
#include <vector>

#include "graph/api/node.h"
#include "graph/api/param_binding.h"
#include "nodes/stages/face_model/face_regions.h"

namespace furrow {

struct GainsOption {
  std::vector<std::string> gains;
};

// The binding, its doc opening with `what` the node calls the gains.
inline ParamBinding<GainsOption> gains_params(const std::string& what) {
  return ParamBinding<GainsOption>().add("gains", &GainsOption::gains,
                                         what +
                                             ": region=gain entries or a map {forehead: 1.5, nasolabial_L: 0}; regions forehead, "
                                             "glabella, crows_feet_L/R, under_eye_L/R, nasolabial_L/R, cheek_L/R, chin (L: the "
                                             "subject's left)");
}

// Parsed and checked: std::invalid_argument "param 'gains': ..." (at
// validate, the node's line) for an entry that is not region=gain, an
// unknown region or a negative gain.
inline std::vector<std::pair<std::string, double>> region_gains_param(const Params& p) {
  try {
    static const ParamBinding<GainsOption> reader = gains_params("");  // the doc does not matter for reading
    auto gains = parse_region_gains(reader.read(p).gains);
    check_region_gains(gains);
    return gains;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    throw std::invalid_argument(what.rfind("param 'gains'", 0) == 0 ? what : "param 'gains': " + what);
  }
}

// Whether any of the gains changes anything (a gain of 1 does not).
inline bool any_region_gain(const std::vector<std::pair<std::string, double>>& gains) {
  for (const auto& [name, g] : gains)
    if (g != 1) return true;
  return false;
}

}  // namespace furrow
