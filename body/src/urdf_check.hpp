// urdf_check.hpp - a URDF vetted before MuJoCo's loader sees it (urdf_check.cpp; not installed).
#pragma once

#include <cstddef>
#include <string>

namespace kme::body::detail {

// the most joints from a URDF's root to a link that it takes
inline constexpr std::size_t max_urdf_depth = 100;

// what makes the file at path a URDF MuJoCo cannot load safely, "path: joint 'x': ..."; "" when
// it is fine, or not a URDF
std::string urdf_problem(const std::string& path);

}  // namespace kme::body::detail
