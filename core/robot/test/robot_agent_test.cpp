#include "core/robot/robot_agent.h"

#include <gtest/gtest.h>

TEST(RobotAgentTest, Placeholder) { SUCCEED(); }
