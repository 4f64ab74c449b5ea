// A scene read from Mitsuba XML or glTF renders like the same scene read from plc's JSON: the
// bundled Cornell box and its exports (scenes/cornell-box/mitsuba, tools/export_mitsuba.py;
// scenes/cornell-box/gltf, tools/export_gltf.py), by the path tracer with independent seeds
// and by progressive lightcuts.
#include <gtest/gtest.h>

#include "scene/scene_loader.h"
#include "stat/consistency.h"
#include "test_util.h"

namespace plc {
namespace {

using test::MeanSe;
using namespace test::consistency;

Scene at32(const std::string& file) {
  Scene s = loadScene(test::sourcePath(file)).scene;
  s.camera.width = s.camera.height = 32;
  return s;
}

void expectRendersLikeTheJson(const char* what, const std::string& file) {
  Scene json = at32("scenes/cornell-box/cornell-box.json");
  Scene other = at32(file);
  ASSERT_EQ(other.triangleCount(), json.triangleCount());
  ASSERT_EQ(other.emitters.size(), json.emitters.size());
  EXPECT_NEAR(other.camera.tanHalfFov, json.camera.tanHalfFov, 1e-6f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(other.camera.eye[k], json.camera.eye[k], 1e-5f);
    EXPECT_NEAR(other.camera.forward[k], json.camera.forward[k], 1e-5f);
    EXPECT_NEAR(other.camera.up[k], json.camera.up[k], 1e-5f);
  }
  std::vector<MeanSe> pt = pathStats(json, 32, 24, 3);
  expectAgreement((std::string(what) + ", path tracer").c_str(), pathStats(other, 32, 24, 4), pt, 0.01);
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = 53;
  ls.maxCut = 50;
  ls.compensate = true;
  expectAgreement((std::string(what) + ", lightcuts").c_str(), lightcutsStats(other, ls, 100), pt, 0.015);
}

TEST(MitsubaScene, CornellBoxExportRendersLikeTheJson) {
  expectRendersLikeTheJson("Mitsuba export", "scenes/cornell-box/mitsuba/cornell-box.xml");
}

TEST(GltfScene, CornellBoxExportRendersLikeTheJson) {
  expectRendersLikeTheJson("glTF export", "scenes/cornell-box/gltf/cornell-box.gltf");
}

}  // namespace
}  // namespace plc
