#pragma once
// The `check` param of the transfer nodes and what it does with a
// DeformationVerdict: fail (default: an implausible result is an error, a
// doubtful one a warning), warn (never an error) or off. Node adapters only.
#include <stdexcept>
#include <string>

#include "graph/api/node.h"
#include "graph/api/param_binding.h"
#include "nodes/stages/transfer/deformation_check.h"

namespace furrow {

struct CheckOption {
  std::string check = "fail";
};

inline const ParamBinding<CheckOption>& check_params() {
  static const auto b =
      ParamBinding<CheckOption>().choice("check", &CheckOption::check, {"fail", "warn", "off"},
                                         "the result against the mesh it started from (flipped triangles, bounding box, motion): fail "
                                         "stops an implausible one and warns of a doubtful one; warn only warns; off");
  return b;
}

// `what` names the result ("S_e", "frame 3's T'_{e+w}"); `hint` says what
// usually causes it.
inline void apply_verdict(ComputeContext& ctx, const DeformationVerdict& v, const std::string& what, const std::string& hint) {
  const std::string mode = check_params().read(ctx.params()).check;
  if (mode == "off" || v.message.empty()) return;
  const std::string text = what + ": " + v.message + " (" + hint + ")";
  if (v.fails && mode == "fail") throw std::runtime_error(text + "; check: warn lets it through");
  ctx.log().warn(text);
}

}  // namespace furrow
