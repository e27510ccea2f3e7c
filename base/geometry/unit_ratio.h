#pragma once
// Which change of units a registration's scale shows. Two human faces
// differ in size by a fifth or so; a target ten times the source's size is
// in millimetres where the source is in centimetres, not a large person.
//
//   UnitRatio u = unit_ratio(report.scale);   // 9.4 -> ratio 10, "the target looks to be in millimetres ..."
//   epsilon *= u.ratio;                       // a threshold in the source's units, in the target's
//
// Plain C++; no engine dependency.
#include <string>
#include <vector>

namespace furrow {

struct UnitRatio {
  double ratio = 1;     // target units per source unit: 1 (same units), 10, 0.01, ... or the scale itself
  std::string reading;  // which side is in which unit, one of them taken as cm; empty for 1 or no common unit
  // Units unknown, but the scale is near inches or feet against
  // centimetres: which ("the target in inches where the source is in
  // centimetres"), to mention, not to assume.
  std::string maybe;
  bool known() const { return ratio == 1 || !reading.empty(); }
};

// 1 for scales within [0.5, 2]; else the nearest change between centimetres
// and millimetres or metres (either side in cm) within a factor 1.3 of
// `scale`; else `scale` itself with no reading. Inches and feet are 2.54 and
// 30.48 centimetres, within the spread of faces drawn at a scale of their
// own (a sculpted head 2.4 times a real one is not in inches): a scale near
// them is units unknown, with `maybe` saying which it would be.
UnitRatio unit_ratio(double scale);

// The units a user can state: mm, cm, m, in, ft.
const std::vector<std::string>& unit_names();

// Target units per source unit for stated units ("cm", "mm": 10). Throws
// std::invalid_argument for a name unit_names() lacks.
double stated_unit_ratio(const std::string& source_units, const std::string& target_units);

// Empty when a registration's measured `scale` agrees with the stated
// ratio (within 2x: people differ by a fifth or so), else why not, naming
// the units the sizes show ("the target is said to be in mm, but measures
// 0.1 times the source: it looks to be in cm").
std::string stated_units_disagree(const std::string& source_units, const std::string& target_units, double scale);

}  // namespace furrow
