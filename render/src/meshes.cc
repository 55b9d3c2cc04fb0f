#include "meshes.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <Eigen/Geometry>

#include "radcam/core/random.h"

namespace radcam::render {
namespace {

using Eigen::Vector3f;

constexpr double kDegToRad = M_PI / 180.0;

// Appends flat-shaded primitives in a local frame (x forward, y left, z up) placed in the world.
class Builder {
 public:
  Builder(Mesh* mesh, const Eigen::Matrix3f& rotation, const Vector3f& translation,
          std::uint32_t id)
      : mesh_(mesh), rotation_(rotation), translation_(translation), id_(id) {}

  // A planar quad a b c d (any winding); `outward` picks the normal's side.
  // NOLINTNEXTLINE(readability-function-size): allowlisted
  void Quad(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& d,
            const Vector3f& outward, const Vector3f& colour, Material m,
            const float* uv = nullptr) {
    Vector3f n = (b - a).cross(c - a);
    if (n.squaredNorm() < 1e-20f) n = (c - a).cross(d - a);
    if (n.dot(outward) < 0) n = -n;
    n.normalize();
    const Vector3f* p[4] = {&a, &b, &c, &d};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    for (int k : order) Emit(*p[k], n, colour, m, uv ? uv + 2 * k : nullptr);
  }

  // A hexahedron from a bottom rectangle at z0 (x in [bx0, bx1], |y| <= bw) and a top rectangle
  // at z1 (x in [tx0, tx1], |y| <= tw). Faces: 0 front (+x), 1 back (-x), 2 left (+y), 3 right
  // (-y), 4 top, 5 bottom.
  // NOLINTNEXTLINE(readability-function-size): allowlisted
  void Frustum(float z0, float z1, float bx0, float bx1, float bw, float tx0, float tx1, float tw,
               const Vector3f colour[6], const Material material[6], bool bottom = false) {
    const Vector3f b00(bx0, -bw, z0), b10(bx1, -bw, z0), b11(bx1, bw, z0), b01(bx0, bw, z0);
    const Vector3f t00(tx0, -tw, z1), t10(tx1, -tw, z1), t11(tx1, tw, z1), t01(tx0, tw, z1);
    Quad(b10, b11, t11, t10, {1, 0, 0}, colour[0], material[0]);
    Quad(b00, b01, t01, t00, {-1, 0, 0}, colour[1], material[1]);
    Quad(b01, b11, t11, t01, {0, 1, 0}, colour[2], material[2]);
    Quad(b00, b10, t10, t00, {0, -1, 0}, colour[3], material[3]);
    Quad(t00, t10, t11, t01, {0, 0, 1}, colour[4], material[4]);
    if (bottom) Quad(b00, b10, b11, b01, {0, 0, -1}, colour[5], material[5]);
  }

  // NOLINTNEXTLINE(readability-function-size): allowlisted
  void Frustum(float z0, float z1, float bx0, float bx1, float bw, float tx0, float tx1, float tw,
               const Vector3f& colour, Material m, bool bottom = false) {
    const Vector3f c[6] = {colour, colour, colour, colour, colour, colour};
    const Material mm[6] = {m, m, m, m, m, m};
    Frustum(z0, z1, bx0, bx1, bw, tx0, tx1, tw, c, mm, bottom);
  }

  // An axis-aligned box from lo to hi.
  void Box(const Vector3f& lo, const Vector3f& hi, const Vector3f& colour, Material m,
           bool bottom = false) {
    const float hw = 0.5f * (hi.y() - lo.y()), cy = 0.5f * (hi.y() + lo.y());
    const Vector3f shift(0, cy, 0);
    offset_ += shift;
    Frustum(lo.z(), hi.z(), lo.x(), hi.x(), hw, lo.x(), hi.x(), hw, colour, m, bottom);
    offset_ -= shift;
  }

  // A wheel: a prism with `segments` sides, axis along y, centre (x, y, z), radius r, half width;
  // the outer disc only (the inner one faces the chassis), its centre shaded as a hub.
  void Wheel(float x, float y, float z, float r, float half_width, const Vector3f& colour,
             int segments = 8) {
    const Vector3f hub(0.35f, 0.35f, 0.37f);
    const float side = y >= 0 ? 1.0f : -1.0f;
    const Vector3f yo(0, y + side * half_width, 0), yi(0, y - side * half_width, 0);
    const Vector3f c(x, 0, z);
    const Vector3f out(0, side, 0);
    for (int k = 0; k < segments; ++k) {
      const float a0 = 2.0f * static_cast<float>(M_PI) * (k + 0.5f) / segments;
      const float a1 = 2.0f * static_cast<float>(M_PI) * (k + 1.5f) / segments;
      const Vector3f p0(x + r * std::cos(a0), 0, z + r * std::sin(a0));
      const Vector3f p1(x + r * std::cos(a1), 0, z + r * std::sin(a1));
      const Vector3f mid_dir = 0.5f * (p0 + p1) - c;
      Quad(p0 + yi, p1 + yi, p1 + yo, p0 + yo, mid_dir, colour, Material::kRubber);
      Vector3f n = out;
      Emit(c + yo, n, hub, Material::kRubber, nullptr);
      Emit(p0 + yo, n, colour, Material::kRubber, nullptr);
      Emit(p1 + yo, n, colour, Material::kRubber, nullptr);
    }
  }

  Mesh* mesh() { return mesh_; }

 private:
  void Emit(const Vector3f& local, const Vector3f& n, const Vector3f& colour, Material m,
            const float* uv) {
    Vertex v;
    const Vector3f p = rotation_ * (local + offset_) + translation_;
    const Vector3f nw = rotation_ * n;
    for (int i = 0; i < 3; ++i) {
      v.position[i] = p[i];
      v.normal[i] = nw[i];
      v.colour[i] = colour[i];
    }
    v.uv[0] = uv ? uv[0] : 0.0f;
    v.uv[1] = uv ? uv[1] : 0.0f;
    v.material = static_cast<float>(static_cast<int>(m));
    v.id = id_;
    mesh_->push_back(v);
  }

  Mesh* mesh_;
  Eigen::Matrix3f rotation_;
  Vector3f translation_;
  Vector3f offset_ = Vector3f::Zero();
  std::uint32_t id_;
};

Eigen::Matrix3f Yaw(double heading_deg) {
  return Eigen::AngleAxisf(static_cast<float>(heading_deg * kDegToRad), Vector3f::UnitZ())
      .toRotationMatrix();
}

const Vector3f kGlass(0.05f, 0.07f, 0.09f);
const Vector3f kTyre(0.03f, 0.03f, 0.03f);
const Vector3f kTrim(0.04f, 0.04f, 0.045f);
const Vector3f kHeadlight(1.0f, 0.95f, 0.85f);
const Vector3f kRearLight(0.9f, 0.004f, 0.002f);
const Vector3f kPlate(0.8f, 0.8f, 0.75f);

// Decals: quads a few millimetres proud of a vertical face of the box (inside the vehicle box).
// NOLINTNEXTLINE(readability-function-size): allowlisted
void FrontDecal(Builder& b, float x, float y0, float y1, float z0, float z1, const Vector3f& c,
                Material m) {
  b.Quad({x, y0, z0}, {x, y1, z0}, {x, y1, z1}, {x, y0, z1}, {1, 0, 0}, c, m);
}
// NOLINTNEXTLINE(readability-function-size): allowlisted
void BackDecal(Builder& b, float x, float y0, float y1, float z0, float z1, const Vector3f& c,
               Material m) {
  b.Quad({x, y0, z0}, {x, y1, z0}, {x, y1, z1}, {x, y0, z1}, {-1, 0, 0}, c, m);
}
// NOLINTNEXTLINE(readability-function-size): allowlisted
void SideDecals(Builder& b, float y, float x0, float x1, float z0, float z1, const Vector3f& c,
                Material m) {
  b.Quad({x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1}, {0, 1, 0}, c, m);
  b.Quad({x0, -y, z0}, {x1, -y, z0}, {x1, -y, z1}, {x0, -y, z1}, {0, -1, 0}, c, m);
}

void Lights(Builder& b, float front_x, float back_x, float hw, float z0, float z1) {
  const float e = 0.004f;
  FrontDecal(b, front_x + e, hw * 0.55f, hw * 0.9f, z0, z1, kHeadlight, Material::kLamp);
  FrontDecal(b, front_x + e, -hw * 0.9f, -hw * 0.55f, z0, z1, kHeadlight, Material::kLamp);
  BackDecal(b, back_x - e, hw * 0.6f, hw * 0.92f, z0, z1, kRearLight, Material::kLamp);
  BackDecal(b, back_x - e, -hw * 0.92f, -hw * 0.6f, z0, z1, kRearLight, Material::kLamp);
}

void Car(Builder& b, const Vehicle& v, const Vector3f& paint) {
  const float L = static_cast<float>(v.length_m), W = static_cast<float>(v.width_m);
  const float H = static_cast<float>(v.height_m);
  const float hl = L / 2, hw = W / 2;
  const int variant = static_cast<int>(v.body_variant % 3);
  const float r = std::clamp(0.21f * H, 0.22f, 0.38f);
  // Lower body: the front and rear ends tuck in a little at the top.
  const float belt = variant == 2 ? 0.58f * H : 0.52f * H;
  const float sill = 0.55f * r;
  const float e = 0.01f;  // the lower body stays inside the box's ends (decals sit on top)
  b.Frustum(sill, belt, -hl + e, hl - e, hw - 0.02f, -hl + 0.06f * L, hl - 0.07f * L, hw - 0.03f,
            paint, Material::kPaint);
  // Bumpers and sills (dark trim).
  b.Box({hl - 0.06f, -hw + 0.03f, sill}, {hl - 0.005f, hw - 0.03f, sill + 0.18f * H}, kTrim,
        Material::kRubber);
  b.Box({-hl + 0.005f, -hw + 0.03f, sill}, {-hl + 0.06f, hw - 0.03f, sill + 0.16f * H}, kTrim,
        Material::kRubber);
  // Cabin (greenhouse): glass sides, front and back, painted roof.
  float bx0 = -0.3f * L, bx1 = 0.21f * L, tx0 = -0.17f * L, tx1 = 0.07f * L;
  if (variant == 1) {  // estate / hatchback: the cabin reaches the rear
    bx0 = -hl + 0.05f * L, tx0 = -hl + 0.09f * L, tx1 = 0.08f * L;
  } else if (variant == 2) {  // SUV: tall, boxy, upright rear
    bx0 = -hl + 0.04f * L, tx0 = -hl + 0.06f * L, bx1 = 0.22f * L, tx1 = 0.1f * L;
  }
  const Vector3f cc[6] = {kGlass, kGlass, kGlass, kGlass, paint, paint};
  const Material cm[6] = {Material::kGlass, Material::kGlass, Material::kGlass,
                          Material::kGlass, Material::kPaint, Material::kPaint};
  b.Frustum(belt, H, bx0, bx1, hw - 0.07f, tx0, tx1, hw - 0.22f, cc, cm);
  // Wheels.
  const float wx = 0.33f * L, wy = hw - 0.11f, wh = 0.1f;
  for (float sx : {wx, -wx * 0.97f}) {
    for (float sy : {wy, -wy}) b.Wheel(sx, sy, r, r, wh, kTyre);
  }
  Lights(b, hl - e, -hl + e, hw, belt - 0.13f * H, belt - 0.05f * H);
  FrontDecal(b, hl - 0.0005f, -0.26f, 0.26f, sill + 0.03f, sill + 0.14f, kPlate, Material::kMatte);
  BackDecal(b, -hl + 0.0005f, -0.26f, 0.26f, sill + 0.2f, sill + 0.31f, kPlate, Material::kMatte);
}

void Van(Builder& b, const Vehicle& v, const Vector3f& paint) {
  const float L = static_cast<float>(v.length_m), W = static_cast<float>(v.width_m);
  const float H = static_cast<float>(v.height_m);
  const float hl = L / 2, hw = W / 2;
  const float r = 0.34f, sill = 0.3f, e = 0.01f;
  const float waist = 0.45f * H;
  b.Frustum(sill, waist, -hl + e, hl - e, hw - 0.01f, -hl + e, hl - 0.12f, hw - 0.01f, paint,
            Material::kPaint);
  // Upper body with a raked windscreen.
  const Vector3f cc[6] = {kGlass, paint, paint, paint, paint, paint};
  const Material cm[6] = {Material::kGlass, Material::kPaint, Material::kPaint,
                          Material::kPaint, Material::kPaint, Material::kPaint};
  b.Frustum(waist, H, -hl + e, hl - 0.12f, hw - 0.01f, -hl + e, hl - 0.95f, hw - 0.05f, cc, cm);
  // Cab side windows, rear door windows.
  SideDecals(b, hw - 0.006f, hl - 1.55f, hl - 0.55f, waist + 0.05f, waist + 0.55f * (H - waist),
             kGlass, Material::kGlass);
  BackDecal(b, -hl + e - 0.004f, -hw + 0.15f, hw - 0.15f, H - 0.75f, H - 0.25f, kGlass,
            Material::kGlass);
  b.Box({hl - 0.07f, -hw + 0.02f, sill - 0.05f}, {hl - 0.005f, hw - 0.02f, sill + 0.25f}, kTrim,
        Material::kRubber);
  const float wy = hw - 0.12f;
  for (float sx : {hl - 0.95f, -hl + 1.05f}) {
    for (float sy : {wy, -wy}) b.Wheel(sx, sy, r, r, 0.11f, kTyre);
  }
  Lights(b, hl - e, -hl + e, hw, waist - 0.22f, waist - 0.08f);
}

// A truck cab at the front of the vehicle: x from x0 to the front x1.
void TruckCab(Builder& b, float x0, float x1, float hw, float z0, float z1, const Vector3f& paint) {
  b.Box({x0, -hw, z0}, {x1, hw, z1}, paint, Material::kPaint);
  const float e = 0.005f;
  const float wz0 = z0 + 0.52f * (z1 - z0), wz1 = z1 - 0.3f;
  FrontDecal(b, x1 + e, -hw + 0.12f, hw - 0.12f, wz0, wz1, kGlass, Material::kGlass);
  SideDecals(b, hw + e, x1 - 1.1f, x1 - 0.25f, wz0, wz1 - 0.1f, kGlass, Material::kGlass);
  // Grille, bumper and headlights.
  FrontDecal(b, x1 + e, -hw + 0.4f, hw - 0.4f, z0 + 0.35f, wz0 - 0.2f, kTrim, Material::kRubber);
  FrontDecal(b, x1 + e, -hw + 0.05f, hw - 0.05f, z0, z0 + 0.3f, kTrim, Material::kRubber);
  FrontDecal(b, x1 + 2 * e, hw * 0.6f, hw * 0.92f, z0 + 0.08f, z0 + 0.22f, kHeadlight,
             Material::kLamp);
  FrontDecal(b, x1 + 2 * e, -hw * 0.92f, -hw * 0.6f, z0 + 0.08f, z0 + 0.22f, kHeadlight,
             Material::kLamp);
}

Vector3f CargoColour(std::uint32_t variant, const Vector3f& paint) {
  switch (variant % 4) {
    case 0:
      return {0.75f, 0.75f, 0.73f};  // white box
    case 1:
      return {0.45f, 0.47f, 0.5f};  // grey tarpaulin
    case 2:
      return 0.8f * paint;  // livery
    default:
      return {0.08f, 0.16f, 0.38f};  // blue
  }
}

void Truck(Builder& b, const Vehicle& v, const Vector3f& paint, bool trailer) {
  const float L = static_cast<float>(v.length_m), W = static_cast<float>(v.width_m);
  const float H = static_cast<float>(v.height_m);
  const float hl = L / 2, hw = W / 2;
  const float r = 0.5f, e = 0.01f;
  const float cab_len = 2.2f;
  const float cab_top = std::min(H, 3.2f);
  TruckCab(b, hl - cab_len, hl - e, hw - 0.02f, 0.55f, cab_top, paint);
  const Vector3f cargo = CargoColour(v.body_variant, paint);
  const float box_front = trailer ? hl - cab_len - 0.7f : hl - cab_len - 0.15f;
  const float box_floor = trailer ? 1.15f : 1.0f;
  b.Box({-hl + e, -hw, box_floor}, {box_front, hw, H}, cargo,
        v.body_variant % 4 == 1 ? Material::kMatte : Material::kPaint);
  // Chassis, side guards, wheels.
  b.Box({-hl + 0.3f, -hw + 0.35f, 0.55f}, {hl - 0.3f, hw - 0.35f, box_floor}, kTrim,
        Material::kRubber);
  SideDecals(b, hw - 0.08f, -hl + 1.5f, box_front - 0.8f, 0.5f, box_floor - 0.05f, kTrim,
             Material::kRubber);
  std::vector<float> axles = {hl - 1.3f};
  if (trailer) {
    axles.push_back(hl - 4.3f);
    for (float k : {1.3f, 2.6f, 3.9f}) axles.push_back(-hl + k);
  } else {
    axles.push_back(-hl + 1.8f);
    if (L > 9.5f) axles.push_back(-hl + 3.1f);
  }
  const float wy = hw - 0.2f;
  for (float sx : axles) {
    for (float sy : {wy, -wy}) b.Wheel(sx, sy, r, r, 0.18f, kTyre);
  }
  BackDecal(b, -hl + e - 0.004f, hw * 0.55f, hw * 0.9f, box_floor - 0.35f, box_floor - 0.2f,
            kRearLight, Material::kLamp);
  BackDecal(b, -hl + e - 0.004f, -hw * 0.9f, -hw * 0.55f, box_floor - 0.35f, box_floor - 0.2f,
            kRearLight, Material::kLamp);
}

void Bus(Builder& b, const Vehicle& v, const Vector3f& paint) {
  const float L = static_cast<float>(v.length_m), W = static_cast<float>(v.width_m);
  const float H = static_cast<float>(v.height_m);
  const float hl = L / 2, hw = W / 2;
  const float r = 0.5f, e = 0.01f, floor = 0.35f;
  const Vector3f cc[6] = {paint, paint, paint, paint, Vector3f(0.7f, 0.7f, 0.7f), paint};
  const Material cm[6] = {Material::kPaint, Material::kPaint, Material::kPaint,
                          Material::kPaint, Material::kPaint, Material::kPaint};
  b.Frustum(floor, H, -hl + e, hl - e, hw - 0.01f, -hl + 0.05f, hl - 0.12f, hw - 0.04f, cc, cm);
  // Windows along both sides, windscreen, rear window, destination display.
  const float wz0 = floor + 0.42f * (H - floor), wz1 = H - 0.35f;
  const float side_y = hw - 0.01f - 0.03f * (wz0 - floor) / (H - floor) + 0.005f;
  SideDecals(b, side_y, -hl + 0.6f, hl - 1.0f, wz0, wz1, kGlass, Material::kGlass);
  // The windscreen on the raked front face: x(t) = hl - e - 0.11 t, t = (z - floor) / (H - floor).
  const float t0 = 0.35f, t1 = (H - 0.4f - floor) / (H - floor);
  const float zs0 = floor + t0 * (H - floor), zs1 = H - 0.4f;
  const float xs0 = hl - e - 0.11f * t0 + 0.005f, xs1 = hl - e - 0.11f * t1 + 0.005f;
  b.Quad({xs0, -hw + 0.15f, zs0}, {xs0, hw - 0.15f, zs0}, {xs1, hw - 0.15f, zs1},
         {xs1, -hw + 0.15f, zs1}, {1, 0, 0.1f}, kGlass, Material::kGlass);
  BackDecal(b, -hl + e - 0.003f, -hw + 0.25f, hw - 0.25f, wz0 + 0.2f, wz1, kGlass,
            Material::kGlass);
  b.Box({hl - 0.08f, -hw + 0.02f, floor}, {hl - 0.005f, hw - 0.02f, floor + 0.3f}, kTrim,
        Material::kRubber);
  const float wy = hw - 0.2f;
  std::vector<float> axles = {hl - 2.6f, -hl + 3.0f};
  if (L > 13.0f) axles.push_back(-hl + 4.4f);
  for (float sx : axles) {
    for (float sy : {wy, -wy}) b.Wheel(sx, sy, r, r, 0.15f, kTyre);
  }
  Lights(b, hl - e, -hl + e, hw, floor + 0.1f, floor + 0.28f);
}

// Guardrail along the road at lateral offset `lateral`, rails on the side(s) facing traffic.
void Guardrail(const RoadGeometry& road, double lateral, bool rail_left, bool rail_right,
               Mesh* rails, Mesh* posts) {
  Builder b(rails, Eigen::Matrix3f::Identity(), Vector3f::Zero(), 0);
  const Vector3f steel(0.55f, 0.57f, 0.6f), post(0.42f, 0.43f, 0.45f);
  const std::vector<double> s = road.SampleStations(4.0);
  auto at = [&](double st, double lat, float z) {
    const Eigen::Vector2d p = road.PointAt(st, lat);
    return Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), z);
  };
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    for (int side = 0; side < 2; ++side) {
      if ((side == 0 && !rail_left) || (side == 1 && !rail_right)) continue;
      const double off = lateral + (side == 0 ? 0.2 : -0.2);
      const double sign = side == 0 ? 1.0 : -1.0;
      // W-beam: a vertical face on the traffic side, a thin top.
      const float z0 = 0.45f, z1 = 0.75f;
      const Vector3f a = at(s[i], off, z0), b0 = at(s[i + 1], off, z0);
      const Vector3f c = at(s[i + 1], off, z1), d = at(s[i], off, z1);
      const Eigen::Vector2d n2 = road.PointAt(s[i], off + sign) - road.PointAt(s[i], off);
      const Vector3f out(static_cast<float>(n2.x()), static_cast<float>(n2.y()), 0);
      b.Quad(a, b0, c, d, out, steel, Material::kMetal);
      b.Quad(a, b0, c, d, -out, steel, Material::kMetal);
      const Vector3f a2 = at(s[i], off - 0.1 * sign, z1), b2 = at(s[i + 1], off - 0.1 * sign, z1);
      b.Quad(d, c, b2, a2, {0, 0, 1}, steel, Material::kMetal);
    }
    // Posts.
    const Vector3f base = at(s[i], lateral, 0);
    const Eigen::Matrix3f rot = Yaw(road.HeadingDegAt(s[i]));
    Builder pb(posts, rot, base, 0);
    pb.Box({-0.05f, -0.08f, 0}, {0.05f, 0.08f, 0.72f}, post, Material::kConcrete);
  }
}

void Gantry(const RoadGeometry& road, double station, Mesh* mesh) {
  const Eigen::Vector2d p = road.PointAt(station, 0.0);
  const Eigen::Matrix3f rot = Yaw(road.HeadingDegAt(station));
  Builder b(mesh, rot, Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), 0), 0);
  const Vector3f steel(0.5f, 0.52f, 0.55f);
  const double verge_f = road.VergeOuterEdgeOffset(Carriageway::kForward);
  const double verge_b = road.VergeOuterEdgeOffset(Carriageway::kBackward);
  const float yl = static_cast<float>(std::max(verge_f, verge_b)) + 0.8f;
  const float yr = static_cast<float>(std::min(verge_f, verge_b)) - 0.8f;
  for (float y : {yl, yr}) {
    b.Box({-0.35f, y - 0.35f, 0}, {0.35f, y + 0.35f, 7.6f}, steel, Material::kConcrete);
  }
  // Truss: two chords and a deck.
  b.Box({-0.6f, yr, 6.6f}, {0.6f, yl, 6.8f}, steel, Material::kConcrete, true);
  b.Box({-0.6f, yr, 7.4f}, {0.6f, yl, 7.6f}, steel, Material::kConcrete, true);
  b.Box({-0.08f, yr, 6.8f}, {0.08f, yl, 7.4f}, steel, Material::kConcrete, true);
  // Blue direction signs over each carriageway, facing its oncoming traffic.
  const Vector3f blue(0.02f, 0.1f, 0.35f), white(0.85f, 0.85f, 0.85f);
  for (int c = 0; c < 2; ++c) {
    const Carriageway cw = c == 0 ? Carriageway::kForward : Carriageway::kBackward;
    const float face = c == 0 ? -0.7f : 0.7f;  // forward traffic comes from -x
    const float inner = static_cast<float>(road.LanesInnerEdgeOffset(cw));
    const float outer = static_cast<float>(road.LanesOuterEdgeOffset(cw));
    const int signs = 2;
    for (int k = 0; k < signs; ++k) {
      const float y0 = inner + (outer - inner) * (k + 0.1f) / signs;
      const float y1 = inner + (outer - inner) * (k + 0.9f) / signs;
      const float lo = std::min(y0, y1), hi = std::max(y0, y1);
      const float x0 = std::min(face, face + (c == 0 ? -0.06f : 0.06f));
      b.Box({x0, lo, 5.9f}, {x0 + 0.06f, hi, 8.6f}, white, Material::kMatte);
      const float xd = c == 0 ? x0 - 0.005f : x0 + 0.065f;
      b.Quad({xd, lo + 0.1f, 6.0f}, {xd, hi - 0.1f, 6.0f}, {xd, hi - 0.1f, 8.5f},
             {xd, lo + 0.1f, 8.5f}, {c == 0 ? -1.0f : 1.0f, 0, 0}, blue, Material::kMatte);
    }
  }
}

// A deciduous tree: a trunk and a rounded crown (an eight-sided spheroid of three rings).
void Tree(Builder& b, float height, float crown_radius, const Vector3f& leaf) {
  const Vector3f bark(0.18f, 0.12f, 0.08f);
  b.Box({-0.15f, -0.15f, 0}, {0.15f, 0.15f, 0.45f * height}, bark, Material::kConcrete);
  const float zc = height - crown_radius * 1.1f;
  const int sides = 7;
  const float ring_z[5] = {zc - 1.1f * crown_radius, zc - 0.55f * crown_radius,
                           zc + 0.1f * crown_radius, zc + 0.7f * crown_radius, height};
  const float ring_r[5] = {0.0f, 0.85f * crown_radius, crown_radius, 0.7f * crown_radius, 0.0f};
  const Vector3f centre(0, 0, zc);
  for (int ring = 0; ring < 4; ++ring) {
    for (int k = 0; k < sides; ++k) {
      const float a0 = 2.0f * static_cast<float>(M_PI) * k / sides;
      const float a1 = 2.0f * static_cast<float>(M_PI) * (k + 1) / sides;
      auto at = [&](int r, float a) {
        return Vector3f(ring_r[r] * std::cos(a), ring_r[r] * std::sin(a), ring_z[r]);
      };
      const Vector3f p00 = at(ring, a0), p01 = at(ring, a1), p10 = at(ring + 1, a0),
                     p11 = at(ring + 1, a1);
      const Vector3f out = 0.25f * (p00 + p01 + p10 + p11) - centre;
      b.Quad(p00, p01, p11, p10, out, leaf * (0.85f + 0.1f * ring), Material::kFoliage);
    }
  }
}

// A street light, a sign post or a building, in its own frame (x along its heading, y left).
void Roadside(const RoadsideObject& o, Mesh* mesh) {
  const Eigen::Vector2d& c = o.centre_m;
  Builder b(mesh, Yaw(o.heading_deg),
            Vector3f(static_cast<float>(c.x()), static_cast<float>(c.y()), 0.0f), 0);
  const float hl = static_cast<float>(0.5 * o.length_m), hw = static_cast<float>(0.5 * o.width_m);
  const float h = static_cast<float>(o.height_m), side = static_cast<float>(o.road_side);
  const Vector3f colour = o.colour_rgb;
  switch (o.kind) {
    case RoadsideKind::kPole: {
      b.Box({-hl, -hw, 0}, {hl, hw, h}, colour, Material::kConcrete);
      // The arm reaches over the verge towards the road, the lamp at its end.
      const float y0 = std::min(0.0f, side * 1.8f), y1 = std::max(0.0f, side * 1.8f);
      b.Box({-0.06f, y0, h - 0.12f}, {0.06f, y1, h}, colour, Material::kConcrete, true);
      const float ly = side * 1.8f;
      b.Box({-0.25f, ly - 0.15f, h - 0.22f}, {0.25f, ly + 0.15f, h - 0.1f}, {0.9f, 0.88f, 0.8f},
            Material::kLamp, true);
      return;
    }
    case RoadsideKind::kSign: {
      b.Box({-0.04f, -0.04f, 0}, {0.04f, 0.04f, h - 0.3f}, {0.4f, 0.4f, 0.42f},
            Material::kConcrete);
      b.Box({-hl, -hw, h - 0.9f}, {hl, hw, h}, colour, Material::kMatte, true);
      return;
    }
    case RoadsideKind::kBuilding: {
      b.Box({-hl, -hw, 0}, {hl, hw, h}, colour, Material::kMatte);
      // Windows on the facade that faces the road, one storey every 3 m.
      const float y = side * (hw + 0.02f);
      const Vector3f glass(0.05f, 0.06f, 0.08f);
      const int columns = std::max(1, static_cast<int>((2 * hl - 1.0f) / 3.0f));
      const float pitch = 2 * hl / static_cast<float>(columns);
      for (float z = 1.0f; z + 1.6f < h - 0.5f; z += 3.0f) {
        for (int k = 0; k < columns; ++k) {
          const float x0 = -hl + pitch * (static_cast<float>(k) + 0.5f) - 0.7f;
          b.Quad({x0, y, z}, {x0 + 1.4f, y, z}, {x0 + 1.4f, y, z + 1.6f}, {x0, y, z + 1.6f},
                 {0, side, 0}, glass, Material::kGlass);
        }
      }
      return;
    }
  }
}

// Sorts the triangles of `part` into stretches of batch_length_m (by the station of their
// centroid) and appends them to the scene as batches.
void AppendBatches(const RoadGeometry& road, const Mesh& part, double batch_length_m,
                   float detail_size_m, bool caster, Material shading, StaticScene* scene) {
  if (part.empty()) return;
  const int n_buckets =
      std::max(1, static_cast<int>(std::ceil(road.length_m() / batch_length_m)) + 2);
  std::vector<std::vector<std::size_t>> buckets(n_buckets);
  for (std::size_t t = 0; t + 2 < part.size(); t += 3) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k)
      c += Eigen::Vector2d(part[t + k].position[0], part[t + k].position[1]);
    const double s = road.StationAndOffset(c / 3.0).first;
    const int b =
        std::clamp(static_cast<int>(std::floor(s / batch_length_m)) + 1, 0, n_buckets - 1);
    buckets[b].push_back(t);
  }
  for (const auto& bucket : buckets) {
    if (bucket.empty()) continue;
    StaticBatch batch;
    batch.first = scene->mesh.size();
    batch.lo = Vector3f::Constant(1e30f);
    batch.hi = Vector3f::Constant(-1e30f);
    for (std::size_t t : bucket) {
      for (int k = 0; k < 3; ++k) {
        const Vertex& v = part[t + k];
        scene->mesh.push_back(v);
        const Vector3f p(v.position[0], v.position[1], v.position[2]);
        batch.lo = batch.lo.cwiseMin(p);
        batch.hi = batch.hi.cwiseMax(p);
      }
    }
    batch.count = scene->mesh.size() - batch.first;
    batch.detail_size_m = detail_size_m;
    batch.shadow_caster = caster;
    batch.shading = shading;
    scene->batches.push_back(batch);
  }
}

}  // namespace

CrossSection CrossSectionOf(const RoadGeometry& road) {
  CrossSection x{};
  for (int c = 0; c < 2; ++c) {
    const Carriageway cw = c == 0 ? Carriageway::kForward : Carriageway::kBackward;
    x.lanes_inner[c] = static_cast<float>(std::abs(road.LanesInnerEdgeOffset(cw)));
    x.lanes_outer[c] = static_cast<float>(std::abs(road.LanesOuterEdgeOffset(cw)));
    x.shoulder_outer[c] = static_cast<float>(std::abs(road.ShoulderOuterEdgeOffset(cw)));
    x.verge_outer[c] = static_cast<float>(std::abs(road.VergeOuterEdgeOffset(cw)));
  }
  x.lanes_per_direction = road.spec().lanes_per_direction;
  x.median_half_width = static_cast<float>(road.spec().median_width_m / 2);
  return x;
}

StaticScene BuildStaticScene(const RoadGeometry& road, const RenderOptions& options,
                             const std::vector<RoadsideObject>& roadside, double batch_length_m) {
  Mesh mesh, terrain, rails, posts, casters;
  Builder world(&mesh, Eigen::Matrix3f::Identity(), Vector3f::Zero(), 0);
  Builder ground(&terrain, Eigen::Matrix3f::Identity(), Vector3f::Zero(), 0);
  // Road ribbon: a strip for every line of the cross-section, so each lies on a vertex column.
  std::vector<double> lat;
  for (Carriageway c : {Carriageway::kForward, Carriageway::kBackward}) {
    lat.push_back(road.VergeOuterEdgeOffset(c));
    lat.push_back(road.ShoulderOuterEdgeOffset(c));
    lat.push_back(road.LanesOuterEdgeOffset(c));
    lat.push_back(road.LanesInnerEdgeOffset(c));
    for (int k = 1; k < road.spec().lanes_per_direction; ++k) {
      lat.push_back(0.5 * (road.LaneCentreOffset(c, k - 1) + road.LaneCentreOffset(c, k)));
    }
  }
  lat.push_back(-road.spec().median_width_m / 2);
  lat.push_back(road.spec().median_width_m / 2);
  std::sort(lat.begin(), lat.end());
  lat.erase(std::unique(lat.begin(), lat.end(),
                        [](double a, double b) { return std::abs(a - b) < 1e-6; }),
            lat.end());
  const std::vector<double> s = road.SampleStations(5.0);
  auto at = [&](double st, double l) {
    const Eigen::Vector2d p = road.PointAt(st, l);
    return Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
  };
  for (std::size_t i = 0; i + 1 < s.size(); ++i) {
    for (std::size_t j = 0; j + 1 < lat.size(); ++j) {
      const float uv[8] = {static_cast<float>(s[i]),     static_cast<float>(lat[j]),
                           static_cast<float>(s[i + 1]), static_cast<float>(lat[j]),
                           static_cast<float>(s[i + 1]), static_cast<float>(lat[j + 1]),
                           static_cast<float>(s[i]),     static_cast<float>(lat[j + 1])};
      world.Quad(at(s[i], lat[j]), at(s[i + 1], lat[j]), at(s[i + 1], lat[j + 1]),
                 at(s[i], lat[j + 1]), {0, 0, 1}, {0.1f, 0.1f, 0.1f}, Material::kRoad, uv);
    }
  }
  // Terrain: a flat plane a few centimetres below the road, well beyond the road's ends.
  Eigen::Vector2d lo(1e30, 1e30), hi(-1e30, -1e30);
  for (double st : s) {
    for (double l : {lat.front(), lat.back()}) {
      const Eigen::Vector2d p = road.PointAt(st, l);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double margin = 3000.0;
  const int cells = 24;
  for (int i = 0; i < cells; ++i) {
    for (int j = 0; j < cells; ++j) {
      const double x0 = lo.x() - margin + (hi.x() - lo.x() + 2 * margin) * i / cells;
      const double x1 = lo.x() - margin + (hi.x() - lo.x() + 2 * margin) * (i + 1) / cells;
      const double y0 = lo.y() - margin + (hi.y() - lo.y() + 2 * margin) * j / cells;
      const double y1 = lo.y() - margin + (hi.y() - lo.y() + 2 * margin) * (j + 1) / cells;
      const float z = -0.04f;
      const float uv[8] = {float(x0), float(y0), float(x1), float(y0),
                           float(x1), float(y1), float(x0), float(y1)};
      ground.Quad({float(x0), float(y0), z}, {float(x1), float(y0), z}, {float(x1), float(y1), z},
                  {float(x0), float(y1), z}, {0, 0, 1}, {0.1f, 0.1f, 0.1f}, Material::kTerrain, uv);
    }
  }
  // Barriers.
  if (road.spec().median_barrier) Guardrail(road, 0.0, true, true, &rails, &posts);
  if (road.spec().outer_barriers) {
    // Rails on the side that faces the traffic: towards the reference line.
    for (const Carriageway c : {Carriageway::kForward, Carriageway::kBackward}) {
      const double verge = road.VergeOuterEdgeOffset(c);
      Guardrail(road, verge, verge<0, verge> 0, &rails, &posts);
    }
  }
  for (double st : options.gantry_stations_m) {
    if (st >= 0 && st <= road.length_m()) Gantry(road, st, &casters);
  }
  // Trees in loose groups beyond the verges, from the scenery seed.
  if (options.trees) {
    Rng rng(Rng::DeriveSeed(options.scenery_seed, 11));
    const double half = road.spec().HalfWidthM();
    for (double st = -200.0; st < road.length_m() + 600.0;) {
      st += rng.Uniform(30.0, 150.0);
      const int group = 1 + static_cast<int>(rng.Uniform(0, 8));
      const double side = rng.Uniform01() < 0.5 ? -1.0 : 1.0;
      const double lateral = side * (half + rng.Uniform(14.0, 140.0));
      const double sc = std::clamp(st, 0.0, road.length_m());
      const Eigen::Vector2d dir(std::cos(road.HeadingDegAt(sc) * kDegToRad),
                                std::sin(road.HeadingDegAt(sc) * kDegToRad));
      const Eigen::Vector2d centre = road.PointAt(sc, lateral) + (st - sc) * dir;
      for (int k = 0; k < group; ++k) {
        const Eigen::Vector2d p =
            centre + Eigen::Vector2d(rng.Uniform(-12, 12), rng.Uniform(-12, 12));
        if (std::abs(road.StationAndOffset(p).second) < half + 4.0 && st > 0 &&
            st < road.length_m()) {
          continue;
        }
        const float h = static_cast<float>(rng.Uniform(9.0, 20.0));
        const float g = static_cast<float>(rng.Uniform(0.8, 1.2));
        const Vector3f leaf(0.05f * g, 0.12f * g, 0.035f * g);
        Builder tb(&casters, Yaw(rng.Uniform(0, 90)),
                   Vector3f(static_cast<float>(p.x()), static_cast<float>(p.y()), -0.04f), 0);
        Tree(tb, h, h * static_cast<float>(rng.Uniform(0.25, 0.35)), leaf);
      }
    }
  }
  for (const RoadsideObject& o : roadside) Roadside(o, &casters);
  StaticScene scene;
  AppendBatches(road, mesh, batch_length_m, 0.0f, false, Material::kRoad, &scene);
  AppendBatches(road, terrain, 1e12, 0.0f, false, Material::kTerrain, &scene);
  // Objects: their matte surfaces in batches of their own, drawn by a program without reflections.
  for (const auto& [part, detail_size_m, caster] :
       {std::tuple<const Mesh&, float, bool>{rails, 0.3f, false},
        {posts, 0.16f, false},
        {casters, 0.0f, true}}) {
    Mesh matte, rest;
    for (std::size_t t = 0; t + 2 < part.size(); t += 3) {
      Mesh& to =
          IsMatte(static_cast<Material>(static_cast<int>(part[t].material + 0.5f))) ? matte : rest;
      to.insert(to.end(), part.begin() + t, part.begin() + t + 3);
    }
    AppendBatches(road, rest, batch_length_m, detail_size_m, caster, Material::kPaint, &scene);
    AppendBatches(road, matte, batch_length_m, detail_size_m, caster, Material::kMatte, &scene);
  }
  return scene;
}

std::vector<Eigen::Vector3d> VehicleBoxCorners(const Vehicle& v) {
  const Eigen::Vector2d f = v.Forward() * (v.length_m / 2), l = v.Left() * (v.width_m / 2);
  std::vector<Eigen::Vector3d> out;
  for (double z : {0.0, v.height_m}) {
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(f + l), Eigen::Vector2d(f - l),
                                     Eigen::Vector2d(-f - l), Eigen::Vector2d(-f + l)}) {
      out.push_back(v.centre_m + Eigen::Vector3d(d.x(), d.y(), z));
    }
  }
  return out;
}

void AppendVehicle(const Vehicle& v, VehicleStyle style, Mesh* mesh, bool coarse) {
  const Vector3f centre = v.centre_m.cast<float>();
  Builder b(mesh, Yaw(v.heading_deg), centre, v.id);
  const Vector3f paint = v.colour_rgb.cwiseMax(0.0f).cwiseMin(1.0f);
  if (coarse && style == VehicleStyle::kDetailed) {
    const float hl = static_cast<float>(v.length_m / 2), hw = static_cast<float>(v.width_m / 2);
    const float H = static_cast<float>(v.height_m);
    const bool heavy =
        v.vehicle_class == VehicleClass::kTruck || v.vehicle_class == VehicleClass::kTruckTrailer;
    if (heavy) {  // cab and cargo box
      const float cab = std::min(2.2f, hl);
      b.Frustum(0.0f, std::min(H, 3.2f), hl - cab, hl, hw, hl - cab, hl, hw, paint,
                Material::kPaint);
      b.Frustum(0.0f, H, -hl, hl - cab, hw, -hl, hl - cab, hw, CargoColour(v.body_variant, paint),
                Material::kPaint);
    } else if (v.vehicle_class == VehicleClass::kCar) {  // body and greenhouse
      b.Frustum(0.0f, 0.52f * H, -hl, hl, hw, -hl, hl, hw, paint, Material::kPaint);
      const Vector3f cc[6] = {kGlass, kGlass, kGlass, kGlass, paint, paint};
      const Material cm[6] = {Material::kGlass, Material::kGlass, Material::kGlass,
                              Material::kGlass, Material::kPaint, Material::kPaint};
      b.Frustum(0.52f * H, H, -0.35f * hl * 2, 0.25f * hl * 2, hw * 0.9f, -0.2f * hl * 2,
                0.1f * hl * 2, hw * 0.75f, cc, cm);
    } else {
      b.Frustum(0.0f, H, -hl, hl, hw, -hl, hl, hw, paint, Material::kPaint);
    }
    return;
  }
  if (style == VehicleStyle::kBox) {
    const float hl = static_cast<float>(v.length_m / 2), hw = static_cast<float>(v.width_m / 2);
    b.Frustum(0.0f, static_cast<float>(v.height_m), -hl, hl, hw, -hl, hl, hw, paint,
              Material::kPaint, true);
    return;
  }
  switch (v.vehicle_class) {
    case VehicleClass::kCar:
      Car(b, v, paint);
      break;
    case VehicleClass::kVan:
      Van(b, v, paint);
      break;
    case VehicleClass::kTruck:
      Truck(b, v, paint, false);
      break;
    case VehicleClass::kTruckTrailer:
      Truck(b, v, paint, true);
      break;
    case VehicleClass::kBus:
      Bus(b, v, paint);
      break;
  }
}

}  // namespace radcam::render
