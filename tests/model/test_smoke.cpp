#include <gtest/gtest.h>
#include "biped/version.hpp"
TEST(Build, VersionIsStamped) { EXPECT_STRNE(biped::kVersion, ""); }
