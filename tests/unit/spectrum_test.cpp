// Spectra to RGB as Mitsuba 0.6 loads them (scene/spectrum.h): the color-matching functions'
// fit against known values, black bodies' chromaticities on the Planckian locus, and the
// Mitsuba loader's <spectrum> pairs and <blackbody>.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"
#include "scene/spectrum.h"
#include "test_util.h"

namespace plc {
namespace {

TEST(Spectrum, ColorMatchingFunctionsFitTheTables) {
  // CIE 1931 2-degree values (y-bar peaks at 1 at 555 nm; x-bar's red lobe and z-bar's peak).
  EXPECT_NEAR(cieY(555.0), 1.0, 0.01);
  EXPECT_NEAR(cieX(600.0), 1.0622, 0.02);
  EXPECT_NEAR(cieZ(450.0), 1.7471, 0.05);
  EXPECT_NEAR(cieY(700.0), 0.0041, 0.003);
  // Their integrals over 360-830 nm are each about 106.86 nm.
  double x = 0, y = 0, z = 0;
  for (double l = 360.05; l < 830; l += 0.1) {
    x += 0.1 * cieX(l);
    y += 0.1 * cieY(l);
    z += 0.1 * cieZ(l);
  }
  EXPECT_NEAR(x, 106.86, 2.0);
  EXPECT_NEAR(y, 106.86, 2.0);
  EXPECT_NEAR(z, 106.86, 2.0);
}

TEST(Spectrum, BlackBodiesLieOnThePlanckianLocus) {
  // Chromaticities (x, y) of black bodies: CIE illuminant A (2856 K), 4000 K and 6500 K.
  struct Known {
    double kelvin, x, y;
  };
  for (Known k : {Known{2856, 0.4476, 0.4074}, Known{4000, 0.3805, 0.3768}, Known{6500, 0.3135, 0.3236}}) {
    double xyz[3];
    spectrumXyz([&](double l) { return blackbodyRadiance(l, k.kelvin); }, xyz);
    double sum = xyz[0] + xyz[1] + xyz[2];
    EXPECT_NEAR(xyz[0] / sum, k.x, 0.003) << k.kelvin;
    EXPECT_NEAR(xyz[1] / sum, k.y, 0.003) << k.kelvin;
  }
  // Planck's law itself: 5000 K at 500 nm is 1.2107e13 W m^-3 sr^-1, per nm 1.2107e4.
  EXPECT_NEAR(blackbodyRadiance(500.0, 5000.0), 1.2107e4, 20.0);
}

TEST(Spectrum, MitsubaSpectraAndBlackBodiesBecomeColours) {
  test::TempDir dir;
  test::writeFile(dir.file("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  test::writeFile(dir.file("s.xml"), R"(<?xml version="1.0"?><scene version="0.6.0">
    <sensor type="perspective"><transform name="toWorld"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform></sensor>
    <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
      <spectrum name="reflectance" value="360:0.5, 830:0.5"/></bsdf></shape>
    <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
      <spectrum name="reflectance" value="600:0.4, 700:0.4"/></bsdf></shape>
    <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
      <spectrum name="reflectance" value="500:0, 600:0.4, 700:0.4, 800:0"/></bsdf></shape>
    <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse"/>
      <emitter type="area"><blackbody name="radiance" temperature="3000K" scale="1e-4"/></emitter></shape></scene>)");
  LoadedScene ls = loadScene(dir.file("s.xml"));
  EXPECT_TRUE(ls.warnings.empty()) << ls.warnings[0];
  const Scene& s = ls.scene;
  // A flat spectrum is Mitsuba's equal-energy colour, not grey: 0.5 (1.205, 0.948, 0.909).
  RGB flat = s.material(0).kd;
  EXPECT_NEAR(flat.r, 0.5 * 1.2048, 0.02);
  EXPECT_NEAR(flat.g, 0.5 * 0.9484, 0.02);
  EXPECT_NEAR(flat.b, 0.5 * 0.9086, 0.02);
  // Red light only: red, no blue.
  RGB red = s.material(1).kd;
  EXPECT_GT(red.r, 3 * red.g);
  EXPECT_LT(red.b, 0.01f);
  // A non-zero end falls to 0 one mean spacing beyond it (Mitsuba's zeroExtend).
  RGB padded = s.material(2).kd;
  EXPECT_FLOAT_EQ(red.r, padded.r);
  EXPECT_FLOAT_EQ(red.g, padded.g);
  // A warm black body: red over green over blue, its luminance the Y of the spectrum.
  RGB bb = s.material(3).ke;
  EXPECT_GT(bb.r, bb.g);
  EXPECT_GT(bb.g, bb.b);
  double xyz[3];
  spectrumXyz([&](double l) { return 1e-4 * blackbodyRadiance(l, 3000.0); }, xyz);
  EXPECT_NEAR(0.2126 * bb.r + 0.7152 * bb.g + 0.0722 * bb.b, xyz[1], 0.01 * xyz[1]);
}

}  // namespace
}  // namespace plc
