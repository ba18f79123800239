// (being written)
#include "formats_internal.hpp"

namespace kme::detail {

void register_bhuman_mof(MotionFormatRegistry& /*registry*/) {}

}  // namespace kme::detail
