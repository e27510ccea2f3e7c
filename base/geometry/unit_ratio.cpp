#include "base/geometry/unit_ratio.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace furrow {

namespace {

// The units faces come in: the name a user states, the one a message
// reads, and how many make a centimetre.
struct Unit {
  const char* name;
  const char* reading;
  double per_cm;
};
constexpr Unit kUnits[] = {{"mm", "millimetres", 10}, {"cm", "centimetres", 1}, {"m", "metres", 0.01},
                           {"in", "inches", 1 / 2.54}, {"ft", "feet", 1 / 30.48}};

// How far a size may be from a unit's and still read as it: people differ by a fifth or so.
const double kUnitTolerance = std::log(1.3);

double per_cm(const std::string& name) {
  for (const Unit& u : kUnits)
    if (name == u.name) return u.per_cm;
  throw std::invalid_argument(fmt::format("unknown unit '{}' (one of {})", name, fmt::join(unit_names(), ", ")));
}

// The unit within kUnitTolerance of `per_centimetre`, or empty.
std::string unit_near(double per_centimetre) {
  for (const Unit& u : kUnits)
    if (std::abs(std::log(per_centimetre / u.per_cm)) < kUnitTolerance) return u.name;
  return "";
}

}  // namespace

UnitRatio unit_ratio(double scale) {
  if (!(scale > 0) || (scale >= 0.5 && scale <= 2)) return {};
  UnitRatio best{scale, "", ""};
  double closest = kUnitTolerance;
  for (const Unit& u : kUnits) {
    if (u.per_cm == 1) continue;  // one side is taken as cm
    for (bool target_side : {true, false}) {
      // The target in u where the source is in cm, or the source in u where the target is.
      const double ratio = target_side ? u.per_cm : 1 / u.per_cm;
      const double off = std::abs(std::log(scale / ratio));
      if (off >= closest) continue;
      closest = off;
      const std::string which = std::string(target_side ? "the target" : "the source") + " in " + u.reading + " where the " +
                                (target_side ? "source" : "target") + " is in centimetres";
      // A power of ten is a change of units; 2.54 or 30.48 may be one, or a
      // face drawn at a scale of its own.
      const bool metric = std::abs(std::log10(u.per_cm) - std::round(std::log10(u.per_cm))) < 1e-9;
      best.ratio = metric ? ratio : scale;
      best.reading = metric ? std::string(target_side ? "the target" : "the source") + " looks to be in " + u.reading +
                                  " where the " + (target_side ? "source" : "target") + " is in centimetres"
                            : "";
      best.maybe = metric ? "" : which;
    }
  }
  return best;
}

const std::vector<std::string>& unit_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Unit& u : kUnits) out.push_back(u.name);
    return out;
  }();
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
                                      : fmt::format("it looks like {}", fmt::join(readings, " or ")));
}

}  // namespace furrow
