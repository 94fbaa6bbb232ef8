#include "gtest/gtest.h"
TEST(SimPlaceholderTest, Builds) {}
