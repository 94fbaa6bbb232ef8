// The primitive solids the simulated world is built from, and where a LiDAR
// ray first meets each of them.
//
// Shapes are surfaces, not volumes: a ray meets a shape where it crosses the
// surface, so a ray that starts inside a shape hits it where it leaves. That
// is what a sensor enclosed by an object would measure.
#ifndef UAVTRACK_SIM_SHAPES_H_
#define UAVTRACK_SIM_SHAPES_H_

#include <memory>
#include <optional>
#include <variant>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace uavtrack::sim {

// The half-line origin + t * direction, t >= 0. The direction must have unit
// length: every intersection below returns t as a distance in metres, and the
// sphere and bounding-sphere tests are only right for a unit direction.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

// Reflectivity in [0, 1] is the surface's diffuse reflectance: it decides how
// far away the sensor still gets a return from it and the return's intensity.

// The ground: the plane z = height, unbounded in x and y.
struct HorizontalPlane {
  double height = 0.0;
  double reflectivity = 0.2;
};

// A box with half-extents along its own axes; `rotation` (unit) turns the
// box's axes into the axes of the frame it is placed in: a point p_box of the
// box lies at center + rotation * p_box.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.5);
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  double reflectivity = 0.2;
};

// A closed cylinder, side and both flat caps: poles and trunks when long, rotor
// disks when flat. The axis (unit length) may point anywhere.
struct Cylinder {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double radius = 0.5;
  double half_length = 0.5;
  double reflectivity = 0.2;
};

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.5;
  double reflectivity = 0.2;
};

// A tree crown's foliage: many small leaf clumps (foliage.h), shared by
// every copy of the shape, so copying a scene's shapes stays cheap. A ray
// tests the clumps only when it meets their bounding sphere (BoundsOf), and
// then only those along its way.
class LeafClumps;
struct Foliage {
  std::shared_ptr<const LeafClumps> clumps;  // never null in a valid shape
  double reflectivity = 0.15;
};

using Shape = std::variant<HorizontalPlane, Box, Cylinder, Sphere, Foliage>;

// The intersections below take a shape as valid (shape_validation.h: finite,
// positive sizes, unit rotation and axis); Scene::Create checks and
// normalises every shape.

// The smallest t in (t_min, t_max) at which the ray crosses the shape's
// surface, or nothing. A ray that only touches the surface (tangent to a
// sphere or cylinder) counts as a hit.
std::optional<double> Intersect(const Ray& ray, const HorizontalPlane& plane,
                                double t_min, double t_max);
std::optional<double> Intersect(const Ray& ray, const Box& box, double t_min,
                                double t_max);
std::optional<double> Intersect(const Ray& ray, const Cylinder& cylinder,
                                double t_min, double t_max);
std::optional<double> Intersect(const Ray& ray, const Sphere& sphere,
                                double t_min, double t_max);
// The nearest clump crossed.
std::optional<double> Intersect(const Ray& ray, const Foliage& foliage,
                                double t_min, double t_max);
std::optional<double> Intersect(const Ray& ray, const Shape& shape,
                                double t_min, double t_max);

double Reflectivity(const Shape& shape);

// A sphere that encloses a shape: the cheap test that lets a ray skip objects
// it cannot reach.
struct BoundingSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// Nothing for the unbounded plane (and for a Foliage without clumps, which
// ValidateShape refuses).
std::optional<BoundingSphere> BoundsOf(const Shape& shape);

// False only when the ray certainly misses the sphere for every t in
// (t_min, t_max); true means "test the shape inside".
bool MayIntersect(const Ray& ray, const BoundingSphere& bounds, double t_min,
                  double t_max);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SHAPES_H_
