#pragma once
// A weight track (arkit_csv.h) as a face model's expression weights: each
// track name drives the model's expression of that name, or where the model
// splits it by side (ICT's browInnerUp_L and _R for ARKit's one BrowInnerUp)
// both halves; a track split by side drives a model's one unsplit
// expression with the mean of its halves; the model's other expressions stay 0.
//
//   std::vector<std::string> unused;
//   Eigen::MatrixXd w = track_to_expressions(track, model.expression_names, unused);  // frames × model expressions
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "nodes/stages/performance/arkit_csv.h"

namespace furrow {

// `unused`: the track names that move (a weight above zero somewhere) and
// that the model has no expression for.
Eigen::MatrixXd track_to_expressions(const WeightTrack& track, const std::vector<std::string>& expression_names,
                                     std::vector<std::string>& unused);

}  // namespace furrow
