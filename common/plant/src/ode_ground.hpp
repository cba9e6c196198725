#pragma once
// The ODE plant's ground, built from the terrain (pivot/terrain/terrain.hpp): the plane z = 0
// for a flat terrain, else a height field of the terrain's sampled grid over its extent.
// Private to the ODE plant (ODE types); tested in tests/plant/ode_ground_test.cpp.
#include <ode/ode.h>

#include <Eigen/Dense>
#include <optional>

#include "pivot/terrain/terrain.hpp"

namespace pivot {

struct GroundContact {
  Eigen::Vector3d point;   // on the ground, world [m]
  Eigen::Vector3d normal;  // out of the ground, unit
  double depth = 0;        // the geom's penetration along the normal [m]
};

class OdeGround {
 public:
  // Adds the ground's geom to `space` (which destroys it); the grid data lives here.
  OdeGround(const Terrain& terrain, dSpaceID space);
  ~OdeGround();
  OdeGround(const OdeGround&) = delete;
  OdeGround& operator=(const OdeGround&) = delete;
  // The deepest contact of `geom` with the ground, as ODE's collider reports it.
  std::optional<dContactGeom> contact(dGeomID geom) const;
  dGeomID geom() const { return geom_; }

 private:
  dGeomID geom_ = nullptr;
  dHeightfieldDataID data_ = nullptr;
};

}  // namespace pivot
