// A scene read from Mitsuba XML renders like the same scene read from plc's JSON: the
// bundled Cornell box and its export (scenes/cornell-box/mitsuba, tools/export_mitsuba.py),
// loaded both ways, by the path tracer with independent seeds and by progressive lightcuts.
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

TEST(MitsubaScene, CornellBoxExportRendersLikeTheJson) {
  Scene json = at32("scenes/cornell-box/cornell-box.json");
  Scene xml = at32("scenes/cornell-box/mitsuba/cornell-box.xml");
  ASSERT_EQ(xml.triangleCount(), json.triangleCount());
  ASSERT_EQ(xml.emitters.size(), json.emitters.size());
  EXPECT_NEAR(xml.camera.tanHalfFov, json.camera.tanHalfFov, 1e-6f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(xml.camera.eye[k], json.camera.eye[k], 1e-5f);
    EXPECT_NEAR(xml.camera.forward[k], json.camera.forward[k], 1e-5f);
    EXPECT_NEAR(xml.camera.up[k], json.camera.up[k], 1e-5f);
  }
  std::vector<MeanSe> pt = pathStats(json, 32, 24, 3);
  expectAgreement("Mitsuba export, path tracer", pathStats(xml, 32, 24, 4), pt, 0.01);
  LightcutsSettings ls;
  ls.vpls = 2000;
  ls.seed = 53;
  ls.maxCut = 50;
  ls.compensate = true;
  expectAgreement("Mitsuba export, lightcuts", lightcutsStats(xml, ls, 100), pt, 0.015);
}

}  // namespace
}  // namespace plc
