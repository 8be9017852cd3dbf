#pragma once
// Counts every allocation made through operator new (plain and nothrow) in the test binary, so
// that a test can check that a step allocates nothing:
//   const long before = nefsim::test::allocations();  step();  EXPECT_EQ(allocations(), before);

namespace nefsim::test {
long allocations();
}
