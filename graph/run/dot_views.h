#pragma once
// The plan drawn include by include, for a graph too big to read as one
// drawing (the demo: about 260 nodes in a dozen includes): an overview with
// the top file's own nodes and each include as one box (its node count and
// what they did), and per include a drawing of its nodes with its own
// includes as boxes, so every drawing holds a few dozen boxes at most.
//
//   std::map<std::string, std::string> views = include_views(plan, styles);
//   views[""];          // the overview (Graphviz text)
//   views["stills/"];   // include stills' nodes; stills/learn/ a box
//
// A box links to its include's drawing (URL "#graph-PREFIX"), a node to
// what its style says; a node outside the drawing that feeds it is a dashed
// box named for the include (or node) it belongs to. Where a drawing has 3
// or more nodes that only make pictures (render.*, image.*, video.encode),
// they are one box there, linked to a drawing of their own ("PREFIX~pictures").
#include <map>
#include <string>
#include <vector>

#include "graph/run/explain.h"

namespace furrow {

// One drawing per include prefix ("a/", "a/b/", ...) and "" for the top,
// and "PREFIX~pictures" for the pictures of one that has them apart.
std::map<std::string, std::string> include_views(const Plan& plan, const std::vector<DotStyle>& styles);

}  // namespace furrow
