// (being written)
#include "formats_internal.hpp"

namespace kme::detail {

void register_choregraphe(MotionFormatRegistry& /*registry*/) {}

}  // namespace kme::detail
