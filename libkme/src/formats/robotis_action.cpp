// (being written)
#include "formats_internal.hpp"

namespace kme::detail {

void register_robotis_action(MotionFormatRegistry& /*registry*/) {}

}  // namespace kme::detail
