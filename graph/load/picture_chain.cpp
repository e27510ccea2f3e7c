#include "graph/load/picture_chain.h"

#include <fmt/format.h>

#include "graph/api/picture_makers.h"
#include "graph/api/registry.h"

namespace furrow {
namespace {

// The maker's node type and its ports for a value of `value_type`; false
// (with `why`) where the type is unknown or takes no such value.
bool step_for(const PictureMaker& m, const std::string& value_type, bool per_frame, PictureStep& step, std::string& why) {
  step.type = Registry::global().find_node(m.node_type);
  if (!step.type) {
    why = fmt::format("its picture maker '{}' is not a node type", m.node_type);
    return false;
  }
  const NodeSpec& spec = step.type->spec;
  for (const auto& in : spec.inputs())
    if (type_accepts(in.type, value_type)) {
      step.value_port = in.name;
      break;
    }
  if (step.value_port.empty() || spec.outputs().empty()) {
    why = fmt::format("its picture maker '{}' takes no {} or gives nothing", m.node_type, value_type);
    return false;
  }
  step.out_port = spec.outputs()[0].name;
  step.per_frame = per_frame;
  return true;
}

}  // namespace

std::vector<PictureStep> picture_chain(const std::string& type, std::string& why) {
  std::vector<PictureStep> steps;
  std::string t = type;
  // Each step makes a picture of what the one before made; a maker's output
  // is never its input, so a few steps end (the guard stops a plugin that
  // registers a loop).
  for (int guard = 0; guard < 8; ++guard) {
    const std::string elem = seq_elem_type(t);
    const PictureMaker* whole = elem.empty() ? nullptr : find_picture_maker(elem, true);
    const PictureMaker* each = find_picture_maker(elem.empty() ? t : elem, false);
    const PictureMaker* m = whole ? whole : each;
    if (!m) break;
    PictureStep step;
    const bool per_frame = !whole && !elem.empty();
    if (!step_for(*m, whole || elem.empty() ? t : elem, per_frame, step, why)) return {};
    const std::string made = step.type->spec.outputs()[0].type;
    t = per_frame ? seq_type(made) : made;
    steps.push_back(std::move(step));
  }
  if (steps.empty()) why = fmt::format("no node type draws a value of type {} (FURROW_PICTURE_MAKER registers what draws one)", type);
  return steps;
}

}  // namespace furrow
