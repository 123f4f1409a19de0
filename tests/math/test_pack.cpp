// pack4: the four values land in order, bit for bit, at any offset, and nothing around
// them changes (it only changes how the simulator's vectors reach memory).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "hrom/math/pack.hpp"

TEST_CASE("pack4 writes its four values bit for bit and nothing else", "[pack]") {
  const std::array<double, 4> v = {-0.0, std::numeric_limits<double>::quiet_NaN(), 1e-310, -3.25};
  for (int offset = 0; offset < 5; ++offset) {
    std::array<double, 12> buf;
    buf.fill(7.0);
    hrom::pack4(buf.data() + offset, v[0], v[1], v[2], v[3]);
    for (int k = 0; k < 12; ++k) {
      INFO("offset " << offset << ", entry " << k);
      if (k < offset || k >= offset + 4) {
        CHECK(buf[static_cast<std::size_t>(k)] == 7.0);
      } else {
        CHECK(std::memcmp(&buf[static_cast<std::size_t>(k)], &v[static_cast<std::size_t>(k - offset)],
                          sizeof(double)) == 0);
      }
    }
  }
}
