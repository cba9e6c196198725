#include "ode_ground.hpp"

#include <vector>

namespace pivot {

OdeGround::OdeGround(const Terrain& terrain, dSpaceID space) {
  if (terrain.flat()) {
    geom_ = dCreatePlane(space, 0, 0, 1, 0);
    return;
  }
  const HeightGrid g = sample_heights(terrain);
  // ODE's height field lies in its local x-z plane with the height along local y, centred on
  // the geom; sample (i, k) is data[i + k nx]. Local x is world x, local y world z, so local z
  // is world -y: row k holds world y = y_top - k dx.
  std::vector<double> data(g.z.size());
  double lowest = g.z.empty() ? 0 : g.z.front();
  for (int k = 0; k < g.ny; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const double z = g.at(i, g.ny - 1 - k);
      data[static_cast<std::size_t>(k) * g.nx + i] = z;
      lowest = std::min(lowest, z);
    }
  const double width = (g.nx - 1) * g.dx, depth = (g.ny - 1) * g.dx;
  data_ = dGeomHeightfieldDataCreate();
  dGeomHeightfieldDataBuildDouble(data_, data.data(), 1, width, depth, g.nx, g.ny, 1.0, 0.0, 1.0, 0);
  dGeomHeightfieldDataSetBounds(data_, lowest - 1.0, lowest + 1e3);
  geom_ = dCreateHeightfield(space, data_, 1);
  dGeomSetPosition(geom_, g.x0 + 0.5 * width, g.y0 + 0.5 * depth, 0);
  dMatrix3 R = {1, 0, 0,  0,   // world x = local x
                0, 0, -1, 0,   // world y = -local z
                0, 1, 0,  0};  // world z = local y
  dGeomSetRotation(geom_, R);
}

OdeGround::~OdeGround() {
  if (data_) dGeomHeightfieldDataDestroy(data_);
}

std::optional<dContactGeom> OdeGround::contact(dGeomID geom) const {
  constexpr int kMax = 8;
  dContactGeom c[kMax];
  const int n = dCollide(geom, geom_, kMax, c, sizeof(dContactGeom));
  if (n < 1) return std::nullopt;
  int deepest = 0;
  for (int k = 1; k < n; ++k)
    if (c[k].depth > c[deepest].depth) deepest = k;
  return c[deepest];
}

}  // namespace pivot
