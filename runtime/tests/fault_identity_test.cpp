// same_fault: which fault texts name one fault (the loop's fault_changes and the events use it).
#include <gtest/gtest.h>

#include "kme/runtime/hardware.hpp"

namespace {

using kme::server::same_fault;

TEST(SameFault, DetailsInParenthesesDoNotMakeAnotherFault) {
  EXPECT_TRUE(same_fault("dynamixel: servo 3 (r_sho_roll) stopped answering (no reply, 10 cycles)",
                         "dynamixel: servo 3 (r_sho_roll) stopped answering (no reply, 11 cycles)"));
  EXPECT_TRUE(same_fault("lola: LHipPitch is critically hot (80 C, status 3)", "lola: LHipPitch is critically hot (81 C, status 3)"));
  EXPECT_TRUE(same_fault("", ""));
  EXPECT_TRUE(same_fault("a (b (c) d) e", "a (x) e"));
}

TEST(SameFault, AnotherServoOrAnotherProblemIsAnotherFault) {
  EXPECT_FALSE(same_fault("dynamixel: servo 3 (r_sho_roll) stopped answering (no reply, 10 cycles)",
                          "dynamixel: servo 5 (r_el) reports overheating (torque is off until a reboot)"));
  EXPECT_FALSE(same_fault("dynamixel: servo 3 (r_sho_roll) stopped answering", "dynamixel: servo 3 (r_sho_roll) reports overheating"));
  EXPECT_FALSE(same_fault("servo 3", "servo 31"));
  EXPECT_FALSE(same_fault("", "x"));
  // an unclosed parenthesis hides the rest of its text; a stray closing one counts as text
  EXPECT_TRUE(same_fault("servo 3 (open", "servo 3 (other"));
  EXPECT_FALSE(same_fault("servo 3 ) a", "servo 3 ) b"));
}

}  // namespace
