// Numbers as the editor shows them: fixed decimals, and never "-0.000" (a value that rounds to
// zero is shown as 0, whatever its sign: sensors and poses hover around zero).
#pragma once

#include <cmath>

#include <QString>

namespace kme::editor {

inline QString fixedText(double value, int decimals) {
  const double unit = std::pow(10.0, -decimals);
  if (std::fabs(value) < 0.5 * unit) value = 0.0;  // (also -0.0 itself)
  return QString::number(value, 'f', decimals);
}

}  // namespace kme::editor
