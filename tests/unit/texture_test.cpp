// map_Kd textures: sRGB-decoded, bilinear, v up (OBJ), multiplied by Kd.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <algorithm>

#include "core/error.h"
#include "image/image_io.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

// A 2x2 image in dir (top row red (255,0,0) and black; bottom row 128 grey and white) and a
// triangle m.obj with texture coordinates, of material `material` from `mtl` (m.mtl).
void writeTexturedTriangle(const test::TempDir& dir, const std::string& image, const std::string& material,
                           const std::string& mtl) {
  unsigned char px[12] = {255, 0, 0, 0, 0, 0, 128, 128, 128, 255, 255, 255};
  ASSERT_NE(stbi_write_png(dir.file(image).c_str(), 2, 2, 3, px, 6), 0);
  test::writeFile(dir.file("m.mtl"), mtl);
  test::writeFile(dir.file("m.obj"), "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl " +
                                         material + "\nf 1/1 2/2 3/3\n");
}

TEST(Texture, MapKdIsLoadedAsLinearAndLookedUpWithVUp) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(writeTexturedTriangle(dir, "t.png", "tex", "newmtl tex\nKd 1 1 1\nmap_Kd t.png\n"));
  Scene s;
  appendObj(s, dir.file("m.obj"));
  ASSERT_EQ(s.textures.size(), 1u);
  const Texture& t = s.textures[0];
  EXPECT_NEAR(t.texels[2].r, srgbDecode(128 / 255.f), 1e-6f);  // row 1 (bottom), x 0
  // Texel centers: u=0.25, v=0.75 is the top-left texel (v runs up).
  RGB topLeft = t.lookup(0.25f, 0.75f);
  EXPECT_NEAR(topLeft.r, 1.f, 1e-5f);
  EXPECT_NEAR(topLeft.g, 0.f, 1e-5f);
  RGB bottomRight = t.lookup(0.75f, 0.25f);
  EXPECT_NEAR(bottomRight.g, 1.f, 1e-5f);
  // Halfway between the two bottom texels: the mean of their linear values.
  RGB mid = t.lookup(0.5f, 0.25f);
  EXPECT_NEAR(mid.g, 0.5f * (srgbDecode(128 / 255.f) + 1.f), 1e-5f);
  EXPECT_EQ(s.materials[0].kdTexture, 0);
  EXPECT_NEAR(s.cornerUVs[2].y, 1.f, 1e-6f);
}

// A JSON material's diffuse reflectance may be an image: textured plastic, say, whose base the
// texture colours (the classroom's desks).
TEST(Texture, JsonMaterialReflectanceMayBeAnImage) {
  test::TempDir dir;
  ASSERT_NO_FATAL_FAILURE(writeTexturedTriangle(dir, "wood.png", "desk", "newmtl desk\nKd 0.5 0.5 0.5\n"));
  test::writeFile(dir.file("s.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}],
    "materials": {"desk": {"type": "plastic", "diffuse_reflectance": "wood.png"}},
    "lights": [{"type": "point", "position": [0,0,1], "intensity": [1,1,1]}]})");
  LoadedScene ls = loadScene(dir.file("s.json"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.textures.size(), 1u);
  EXPECT_EQ(s.materials[0].type, BsdfType::Plastic);
  EXPECT_EQ(s.materials[0].kdTexture, 0);
  EXPECT_FLOAT_EQ(s.materials[0].kd.r, 1.f);
  EXPECT_NE(std::find(ls.files.begin(), ls.files.end(), dir.file("wood.png")), ls.files.end());
  // A missing image is the usual one-line error naming the key.
  test::writeFile(dir.file("bad.json"), R"({"camera": {"eye": [0,0,2], "target": [0,0,0], "up": [0,1,0], "fov_y": 40,
    "width": 8, "height": 8}, "meshes": [{"obj": "m.obj"}],
    "materials": {"desk": {"type": "diffuse", "reflectance": "nope.png"}},
    "lights": [{"type": "point", "position": [0,0,1], "intensity": [1,1,1]}]})");
  try {
    loadScene(dir.file("bad.json"));
    FAIL() << "a missing texture must be an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("materials.desk.reflectance: texture"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace plc
