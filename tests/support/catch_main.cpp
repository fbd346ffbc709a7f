#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "driver/pipeline.hpp"

int main(int argc, char** argv) {
  // The printer tests compare exact strings, whose term order must not depend on the address layout.
  maggi::ensure_reproducible_term_order(argc, argv);
  return Catch::Session().run(argc, argv);
}
