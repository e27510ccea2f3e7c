#include "nodes/registration/unit_ratio.h"

#include <cmath>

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

}  // namespace furrow
