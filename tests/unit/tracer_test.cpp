// The Embree tracer: hits land where geometry is, and rays spawned from hits do not
// re-hit their own surface.
#include <gtest/gtest.h>

#include "accel/tracer.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

TEST(Tracer, HitsTheFloorOfTheCornellBoxAtTheRightDistance) {
  Scene s = loadScene(test::sourcePath("scenes/cornell-box/cornell-box.json")).scene;
  Tracer tracer(s);
  Ray down{Vec3f{0.1f, 0.2f, 0.f}, Vec3f{0, 0, -1}, kInfinity};
  Hit hit;
  ASSERT_TRUE(tracer.intersect(down, hit));
  EXPECT_NEAR(hit.t, 1.28002f, 1e-5f);
  EXPECT_EQ(s.materialNames[s.triMaterial[hit.prim]], "white");
  EXPECT_NEAR(s.geometricNormal(hit.prim).z, 1.f, 1e-6f);
  // Bounded ray stops short; occlusion agrees with intersection.
  EXPECT_FALSE(tracer.occluded(Ray{down.o, down.d, 1.2f}));
  EXPECT_TRUE(tracer.occluded(Ray{down.o, down.d, 1.3f}));
  // The open front: a ray out of the box escapes.
  EXPECT_FALSE(tracer.intersect(Ray{Vec3f{0, 0, 0}, Vec3f{0, -1, 0}, kInfinity}, hit));
}

TEST(Tracer, SpawnedRaysDoNotSelfIntersect) {
  // Random points on the blinds' thin slats and the room: a ray leaving a surface on its
  // side must not hit that same triangle, and a shadow ray between two points on
  // one plane must be unoccluded.
  Scene s = loadScene(test::sourcePath("scenes/blinds/blinds.json")).scene;
  Tracer tracer(s);
  Pcg32 rng = makeRng(5, 5);
  int selfHits = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    size_t tri = rng.nextBounded(uint32_t(s.triangleCount()));
    Vec2f b = sampleTriangleBarycentrics(rng.next(), rng.next());
    Vec3f p = s.pointAt(tri, b.x, b.y);
    Vec3f ng = s.geometricNormal(tri);
    Vec3f local = sampleCosineHemisphere(rng.next(), rng.next());
    Vec3f side = rng.next() < 0.5f ? ng : -ng;
    Vec3f d = Frame::fromNormal(side).toWorld(local);
    Hit hit;
    if (tracer.intersect(spawnRay(p, ng, d), hit) && hit.prim == tri) ++selfHits;
  }
  EXPECT_EQ(selfHits, 0);
}

// A packet's answers are the single rays' answers: shadow rays between random points of the
// blinds (slats 3.8 cm apart, many rays grazing them), 8 at a time from one point as a cut
// sends them, fewer (the packet's unused lanes) and more (two packets), traced both ways.
TEST(Tracer, ShadowRayPacketsAgreeWithSingleRays) {
  Scene s = loadScene(test::sourcePath("scenes/blinds/blinds.json")).scene;
  Tracer tracer(s);
  Pcg32 rng = makeRng(9, 1);
  auto randomPoint = [&](Vec3f& p, Vec3f& n) {
    size_t t = size_t(rng.next() * float(s.triangleCount())) % s.triangleCount();
    Vec2f b = sampleTriangleBarycentrics(rng.next(), rng.next());
    p = s.pointAt(t, b.x, b.y);
    n = s.geometricNormal(t);
  };
  int differ = 0, blocked = 0, total = 0;
  for (int g = 0; g < 4000; ++g) {
    Vec3f p, n;
    randomPoint(p, n);
    constexpr int kMost = Tracer::kPacketSize + 4;
    const int count = 1 + g % kMost;
    Ray rays[kMost];
    for (int k = 0; k < count; ++k) {
      Vec3f q, m;
      randomPoint(q, m);
      if (dot(q - p, n) < 0.f) n = -n;
      rays[k] = spawnShadowRay(p, n, q, m);
    }
    bool packet[kMost];
    tracer.occluded(rays, count, packet);
    for (int k = 0; k < count; ++k) {
      differ += packet[k] != tracer.occluded(rays[k]);
      blocked += packet[k];
      ++total;
    }
  }
  EXPECT_EQ(differ, 0) << "of " << total;
  EXPECT_GT(blocked, total / 100);  // the test sees both answers (most such rays are blocked)
  EXPECT_GT(total - blocked, total / 100);
}

}  // namespace
}  // namespace plc
