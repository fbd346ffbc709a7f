// Every heap allocation of the test program that links allocation_counter.cpp, counted, for the
// tests that one evaluation or one integration step allocates nothing (Drake's allocation guard).
#pragma once

namespace maggi::test {
long allocation_count();
}
