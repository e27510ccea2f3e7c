#include "nodes/registration/unit_ratio.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace furrow {

UnitRatio unit_ratio(double scale) {
  if (!(scale > 0) || (scale >= 0.5 && scale <= 2)) return {};
  // Units per centimetre of the units faces come in.
  static const struct { double per_cm; const char* name; } kUnits[] = {
      {10, "millimetres"}, {0.01, "metres"}, {1 / 2.54, "inches"}, {1 / 30.48, "feet"}};
  UnitRatio best{scale, ""};
  double closest = std::log(1.3);
  for (const auto& u : kUnits)
    for (bool target_side : {true, false}) {
      // The target in u where the source is in cm, or the source in u where the target is.
      const double ratio = target_side ? u.per_cm : 1 / u.per_cm;
      const double off = std::abs(std::log(scale / ratio));
      if (off >= closest) continue;
      closest = off;
      best.ratio = ratio;
      best.reading = target_side ? std::string("the target looks to be in ") + u.name + " where the source is in centimetres"
                                 : std::string("the source looks to be in ") + u.name + " where the target is in centimetres";
    }
  return best;
}

namespace {

// Units per centimetre, by the names a user states.
double per_cm(const std::string& name) {
  if (name == "mm") return 10;
  if (name == "cm") return 1;
  if (name == "m") return 0.01;
  if (name == "in") return 1 / 2.54;
  if (name == "ft") return 1 / 30.48;
  throw std::invalid_argument(fmt::format("unknown unit '{}' (one of mm, cm, m, in, ft)", name));
}

// The stated unit within a factor 1.3 of `per_centimetre`, or empty.
std::string unit_near(double per_centimetre) {
  for (const auto& u : unit_names())
    if (std::abs(std::log(per_centimetre / per_cm(u))) < std::log(1.3)) return u;
  return "";
}

}  // namespace

const std::vector<std::string>& unit_names() {
  static const std::vector<std::string> names = {"mm", "cm", "m", "in", "ft"};
  return names;
}

double stated_unit_ratio(const std::string& source_units, const std::string& target_units) {
  return per_cm(target_units) / per_cm(source_units);
}

std::string stated_units_disagree(const std::string& source_units, const std::string& target_units, double scale) {
  const double stated = stated_unit_ratio(source_units, target_units);
  if (std::abs(std::log(scale / stated)) <= std::log(2.0)) return "";
  // Either side may be the one stated wrong: what each would be, the other kept.
  std::vector<std::string> readings;
  if (const std::string t = unit_near(scale * per_cm(source_units)); !t.empty()) readings.push_back("the target in " + t);
  if (const std::string s = unit_near(per_cm(target_units) / scale); !s.empty()) readings.push_back("the source in " + s);
  return fmt::format("the target is said to be in {} and the source in {}, but the target measures {:.3g} times the source's "
                     "size where that would be {:.3g}: {}",
                     target_units, source_units, scale, stated,
                     readings.empty() ? std::string("neither looks to be in a unit furrow knows")
                                      : "it looks like " + fmt::format("{}", fmt::join(readings, " or ")));
}

}  // namespace furrow
