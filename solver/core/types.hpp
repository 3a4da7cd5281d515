// Basic index and small fixed-size types shared by every part of the solver.
#pragma once
#include <array>
#include <cstdint>

namespace tamale {

using Index = std::int32_t;  ///< node / element index; meshes stay far below 2^31 entities

using Vec3 = std::array<double, 3>;

}  // namespace tamale
