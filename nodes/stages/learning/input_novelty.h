#pragma once
// How far a WEN input lies from what the network was trained on (the
// paper's limitation 3: a face or an expression outside the training set
// gets poor wrinkles, silently). Each part of the input is scored on its
// own, in the WEN's standardised units, so that a warning can say which:
//   identity   RMS of its standardised components (training faces ~1; a
//              face 3 SD out on every component ~3), with the components
//              furthest out;
//   expression distance to the nearest training expression (an expression
//              combination never captured is far from every one), relative
//              to how far training expressions lie from their nearest others;
//   age        years outside the trained range.
// Plain Eigen; the learning's node adapters store it with the WEN.
//
//   NoveltyModel m = fit_novelty(features, k_id, has_age, mean, sd);
//   Novelty n = score_novelty(m, feature);   // n.unusual, n.why
#include <Eigen/Dense>
#include <string>

namespace furrow {

struct NoveltyModel {
  int identity_count = 0, expression_count = 0;
  bool has_age = false;
  Eigen::VectorXf mean, sd;     // the WEN's standardisation
  Eigen::MatrixXf expressions;  // training expressions, standardised (at most kNoveltyReference rows)
  double identity_limit = 0;    // RMS z above which an identity is unusual
  double expression_limit = 0;  // nearest-expression distance above which an expression is unusual
  double age_min = 0, age_max = 0;
  double age_margin = 5;        // years beyond the trained range before an age is unusual
  bool empty() const { return identity_count == 0 && expression_count == 0; }
};

constexpr int kNoveltyReference = 2000;

// features: N × (k_id [+ 1 age] + k_exp), unstandardised, the WEN's training
// rows; mean and sd its standardisation. Limits: 1.5 × the largest training
// identity score; 1.5 × the 99.5th percentile of the training expressions'
// distances to their nearest other one (a distance of 0 between repeated
// frames counts too).
NoveltyModel fit_novelty(const Eigen::MatrixXf& features, int identity_count, bool has_age, const Eigen::VectorXf& mean,
                         const Eigen::VectorXf& sd);

// Calibrated on held-out frames of the same kind as the training (the test
// split): each limit widens, where it must, to `margin` × the
// (1 − false_warning_rate) quantile of those frames' scores, so that at most
// that share of them warns; never narrower than the training's own limit.
// Returns the share of `features` that warned before. Throws
// std::invalid_argument for rows of another width.
double calibrate_novelty(NoveltyModel& model, const Eigen::MatrixXf& features, double false_warning_rate = 0.01,
                         double margin = 1.1);

struct Novelty {
  double identity = 0;    // RMS z
  double expression = 0;  // nearest-expression distance over expression_limit (1: at the limit)
  double age_outside = 0; // years outside the trained range
  double score = 0;       // the largest of identity/limit, expression, age_outside/margin: above 1 is unusual
  bool unusual = false;
  std::string why;        // what is unusual and how far, or empty
};

Novelty score_novelty(const NoveltyModel& model, const Eigen::VectorXf& feature);

}  // namespace furrow
