// kme/body/geometry.hpp - small geometric queries on posed MuJoCo geoms and 2-D polygons.
#pragma once

#include <array>
#include <vector>

#include <mujoco/mujoco.h>

namespace kme::body {

struct Point2 {
  double x = 0, y = 0;
  bool operator==(const Point2&) const = default;
};

// world z of the lowest point of geom g after kinematics (boxes, capsules, spheres, cylinders and
// meshes exactly, other shapes by their bounding sphere); never allocates
double geom_lowest_z(const mjModel* m, const mjData* d, int g);
// world z of the lowest point of every robot geom (those of the world body, a floor, aside);
// infinity when there is none; never allocates
double lowest_robot_z(const mjModel* m, const mjData* d);

// points of geom g's surface a support polygon is made of, in world coordinates: box corners,
// mesh vertices, the rims of a cylinder, the lowest point of a sphere and of each capsule end
void geom_support_points(const mjModel* m, const mjData* d, int g, std::vector<std::array<double, 3>>& out);

// convex hull, counter-clockwise, without collinear or repeated points (Andrew's monotone chain)
std::vector<Point2> convex_hull(std::vector<Point2> points);

// signed distance of p to the boundary of a convex counter-clockwise polygon: positive inside,
// negative outside; a polygon of one or two points (a point or an edge of support) has no inside:
// minus the distance to it; no points: -infinity
double signed_distance(const std::vector<Point2>& hull, Point2 p);

// the area's centroid of a convex polygon (the mean of the points when it has no area)
Point2 centroid(const std::vector<Point2>& hull);

}  // namespace kme::body
