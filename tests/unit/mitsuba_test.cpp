// Mitsuba XML scenes (scene/mitsuba_loader.cpp): transforms, the sensor, <default> and
// $name, <include>, BSDF nesting and names, emitters, and warnings against --strict. Files
// are written here; tests/stat/mitsuba_test.cpp renders an exported scene both ways.
#include <gtest/gtest.h>
#include <stb_image_write.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/rng.h"
#include "image/image_io.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "test_util.h"

namespace plc {
namespace {

const char* kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";

// A scene of `body` with a pinhole sensor (2:1 film) and one point light.
std::string sceneXml(const std::string& body, const std::string& sensor = "") {
  return R"(<?xml version="1.0"?><scene version="0.6.0">)" +
         (sensor.empty() ? std::string(R"(<sensor type="perspective"><float name="fov" value="90"/>
         <transform name="toWorld"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
         <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="32"/></film></sensor>)")
                         : sensor) +
         body + R"(<emitter type="point"><point name="position" x="0" y="0" z="3"/></emitter></scene>)";
}

LoadedScene load(const test::TempDir& dir, const std::string& xml, bool strict = false) {
  test::writeFile(dir.file("t.obj"), kTriangle);
  test::writeFile(dir.file("s.xml"), xml);
  return loadScene(dir.file("s.xml"), strict);
}

// The error that loading `xml` gives ("no error" if it loads).
std::string loadError(const test::TempDir& dir, const std::string& xml) {
  try {
    load(dir, xml);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Mitsuba, TransformsComposeInOrder) {
  test::TempDir dir;
  // A rectangle ([-1,1]^2 at z = 0) scaled by 2, turned 90 degrees about x, then moved.
  LoadedScene a = load(dir, sceneXml(R"(<shape type="rectangle"><transform name="toWorld">
      <scale value="2"/><rotate x="1" angle="90"/><translate x="1" y="2" z="3"/></transform></shape>)"));
  const Bounds3f& b = a.scene.bounds;
  EXPECT_NEAR(b.lo.x, -1.f, 1e-5f);
  EXPECT_NEAR(b.hi.x, 3.f, 1e-5f);
  EXPECT_NEAR(b.lo.z, 1.f, 1e-5f);
  EXPECT_NEAR(b.hi.z, 5.f, 1e-5f);
  EXPECT_NEAR(a.scene.geometricNormal(0).y, -1.f, 1e-5f);  // +z turned to -y
  // The same as one matrix (row-major), in Mitsuba 3's snake_case.
  LoadedScene m = load(dir, sceneXml(R"(<shape type="rectangle"><transform name="to_world">
      <matrix value="2 0 0 1  0 0 -2 2  0 2 0 3  0 0 0 1"/></transform></shape>)"));
  for (size_t i = 0; i < a.scene.positions.size(); ++i) {
    EXPECT_NEAR(m.scene.positions[i].x, a.scene.positions[i].x, 1e-5f);
    EXPECT_NEAR(m.scene.positions[i].y, a.scene.positions[i].y, 1e-5f);
    EXPECT_NEAR(m.scene.positions[i].z, a.scene.positions[i].z, 1e-5f);
  }
}

TEST(Mitsuba, SensorLookatAndFovAxis) {
  test::TempDir dir;
  LoadedScene s = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>)"));
  const Camera& c = s.scene.camera;
  EXPECT_EQ(c.width, 64);
  EXPECT_EQ(c.height, 32);
  EXPECT_NEAR(c.eye.z, 5.f, 1e-6f);
  // fov 90 along x (Mitsuba's default axis) on a 2:1 film: tan(fov_y / 2) = 1/2.
  EXPECT_NEAR(c.tanHalfFov, 0.5f, 1e-5f);
  // The image's right is world +x (Mitsuba's lookat: up +y, looking down -z).
  EXPECT_GT(c.direction(63.9f, 16.f).x, 0.5f);
  EXPECT_GT(c.direction(32.f, 0.1f).y, 0.2f);
  LoadedScene y = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>)",
                                     R"(<sensor type="perspective"><float name="fov" value="40"/><string name="fovAxis" value="y"/>
      <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="32"/></film></sensor>)"));
  EXPECT_NEAR(y.scene.camera.tanHalfFov, std::tan(20.0 * M_PI / 180.0), 1e-5);
}

TEST(Mitsuba, DefaultsParametersAndIncludes) {
  test::TempDir dir;
  test::writeFile(dir.file("part.xml"), R"(<scene version="0.6.0"><shape type="cube"/></scene>)");
  LoadedScene s = load(dir, R"(<?xml version="1.0"?><scene version="0.6.0"><default name="res" value="24"/>
      <default name="mesh" value="t.obj"/>
      <sensor type="perspective"><float name="fov" value="30"/><film type="hdrfilm">
      <integer name="width" value="$res"/><integer name="height" value="$res"/></film></sensor>
      <shape type="obj"><string name="filename" value="$mesh"/></shape><include filename="part.xml"/>
      <emitter type="constant"><spectrum name="radiance" value="0.5"/></emitter></scene>)");
  EXPECT_EQ(s.scene.camera.width, 24);
  EXPECT_EQ(s.scene.triangleCount(), 1u + 12u);  // the triangle and the included cube
  EXPECT_FLOAT_EQ(s.scene.environment.radiance.g, 0.5f);
  EXPECT_NE(std::find(s.files.begin(), s.files.end(), dir.file("part.xml")), s.files.end());
}

// An included file's relative names are found beside it when the scene's folder lacks them
// (Mitsuba's file resolver), and its errors name it and its own line.
TEST(Mitsuba, IncludesResolveBesideThemselvesAndNameThemselvesInErrors) {
  test::TempDir dir;
  std::filesystem::create_directories(dir.file("sub"));
  test::writeFile(dir.file("sub/m.obj"), kTriangle);
  test::writeFile(dir.file("sub/part.xml"), "<scene version=\"0.6.0\">\n<shape type=\"obj\"><string name=\"filename\" value=\"m.obj\"/></shape>\n</scene>");
  LoadedScene s = load(dir, sceneXml(R"(<shape type="cube"/><include filename="sub/part.xml"/>)"));
  EXPECT_EQ(s.scene.triangleCount(), 12u + 1u);
  EXPECT_NE(std::find(s.files.begin(), s.files.end(), dir.file("sub/m.obj")), s.files.end());
  test::writeFile(dir.file("sub/part.xml"), "<scene version=\"0.6.0\">\n\n<shape type=\"obj\"/>\n</scene>");
  try {
    load(dir, sceneXml(R"(<shape type="cube"/><include filename="sub/part.xml"/>)"));
    FAIL() << "an obj without a filename must be an error";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind(dir.file("sub/part.xml") + ": line 3: <shape type=\"obj\">", 0), 0u) << m;
  }
}

TEST(Mitsuba, BsdfsNestAndReferByIdWithMitsubasDefaults) {
  test::TempDir dir;
  Image h(4, 4);
  writeImage(dir.file("h.pfm"), h);
  unsigned char n[3] = {128, 128, 255};
  ASSERT_NE(stbi_write_png(dir.file("n.png").c_str(), 1, 1, 3, n, 3), 0);
  LoadedScene ls = load(dir, sceneXml(R"(
      <bsdf type="twosided" id="gold"><bsdf type="roughconductor"><string name="material" value="Au"/>
        <float name="alpha" value="0.2"/><string name="distribution" value="ggx"/></bsdf></bsdf>
      <bsdf type="roughplastic" id="coat"><string name="intIOR" value="bk7"/>
        <rgb name="diffuseReflectance" value="0.1, 0.2, 0.3"/></bsdf>
      <shape type="obj"><string name="filename" value="t.obj"/><ref id="gold"/></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><ref id="coat"/></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><ref id="gold"/></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="bumpmap">
        <texture type="scale"><float name="scale" value="0.5"/><texture type="bitmap">
          <string name="filename" value="h.pfm"/></texture></texture>
        <bsdf type="dielectric"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse"/>
        <emitter type="area"><rgb name="radiance" value="2, 2, 2"/></emitter></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="normalmap">
        <texture name="normalmap" type="bitmap"><string name="filename" value="n.png"/></texture>
        <bsdf type="diffuse"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughdielectric">
        <float name="alpha" value="0.3"/><float name="intIOR" value="1.33"/></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 7u);
  EXPECT_TRUE(ls.warnings.empty()) << ls.warnings[0];
  const Material& frosted = s.material(6);  // rough glass: Beckmann by default, as Mitsuba's
  EXPECT_EQ(frosted.type, BsdfType::RoughDielectric);
  EXPECT_EQ(frosted.distribution, Microfacet::Beckmann);
  EXPECT_FLOAT_EQ(frosted.alpha, 0.3f);
  EXPECT_NEAR(frosted.eta, 1.33f / 1.000277f, 1e-5f);
  // Rough glass of index 1 refracts nothing: an error, as in Mitsuba.
  EXPECT_THROW(load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughdielectric">
      <float name="intIOR" value="1.2"/><float name="extIOR" value="1.2"/></bsdf></shape>)")), Error);
  // The normal map is linear whatever its file (Mitsuba 3 reads it raw).
  const Material& bumpy = s.material(5);
  ASSERT_GE(bumpy.normalTexture, 0);
  EXPECT_NEAR(s.textures[size_t(bumpy.normalTexture)].texels[0].r, 128 / 255.f, 1e-6f);
  const Material& gold = s.material(0);
  EXPECT_EQ(gold.type, BsdfType::Conductor);
  EXPECT_EQ(gold.distribution, Microfacet::GGX);
  EXPECT_FLOAT_EQ(gold.alpha, 0.2f);
  EXPECT_TRUE(gold.twoSided);
  EXPECT_EQ(s.triMaterial[0], s.triMaterial[2]);  // one material for one id
  const Material& coat = s.material(1);
  EXPECT_EQ(coat.type, BsdfType::Plastic);
  EXPECT_EQ(coat.distribution, Microfacet::Beckmann);  // Mitsuba's default
  EXPECT_FLOAT_EQ(coat.alpha, 0.1f);
  EXPECT_NEAR(coat.eta, 1.5046f / 1.000277f, 1e-4f);
  EXPECT_FALSE(coat.twoSided);  // a bare BSDF is one-sided in Mitsuba
  const Material& glass = s.material(3);
  EXPECT_EQ(glass.type, BsdfType::Dielectric);
  EXPECT_EQ(glass.bumpTexture, 0);
  EXPECT_FLOAT_EQ(glass.bumpScale, 0.5f);
  EXPECT_FLOAT_EQ(s.material(4).ke.g, 2.f);
  EXPECT_EQ(s.emitters.size(), 1u);
}

TEST(Mitsuba, EmittersInTheirFrames) {
  test::TempDir dir;
  LoadedScene ls = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>
      <emitter type="spot"><transform name="toWorld"><lookat origin="1, 2, 3" target="1, 2, 0"/></transform>
        <float name="cutoffAngle" value="30"/><rgb name="intensity" value="5, 5, 5"/></emitter>
      <emitter type="sunsky"><vector name="sunDirection" x="0" y="1" z="1"/><float name="sunScale" value="2"/></emitter>)"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.pointLights.size(), 2u);
  const PointLight& spot = s.pointLights[0];  // the scene's own point light comes after
  EXPECT_TRUE(spot.isSpot());
  EXPECT_NEAR(spot.position.y, 2.f, 1e-6f);
  EXPECT_NEAR(spot.spotAxis.z, -1.f, 1e-6f);
  EXPECT_NEAR(spot.cutoff, 30.f * kPi / 180.f, 1e-3f);
  EXPECT_NEAR(spot.beam, 22.5f * kPi / 180.f, 1e-3f);  // Mitsuba's default beam: 3/4 of the cutoff
  // The sky's zenith is Mitsuba's +y.
  ASSERT_TRUE(s.environment.hasMap());
  EXPECT_NEAR(s.environment.axes[1].y, 1.f, 1e-6f);
  ASSERT_EQ(s.directionalLights.size(), 1u);
  EXPECT_NEAR(s.directionalLights[0].direction.z, -std::sqrt(0.5f), 1e-6f);
}

// PLY through Assimp (texture coordinates kept as Mitsuba does: v down, plc's v up), and the
// vertex normals Mitsuba gives a mesh without them unless faceNormals.
TEST(Mitsuba, PlyMeshesAndMitsubasVertexNormals) {
  test::TempDir dir;
  test::writeFile(dir.file("q.ply"), "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                     "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                                     "property list uchar int vertex_indices\nend_header\n"
                                     "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 0.25\n0 1 0 0 0.25\n4 0 1 2 3\n");
  // A bent strip of two triangles sharing an edge, without normals.
  test::writeFile(dir.file("bent.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 1\nf 1 2 3\nf 2 4 3\n");
  LoadedScene ls = load(dir, sceneXml(R"(<shape type="ply"><string name="filename" value="q.ply"/></shape>
      <shape type="obj"><string name="filename" value="bent.obj"/></shape>
      <shape type="obj"><string name="filename" value="bent.obj"/><boolean name="faceNormals" value="true"/></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 2u + 2u + 2u);
  float vmax = 0.f;
  for (int k = 0; k < 6; ++k) vmax = std::max(vmax, s.cornerUVs[size_t(k)].y);
  EXPECT_FLOAT_EQ(vmax, 1.f);  // PLY's v = 0 is plc's 1
  // The strip's shared vertices get one normal, between the two faces'; faceNormals none.
  Vec3f n1 = s.cornerNormals[3 * 2 + 1], n2 = s.cornerNormals[3 * 3 + 0];  // vertex 2 in both triangles
  EXPECT_NEAR(n1.x, n2.x, 1e-6f);
  EXPECT_NEAR(n1.z, n2.z, 1e-6f);
  EXPECT_GT(dot(n1, s.geometricNormal(2)), 0.8f);
  EXPECT_LT(dot(n1, s.geometricNormal(2)), 0.9999f);
  EXPECT_EQ(lengthSquared(s.cornerNormals[3 * 4]), 0.f);
}

// One mesh of a Mitsuba serialized file (scene/serialized_mesh.cpp's layout), written here.
struct SerializedMesh {
  std::vector<double> p, n, uv, c;  // 3, 3, 2 and 3 per vertex; n, uv and c may be empty
  std::vector<uint32_t> tri;
  bool dbl = false, faceNormals = false;
  uint64_t claimedVertices = 0;  // if set, the count written instead of the real one
};

template <typename T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

std::string serialized(const std::vector<SerializedMesh>& meshes, uint16_t version = 4) {
  std::string file;
  std::vector<uint64_t> starts;
  for (const SerializedMesh& m : meshes) {
    starts.push_back(file.size());
    put<uint16_t>(file, 0x041C);
    put<uint16_t>(file, version);
    std::string raw;
    uint32_t flags = (m.n.empty() ? 0 : 1) | (m.uv.empty() ? 0 : 2) | (m.c.empty() ? 0 : 8) | (m.faceNormals ? 0x10 : 0) |
                     (m.dbl ? 0x2000 : 0x1000);
    put(raw, flags);
    if (version == 4) raw.append("mesh", 5);  // with its NUL
    put<uint64_t>(raw, m.claimedVertices ? m.claimedVertices : m.p.size() / 3);
    put<uint64_t>(raw, m.tri.size() / 3);
    for (const std::vector<double>* a : {&m.p, &m.n, &m.uv, &m.c})
      for (double v : *a) m.dbl ? put(raw, v) : put(raw, float(v));
    for (uint32_t i : m.tri) put(raw, i);
    uLongf size = compressBound(uLong(raw.size()));
    std::string z(size, '\0');
    EXPECT_EQ(compress(reinterpret_cast<Bytef*>(z.data()), &size, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size())), Z_OK);
    file.append(z.data(), size);
  }
  for (uint64_t o : starts) version == 4 ? put(file, o) : put(file, uint32_t(o));
  put(file, uint32_t(meshes.size()));
  return file;
}

// Mitsuba's serialized meshes: each mesh of a file by shapeIndex, in single and in double
// precision, with vertex colours read past; normals turned by toWorld's inverse transpose;
// texture coordinates v down in the file (plc's v up); Mitsuba's smooth normals where a mesh
// has none, the file's face-normals flag ignored as Mitsuba does (the shape's faceNormals
// decides); a mirroring toWorld keeps the front side; version 3 files too.
TEST(Mitsuba, SerializedMeshes) {
  test::TempDir dir;
  SerializedMesh quad;  // a unit square at z = 0 facing +z, normals tilted, two triangles
  quad.p = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  quad.n = {0, 0.6, 0.8, 0, 0.6, 0.8, 0, 0.6, 0.8, 0, 0.6, 0.8};
  quad.uv = {0, 0, 1, 0, 1, 0.25, 0, 0.25};
  quad.tri = {0, 1, 2, 0, 2, 3, 1, 1, 2};  // the last has zero area: dropped
  SerializedMesh quadDouble = quad;  // the same in doubles, with colours
  quadDouble.dbl = true;
  quadDouble.c = {1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  SerializedMesh bent;  // two triangles sharing an edge, no normals, the face-normals flag set
  bent.p = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1};
  bent.tri = {0, 1, 2, 1, 3, 2};
  bent.faceNormals = true;
  for (uint16_t version : {uint16_t(4), uint16_t(3)}) {
    SCOPED_TRACE(version);
    std::string bytes = serialized({quad, quadDouble, bent}, version);
    std::ofstream(dir.file("m.serialized"), std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    auto shape = [](int index, const std::string& extra) {
      return R"(<shape type="serialized"><string name="filename" value="m.serialized"/><integer name="shapeIndex" value=")" +
             std::to_string(index) + "\"/>" + extra + "</shape>";
    };
    // The squares stretched 2x along y, turned 90 degrees about x, moved up 2; the strip as it
    // is, with faceNormals, and mirrored in x.
    const std::string frame = R"(<transform name="toWorld"><scale y="2"/><rotate x="1" angle="90"/><translate z="2"/></transform>)";
    LoadedScene ls = load(dir, sceneXml(shape(0, frame) + shape(1, frame) + shape(2, "") +
                                        shape(2, R"(<boolean name="faceNormals" value="true"/>)") +
                                        shape(2, R"(<transform name="toWorld"><scale x="-1"/></transform>)")));
    EXPECT_TRUE(ls.warnings.empty());
    const Scene& s = ls.scene;
    ASSERT_EQ(s.triangleCount(), 2u + 2u + 2u + 2u + 2u);
    // (1, 1, 0) stretched to (1, 2, 0), turned to (1, 0, 2), moved to (1, 0, 4); the normal
    // (0, 0.6, 0.8) by the inverse transpose to (0, 0.3, 0.8), normalized, then turned.
    const float ny = 0.3f / std::sqrt(0.73f), nz = 0.8f / std::sqrt(0.73f);
    for (size_t t0 : {size_t(0), size_t(2)}) {  // the two squares alike
      SCOPED_TRACE(t0);
      EXPECT_NEAR(s.vertex(t0, 2).x, 1.f, 1e-6f);
      EXPECT_NEAR(s.vertex(t0, 2).y, 0.f, 1e-6f);
      EXPECT_NEAR(s.vertex(t0, 2).z, 4.f, 1e-6f);
      Vec3f n0 = s.cornerNormals[3 * t0];
      EXPECT_NEAR(n0.x, 0.f, 1e-6f);
      EXPECT_NEAR(n0.y, -nz, 1e-6f);
      EXPECT_NEAR(n0.z, ny, 1e-6f);
      EXPECT_NEAR(s.cornerUVs[3 * t0 + 2].y, 0.75f, 1e-6f);  // the file's v 0.25
      EXPECT_NEAR(s.cornerUVs[3 * t0 + 2].x, 1.f, 1e-6f);
      EXPECT_NEAR(s.cornerUVs[3 * t0].y, 1.f, 1e-6f);
    }
    // The strip gets Mitsuba's smooth normals despite its flag: one at each shared vertex.
    Vec3f a = s.cornerNormals[3 * 4 + 1], b = s.cornerNormals[3 * 5 + 0];
    EXPECT_NEAR(a.x, b.x, 1e-6f);
    EXPECT_NEAR(a.z, b.z, 1e-6f);
    EXPECT_GT(dot(a, s.geometricNormal(4)), 0.8f);
    EXPECT_LT(dot(a, s.geometricNormal(4)), 0.9999f);
    EXPECT_EQ(lengthSquared(s.cornerNormals[3 * 6]), 0.f);  // the shape's faceNormals
    EXPECT_NEAR(s.vertex(7, 1).z, 1.f, 1e-6f);
    // Mirrored in x: the triangle (0,0,0), (-1,0,0), (0,1,0) still faces +z, as before mirroring.
    EXPECT_NEAR(s.geometricNormal(4).z, 1.f, 1e-6f);
    EXPECT_NEAR(s.geometricNormal(8).z, 1.f, 1e-6f);
    EXPECT_GT(dot(s.cornerNormals[3 * 8], s.geometricNormal(8)), 0.8f);
  }
}

// The film's reconstruction filter: Mitsuba's Gaussian (0.5, to 2 pixels) by default and by
// name, box and tent as named, and a filter with negative lobes replaced by the Gaussian with
// a warning.
TEST(Mitsuba, ReconstructionFilters) {
  test::TempDir dir;
  auto sensor = [](const std::string& film) {
    return R"(<sensor type="perspective"><float name="fov" value="90"/><film type="hdrfilm"><integer name="width" value="8"/>
        <integer name="height" value="8"/>)" + film + "</film></sensor>";
  };
  const std::string mesh = R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>)";
  LoadedScene none = load(dir, sceneXml(mesh, sensor("")));
  EXPECT_EQ(none.scene.camera.filter, PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(none.scene.camera.filterParam, 0.5f);
  EXPECT_FLOAT_EQ(none.scene.camera.filterRadius, 2.f);
  EXPECT_TRUE(none.warnings.empty());
  EXPECT_TRUE(none.scene.camera.filterInFilm);  // Mitsuba samples only the film
  LoadedScene edges = load(dir, sceneXml(mesh, sensor(R"(<boolean name="highQualityEdges" value="true"/>)")));
  EXPECT_FALSE(edges.scene.camera.filterInFilm);
  LoadedScene border = load(dir, sceneXml(mesh, sensor(R"(<boolean name="sample_border" value="true"/>)")));
  EXPECT_FALSE(border.scene.camera.filterInFilm);
  // No sensor at all: Mitsuba's default film, its Gaussian.
  test::writeFile(dir.file("nosensor.xml"), R"(<?xml version="1.0"?><scene version="0.6.0">)" + mesh +
                                                R"(<emitter type="point"><point name="position" x="0" y="0" z="3"/></emitter></scene>)");
  const Camera nc = loadScene(dir.file("nosensor.xml")).scene.camera;
  EXPECT_EQ(nc.filter, PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(nc.filterRadius, 2.f);
  LoadedScene box = load(dir, sceneXml(mesh, sensor(R"(<rfilter type="box"/>)")));
  EXPECT_EQ(box.scene.camera.filter, PixelFilter::Box);
  LoadedScene tent = load(dir, sceneXml(mesh, sensor(R"(<rfilter type="tent"><float name="radius" value="1.5"/></rfilter>)")));
  EXPECT_EQ(tent.scene.camera.filter, PixelFilter::Tent);
  EXPECT_FLOAT_EQ(tent.scene.camera.filterRadius, 1.5f);
  LoadedScene gauss = load(dir, sceneXml(mesh, sensor(R"(<rfilter type="gaussian"><float name="stddev" value="0.25"/></rfilter>)")));
  EXPECT_EQ(gauss.scene.camera.filter, PixelFilter::Gaussian);
  EXPECT_FLOAT_EQ(gauss.scene.camera.filterParam, 0.25f);
  EXPECT_FLOAT_EQ(gauss.scene.camera.filterRadius, 1.f);
  LoadedScene mitchell = load(dir, sceneXml(mesh, sensor(R"(<rfilter type="mitchell"/>)")));
  EXPECT_EQ(mitchell.scene.camera.filter, PixelFilter::Gaussian);
  ASSERT_EQ(mitchell.warnings.size(), 1u);
  EXPECT_NE(mitchell.warnings[0].find("'mitchell' (negative lobes) is replaced by a Gaussian"), std::string::npos);
  EXPECT_THROW(load(dir, sceneXml(mesh, sensor(R"(<rfilter type="gaussian"><float name="stddev" value="0"/></rfilter>)"))), Error);
}

// Shape groups and instances: a group's shapes are not in the scene by themselves; each
// instance places them by its toWorld after theirs (here a triangle moved by 1 in the group,
// then by 10 and by 20), with their materials; errors for an instance without a known group.
TEST(Mitsuba, InstancesPlaceTheirGroupsShapes) {
  test::TempDir dir;
  const std::string group = R"(<shape type="shapegroup" id="g"><shape type="obj"><string name="filename" value="t.obj"/>
      <transform name="toWorld"><translate x="1"/></transform><bsdf type="diffuse"><rgb name="reflectance" value="0.2"/></bsdf></shape>
      <shape type="rectangle"><ref id="red"/></shape></shape>)";
  const std::string red = R"(<bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.8, 0.1, 0.1"/></bsdf>)";
  auto instance = [](const std::string& move) {
    return R"(<shape type="instance"><ref id="g"/><transform name="toWorld">)" + move + "</transform></shape>";
  };
  LoadedScene ls = load(dir, sceneXml(red + group + instance(R"(<translate x="10"/>)") + instance(R"(<translate y="20"/>)")));
  EXPECT_TRUE(ls.warnings.empty());
  const Scene& s = ls.scene;
  ASSERT_EQ(s.triangleCount(), 2u * (1u + 2u));  // nothing of the group by itself
  EXPECT_NEAR(s.vertex(0, 0).x, 11.f, 1e-5f);
  EXPECT_NEAR(s.vertex(3, 0).x, 1.f, 1e-5f);
  EXPECT_NEAR(s.vertex(3, 0).y, 20.f, 1e-5f);
  EXPECT_NEAR(s.material(0).kd.r, 0.2f, 1e-6f);
  EXPECT_NEAR(s.material(1).kd.r, 0.8f, 1e-6f);
  EXPECT_EQ(s.triMaterial[1], s.triMaterial[4]);  // the named bsdf, one material for both
  auto error = [&](const std::string& xml) { return loadError(dir, sceneXml(xml)); };
  // The instance's transform after the shape's: the triangle moved by 1 in x, then turned 90
  // degrees about z, puts its first vertex at (0, 1, 0) (the other order: (1, 0, 0)); a
  // mirroring instance keeps the rectangle's front (+z); one material for every instance; an
  // emitter in the group and a non-shape child are warnings.
  const std::string group2 = R"(<shape type="shapegroup" id="h"><shape type="obj"><string name="filename" value="t.obj"/>
      <transform name="toWorld"><translate x="1"/></transform></shape>
      <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape>
      <emitter type="point"/></shape>)";
  auto place = [](const std::string& move) {
    return R"(<shape type="instance"><ref id="h"/><transform name="toWorld">)" + move + "</transform></shape>";
  };
  LoadedScene turned = load(dir, sceneXml(group2 + place(R"(<rotate z="1" angle="90"/>)") + place(R"(<scale x="-1"/>)")));
  const Scene& ts = turned.scene;
  ASSERT_EQ(ts.triangleCount(), 2u * (1u + 2u));
  EXPECT_NEAR(ts.vertex(0, 0).x, 0.f, 1e-5f);
  EXPECT_NEAR(ts.vertex(0, 0).y, 1.f, 1e-5f);
  EXPECT_NEAR(ts.geometricNormal(4).z, 1.f, 1e-5f);  // the mirrored rectangle
  EXPECT_EQ(ts.triMaterial[1], ts.triMaterial[4]);
  int emitterWarnings = 0, childWarnings = 0;
  for (const std::string& w : turned.warnings) {
    emitterWarnings += w.find("an emitter in an instanced shapegroup") != std::string::npos;
    childWarnings += w.find("only shapes are instanced") != std::string::npos;
  }
  EXPECT_EQ(emitterWarnings, 1);  // once: the second instance reuses the material
  EXPECT_EQ(childWarnings, 2);
  EXPECT_NE(error(instance("")).find("no shapegroup with id 'g' before this instance"), std::string::npos);
  EXPECT_NE(error(R"(<shape type="instance"/>)").find("needs a <ref id>"), std::string::npos);
  EXPECT_NE(error(R"(<shape type="shapegroup"/>)").find("needs an id"), std::string::npos);
}

// A broken serialized file is one error naming it.
TEST(Mitsuba, BrokenSerializedMeshesAreErrorsNamingTheFile) {
  test::TempDir dir;
  SerializedMesh tri;
  tri.p = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  tri.tri = {0, 1, 2};
  const std::string good = serialized({tri});
  SerializedMesh outOfRange = tri;
  outOfRange.tri = {0, 1, 3};
  SerializedMesh badUv = tri;
  badUv.uv = {0, 0, 1, 0, std::nan(""), 1};
  SerializedMesh bomb = tri;  // a billion vertices claimed in a file of 60 bytes
  bomb.claimedVertices = uint64_t(1) << 29;
  std::string badHeader = good;
  badHeader[0] = 'x';
  std::string corrupt = good;
  corrupt[12] = char(corrupt[12] ^ 0x5a);
  std::string farTable = serialized({tri, tri});  // mesh 1's start 4 bytes before the file
  const uint64_t before = ~uint64_t(0) - 3;
  std::memcpy(farTable.data() + farTable.size() - 12, &before, 8);
  const std::pair<std::string, std::string> cases[] = {
      {good.substr(0, 20), "ends early"},
      {badHeader, "not a Mitsuba serialized mesh"},
      {corrupt, ""},  // whatever zlib or the check that meets it first says
      {serialized({outOfRange}), "triangle 0 has vertex 3 of 3"},
      {serialized({badUv}), "a texture coordinate is not finite"},
      {serialized({bomb}), "far more than its"},
      {good, "shapeIndex 1 but the file holds 1 mesh"},
      {farTable, "shapeIndex 1: does not start where its table says"},
  };
  for (const auto& [bytes, expect] : cases) {
    SCOPED_TRACE(expect);
    std::ofstream(dir.file("b.serialized"), std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    const int index = expect.rfind("shapeIndex", 0) == 0 ? 1 : 0;
    const std::string want = index ? expect.substr(expect.find(": ") + 2) : expect;
    try {
      load(dir, sceneXml(R"(<shape type="serialized"><string name="filename" value="b.serialized"/><integer name="shapeIndex" value=")" +
                         std::to_string(index) + "\"/></shape>"));
      FAIL() << "must fail";
    } catch (const Error& e) {
      std::string m = e.what();
      EXPECT_EQ(m.rfind(dir.file("b.serialized") + ": ", 0), 0u) << m;
      EXPECT_NE(m.find(want), std::string::npos) << m;
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
  }
}

// What plc does not support is one warning naming the element, and the scene still loads;
// with strict it is an error naming the file, the line and the element.
TEST(Mitsuba, UnsupportedFeaturesWarnOrFailWithStrict) {
  test::TempDir dir;
  std::string xml = sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/>
      <bsdf type="hair"/></shape><shape type="hair"/>)");
  LoadedScene ls = load(dir, xml);
  ASSERT_EQ(ls.warnings.size(), 2u);
  EXPECT_NE(ls.warnings[0].find("<bsdf type=\"hair\">: bsdf type 'hair' is not supported"), std::string::npos) << ls.warnings[0];
  EXPECT_NE(ls.warnings[1].find("shape type 'hair'"), std::string::npos) << ls.warnings[1];
  EXPECT_EQ(ls.scene.triangleCount(), 1u);
  try {
    load(dir, xml, true);
    FAIL() << "strict must fail";
  } catch (const Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind(dir.file("s.xml") + ": line ", 0), 0u) << m;
    EXPECT_NE(m.find(": <bsdf type=\"hair\">: bsdf type 'hair' is not supported"), std::string::npos) << m;
  }
}

// Mitsuba's checkerboard (color0 where floor(2u) and floor(2v), in Mitsuba's uv with v from
// the image's top, have the same parity) and a bitmap's nearest filter.
TEST(Mitsuba, CheckerboardAndNearestBitmaps) {
  test::TempDir dir;
  unsigned char px[6] = {255, 0, 0, 0, 0, 255};  // 2x1: red, blue
  ASSERT_NE(stbi_write_png(dir.file("rb.png").c_str(), 2, 1, 3, px, 6), 0);
  LoadedScene ls = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.9, 0.1, 0.1"/>
          <float name="uvscale" value="2"/></texture></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="rb.png"/>
          <string name="filterType" value="nearest"/></texture></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="rb.png"/></texture></bsdf></shape>)"));
  const Scene& s = ls.scene;
  EXPECT_TRUE(ls.warnings.empty()) << ls.warnings[0];
  const Texture& checker = s.textures[size_t(s.material(0).kdTexture)];
  for (float u = 0.01f; u < 1.f; u += 0.0731f)
    for (float v = 0.01f; v < 1.f; v += 0.0637f) {
      // Mitsuba's (u, 1 - v), scaled by uvscale 2.
      int cu = int(std::floor(2.f * 2.f * u)), cv = int(std::floor(2.f * 2.f * (1.f - v)));
      float expect = (cu + cv) % 2 == 0 ? 0.9f : 0.2f;
      EXPECT_FLOAT_EQ(checker.lookup(u, v).r, expect) << u << " " << v;
    }
  const Texture& nearest = s.textures[size_t(s.material(1).kdTexture)];
  const Texture& bilinear = s.textures[size_t(s.material(2).kdTexture)];
  EXPECT_TRUE(nearest.nearest);
  EXPECT_FALSE(bilinear.nearest);
  EXPECT_FLOAT_EQ(nearest.lookup(0.45f, 0.5f).r, 1.f);  // still the red texel just left of the middle
  EXPECT_FLOAT_EQ(nearest.lookup(0.55f, 0.5f).b, 1.f);
  EXPECT_LT(bilinear.lookup(0.45f, 0.5f).r, 0.9f);  // blended with the blue one
  // Mitsuba scales its own v, which runs down the image: vscale 0.5 shows the top half, red.
  unsigned char tb[6] = {255, 0, 0, 0, 0, 255};  // 1x2: red above blue
  ASSERT_NE(stbi_write_png(dir.file("tb.png").c_str(), 1, 2, 3, tb, 3), 0);
  LoadedScene half = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="tb.png"/>
          <string name="filterType" value="nearest"/><float name="vscale" value="0.5"/></texture></bsdf></shape>)"));
  const Texture& top = half.scene.textures[size_t(half.scene.material(0).kdTexture)];
  for (float v : {0.05f, 0.5f, 0.95f}) EXPECT_FLOAT_EQ(top.lookup(0.5f, v).r, 1.f) << v;
  // Wrap modes: wrapMode for both axes, wrapModeU/V for one; a bad name is an error.
  LoadedScene wrapped = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="tb.png"/>
          <string name="wrapMode" value="clamp"/><string name="wrapModeV" value="zero"/></texture></bsdf></shape>)"));
  const Texture& w = wrapped.scene.textures[size_t(wrapped.scene.material(0).kdTexture)];
  EXPECT_EQ(w.wrapU, Texture::Wrap::Clamp);
  EXPECT_EQ(w.wrapV, Texture::Wrap::Zero);
  EXPECT_FLOAT_EQ(w.lookup(0.5f, 1.5f).r, 0.f);
  EXPECT_THROW(load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="bitmap" name="reflectance"><string name="filename" value="tb.png"/>
          <string name="wrapMode" value="wrap"/></texture></bsdf></shape>)")),
               Error);
}

// What Mitsuba 3's own scenes use: to_uv on a texture (here a checkerboard scaled 8 x 4 and
// moved by a quarter in u, checked against Mitsuba's formula in its own (u, v)); top-level
// textures used through <ref name id> (loaded once); a textured alpha as its mean, with a
// warning; a textured specular reflectance per point; a bumpmap's scale; media ignored with warnings; a spectrum
// from a file.
TEST(Mitsuba, TextureReferencesToUvMediaAndSpectrumFiles) {
  test::TempDir dir;
  unsigned char px[6] = {255, 0, 0, 0, 0, 255};  // 2x1: red, blue
  ASSERT_NE(stbi_write_png(dir.file("rb.png").c_str(), 2, 1, 3, px, 6), 0);
  test::writeFile(dir.file("flat.spd"), "# a flat spectrum\n400 0.5\n500 0.5\n\n600 0.5\n700 0.5 # end\n");
  LoadedScene ls = load(dir, sceneXml(R"(
      <texture type="checkerboard" id="checks"><rgb name="color0" value="0.9, 0.1, 0.1"/>
        <transform name="to_uv"><scale x="8" y="4"/><translate x="0.25"/></transform></texture>
      <texture type="bitmap" id="rb"><string name="filename" value="rb.png"/></texture>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse"><ref name="reflectance" id="checks"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughplastic">
        <ref name="diffuse_reflectance" id="checks"/><ref name="alpha" id="rb"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughconductor">
        <ref name="specular_reflectance" id="rb"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="bumpmap"><ref id="rb"/>
        <float name="scale" value="0.5"/><bsdf type="diffuse"/></bsdf>
        <ref name="interior" id="fog"/><medium type="homogeneous" name="exterior"/></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <spectrum name="reflectance" filename="flat.spd"/></bsdf></shape>)"));
  const Scene& s = ls.scene;
  const Texture& checker = s.textures[size_t(s.material(0).kdTexture)];
  EXPECT_EQ(s.material(1).kdTexture, s.material(0).kdTexture);  // one texture for both references
  // A general to_uv (a turn, a stretch and a move in v too) against Mitsuba's formula.
  LoadedScene turned = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse">
        <texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.9, 0.1, 0.1"/>
          <transform name="to_uv"><rotate z="1" angle="30"/><scale x="3" y="5"/><translate x="0.1" y="0.35"/></transform>
        </texture></bsdf></shape>)"));
  const Texture& general = turned.scene.textures[size_t(turned.scene.material(0).kdTexture)];
  const float c30 = std::cos(kPi / 6.f), s30 = std::sin(kPi / 6.f);
  for (float u = 0.01f; u < 1.f; u += 0.0731f)
    for (float v = 0.01f; v < 1.f; v += 0.0637f) {
      float mu = u, mv = 1.f - v;  // Mitsuba's (u, v): turned, stretched, moved
      float um = 3.f * (c30 * mu - s30 * mv) + 0.1f, vm = 5.f * (s30 * mu + c30 * mv) + 0.35f;
      int cu = int(std::floor(2.f * um)), cv = int(std::floor(2.f * vm));
      float expect = ((cu + cv) % 2 + 2) % 2 == 0 ? 0.9f : 0.2f;
      // Away from the checks' edges (float rounding may fall either side).
      float du = 2.f * um - std::floor(2.f * um), dv = 2.f * vm - std::floor(2.f * vm);
      if (du < 0.01f || du > 0.99f || dv < 0.01f || dv > 0.99f) continue;
      EXPECT_FLOAT_EQ(general.lookup(u, v).r, expect) << u << " " << v;
    }
  for (float u = 0.01f; u < 1.f; u += 0.0731f)
    for (float v = 0.01f; v < 1.f; v += 0.0637f) {
      // Mitsuba's (u, 1 - v) through to_uv, then its checkerboard.
      float um = 8.f * u + 0.25f, vm = 4.f * (1.f - v);
      int cu = int(std::floor(2.f * um)), cv = int(std::floor(2.f * vm));
      EXPECT_FLOAT_EQ(checker.lookup(u, v).r, (cu + cv) % 2 == 0 ? 0.9f : 0.2f) << u << " " << v;
    }
  // The red-blue image as alpha: read per point, its luminance (Mitsuba's eval_1), whose mean
  // the material keeps.
  EXPECT_TRUE(s.material(1).metallicRoughness);
  EXPECT_NEAR(s.material(1).alpha, (0.2126f + 0.0722f) / 2.f, 1e-4f);
  // The conductor's specular reflectance is the texture (per point).
  EXPECT_GE(s.material(2).ksTexture, 0);
  EXPECT_FLOAT_EQ(s.material(2).ks.r, 1.f);
  EXPECT_GE(s.material(3).bumpTexture, 0);
  EXPECT_FLOAT_EQ(s.material(3).bumpScale, 0.5f);
  // A flat spectrum of 0.5: Mitsuba's (1.20, 0.95, 0.91) times 0.5, about.
  EXPECT_GT(s.material(4).kd.r, s.material(4).kd.b);
  EXPECT_NEAR(s.material(4).kd.g, 0.5f * 0.95f, 0.05f);
  int textured = 0, media = 0;
  for (const std::string& w : ls.warnings) {
    textured += w.find("a texture is not supported for this parameter") != std::string::npos;
    media += w.find("participating media are not supported") != std::string::npos;
  }
  EXPECT_EQ(textured, 0) << ls.warnings.size();  // the alpha is read per point
  EXPECT_EQ(media, 2);
  EXPECT_EQ(ls.warnings.size(), 2u);
}

// A textured specular reflectance at a point: the factor (a scale texture's 0.5) times the
// texel at the point's (u, v), in the BSDF the renderers build there (surfaceBsdf).
TEST(Mitsuba, TexturedSpecularReflectanceAtAPoint) {
  test::TempDir dir;
  unsigned char px[12] = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};  // 2x2: red green / blue white
  ASSERT_NE(stbi_write_png(dir.file("q.png").c_str(), 2, 2, 3, px, 6), 0);
  LoadedScene ls = load(dir, sceneXml(R"(<shape type="rectangle"><bsdf type="roughconductor">
      <texture type="scale" name="specularReflectance"><float name="scale" value="0.5"/>
        <texture type="bitmap" name="texture"><string name="filename" value="q.png"/>
          <string name="filterType" value="nearest"/></texture></texture></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_GE(s.material(0).ksTexture, 0);
  for (size_t t = 0; t < s.triangleCount(); ++t)
    for (Vec2f b : {Vec2f{0.1f, 0.1f}, Vec2f{0.8f, 0.1f}, Vec2f{0.1f, 0.8f}}) {
      SurfacePoint sp{};
      sp.material = &s.material(t);
      sp.prim = uint32_t(t);
      sp.ng = sp.ns = s.geometricNormal(t);
      Hit hit;
      hit.prim = uint32_t(t);
      hit.b1 = b.x;
      hit.b2 = b.y;
      Vec2f uv = s.uvAt(t, b.x, b.y);
      RGB want = s.textures[size_t(s.material(0).ksTexture)].lookup(uv.x, uv.y) * 0.5f;
      RGB got = specularAt(s, sp, hit);
      EXPECT_FLOAT_EQ(got.r, want.r);
      EXPECT_FLOAT_EQ(got.g, want.g);
      EXPECT_FLOAT_EQ(got.b, want.b);
      EXPECT_NEAR(std::max(got.r, std::max(got.g, got.b)), 0.5f, 1e-6f);  // one texel, not a blend
      Bsdf bsdf = surfaceBsdf(s, sp, hit, sp.ng);
      EXPECT_FLOAT_EQ(bsdf.ks.g, want.g);
    }
}

// References that loop (a texture or a bsdf that refers to itself, two that refer to each
// other) are one error, not a crash; a top-level texture first loaded inside a texture reduced
// to its mean (and so dropped) is loaded again where it is used later.
TEST(Mitsuba, LoopingReferencesAreErrorsAndMeansKeepTheirReferencesValid) {
  test::TempDir dir;
  auto error = [&](const std::string& xml) { return loadError(dir, sceneXml(xml)); };
  const std::string mesh = R"(<shape type="obj"><string name="filename" value="t.obj"/>)";
  EXPECT_NE(error(R"(<texture type="checkerboard" id="a"><ref name="color0" id="a"/></texture>)" + mesh +
                  R"(<bsdf type="diffuse"><ref name="reflectance" id="a"/></bsdf></shape>)")
                .find("nested more than 64 deep"),
            std::string::npos);
  EXPECT_NE(error(R"(<bsdf type="twosided" id="x"><ref id="x"/></bsdf>)" + mesh + R"(<ref id="x"/></shape>)")
                .find("nested more than 64 deep"),
            std::string::npos);
  unsigned char px[6] = {255, 0, 0, 0, 0, 255};
  ASSERT_NE(stbi_write_png(dir.file("rb.png").c_str(), 2, 1, 3, px, 6), 0);
  LoadedScene ls = load(dir, sceneXml(R"(<texture type="bitmap" id="rb"><string name="filename" value="rb.png"/></texture>)" +
                                      mesh + R"(<bsdf type="roughconductor"><texture type="scale" name="alpha">
        <float name="scale" value="0.5"/><ref name="texture" id="rb"/></texture></bsdf></shape>)" +
                                      mesh + R"(<bsdf type="diffuse"><ref name="reflectance" id="rb"/></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_GE(s.material(1).kdTexture, 0);
  ASSERT_LT(size_t(s.material(1).kdTexture), s.textures.size());
  EXPECT_EQ(s.textures[size_t(s.material(1).kdTexture)].width, 2);
  EXPECT_NEAR(s.material(0).alpha, 0.5f * (0.2126f + 0.0722f) / 2.f, 1e-4f);  // the luminance's mean, scaled
}

// A textured alpha (Mitsuba's rough BSDFs) is read per point: the texture's luminance times
// its scale at each texel's centre, the conductor keeping its own index (no base colour metal).
TEST(Mitsuba, TexturedAlphaIsReadPerPoint) {
  test::TempDir dir;
  unsigned char px[2] = {51, 204};  // 0.2 and 0.8 (raw)
  ASSERT_NE(stbi_write_png(dir.file("a.png").c_str(), 2, 1, 1, px, 2), 0);
  LoadedScene ls = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughconductor">
      <string name="material" value="Au"/><string name="distribution" value="ggx"/><texture type="scale" name="alpha">
      <float name="scale" value="0.5"/><texture type="bitmap"><string name="filename" value="a.png"/><boolean name="raw" value="true"/>
      </texture></texture></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_TRUE(s.material(0).metallicRoughness);
  EXPECT_TRUE(ls.warnings.empty());
  for (auto [u, want] : {std::pair{0.25f, 0.1f}, std::pair{0.75f, 0.4f}}) {
    Vec3f p = s.pointAt(0, u, 0.1f);
    Ray ray{Vec3f{p.x, p.y, 1.f}, Vec3f{0, 0, -1}};
    Hit hit{1.f, 0, u, 0.1f};
    RGB kd;
    BsdfParams at = metallicRoughnessAt(s, surfacePoint(s, ray, hit), hit, kd);
    EXPECT_EQ(at.type, BsdfType::Conductor);
    EXPECT_EQ(at.distribution, Microfacet::GGX);
    EXPECT_NEAR(at.alpha, want, 1e-3f) << u;
    EXPECT_FLOAT_EQ(at.etaC.r, s.material(0).etaC.r);  // gold's index, not a base colour's
  }
  // Beside a textured specular reflectance, which the point reads too.
  LoadedScene ks = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughconductor">
      <texture type="bitmap" name="alpha"><string name="filename" value="a.png"/><boolean name="raw" value="true"/></texture>
      <texture type="bitmap" name="specularReflectance"><string name="filename" value="a.png"/><boolean name="raw" value="true"/></texture>
      </bsdf></shape>)"));
  ASSERT_TRUE(ks.scene.material(0).metallicRoughness);
  EXPECT_TRUE(ks.warnings.empty());
  for (auto [u, want] : {std::pair{0.25f, 0.2f}, std::pair{0.75f, 0.8f}}) {
    Vec3f p = ks.scene.pointAt(0, u, 0.1f);
    Ray ray{Vec3f{p.x, p.y, 1.f}, Vec3f{0, 0, -1}};
    Hit hit{1.f, 0, u, 0.1f};
    RGB kd;
    BsdfParams at = metallicRoughnessAt(ks.scene, surfacePoint(ks.scene, ray, hit), hit, kd);
    EXPECT_NEAR(at.alpha, want, 1e-3f) << u;
    EXPECT_NEAR(at.ks.g, want, 1e-3f) << u;
  }
}

// Mitsuba's mixtures of BSDFs are mixtures (Material::mixA, mixB: each point draws one
// component by its weight): blendbsdf's (1 - w) first + w second, mixturebsdf's weights as a
// chain of two-way mixtures, the rest of weights below 1 absorbed. A coating over a diffuse
// BSDF is plc's plastic.
TEST(Mitsuba, BlendsAreMixturesAndCoatingsOverDiffuseArePlastic) {
  test::TempDir dir;
  LoadedScene ls = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="blendbsdf">
        <float name="weight" value="0.8"/><bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="mixturebsdf">
        <string name="weights" value="0.2, 0.5, 0.3"/><bsdf type="diffuse"/><bsdf type="dielectric"/>
        <bsdf type="conductor"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="coating">
        <float name="intIOR" value="1.6"/><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.4, 0.6"/></bsdf></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="roughcoating">
        <float name="alpha" value="0.3"/><bsdf type="diffuse"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="blendbsdf">
        <float name="weight" value="0"/><bsdf type="plastic"/><bsdf type="diffuse"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="mixturebsdf">
        <string name="weights" value="0.25, 0.25"/><bsdf type="diffuse"/><bsdf type="conductor"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="bumpmap">
        <texture type="checkerboard"/><bsdf type="blendbsdf"><bsdf type="diffuse"/><bsdf type="plastic"/></bsdf></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="coating">
        <bsdf type="blendbsdf"><bsdf type="diffuse"/><bsdf type="plastic"/></bsdf></bsdf></shape>)"));
  const Scene& s = ls.scene;
  auto part = [&](int i) -> const Material& { return s.materials[size_t(i)]; };
  // The probability that a point of material m draws a component for which `is` holds.
  using Pred = std::function<bool(const Material&)>;
  std::function<double(const Material&, const Pred&)> share = [&](const Material& m, const Pred& is) -> double {
    if (!m.mixed()) return is(m) ? 1.0 : 0.0;
    return (1.0 - m.mixWeight) * share(part(m.mixA), is) + m.mixWeight * share(part(m.mixB), is);
  };
  auto chance = [&](const Material& m, BsdfType t) { return share(m, [t](const Material& c) { return c.type == t; }); };
  const Material& blend = s.material(0);
  ASSERT_TRUE(blend.mixed());
  EXPECT_FLOAT_EQ(blend.mixWeight, 0.8f);
  EXPECT_EQ(part(blend.mixA).type, BsdfType::Phong);
  EXPECT_EQ(part(blend.mixB).type, BsdfType::Conductor);
  const Material& mixture = s.material(1);
  ASSERT_TRUE(mixture.mixed());
  EXPECT_NEAR(chance(mixture, BsdfType::Phong), 0.2, 1e-6);
  EXPECT_NEAR(chance(mixture, BsdfType::Dielectric), 0.5, 1e-6);
  EXPECT_NEAR(chance(mixture, BsdfType::Conductor), 0.3, 1e-6);
  const Material& coat = s.material(2);
  EXPECT_EQ(coat.type, BsdfType::Plastic);
  EXPECT_NEAR(coat.eta, 1.6f / 1.000277f, 1e-5f);
  // Mitsuba's coating loses what the coat reflects back inside; plastic sums it (Kd / (1 - Fdr)).
  EXPECT_NEAR(coat.kd.b, 0.6f * (1.f - diffuseFresnelReflectance(1.000277f / 1.6f)), 1e-5f);
  EXPECT_FLOAT_EQ(coat.alpha, 0.f);
  EXPECT_EQ(s.material(3).type, BsdfType::Plastic);
  EXPECT_FLOAT_EQ(s.material(3).alpha, 0.3f);
  EXPECT_FALSE(s.material(4).mixed());  // weight 0: the first alone
  EXPECT_EQ(s.material(4).type, BsdfType::Plastic);
  // Weights summing to 0.5: half the points absorb (black Phong).
  const Material& half = s.material(5);
  EXPECT_NEAR(chance(half, BsdfType::Conductor), 0.25, 1e-6);
  EXPECT_NEAR(share(half, [](const Material& c) { return c.type == BsdfType::Phong && isBlack(c.kd) && isBlack(c.ks); }), 0.5,
              1e-6);
  // A bump map over a mixture bumps both components; a coating over one is not supported.
  const Material& bumped = s.material(6);
  ASSERT_TRUE(bumped.mixed());
  EXPECT_GE(part(bumped.mixA).bumpTexture, 0);
  EXPECT_EQ(part(bumped.mixA).bumpTexture, part(bumped.mixB).bumpTexture);
  EXPECT_TRUE(s.material(7).mixed());
  // The coating over a mixture warns; no mixture does.
  std::vector<std::string> coating;
  for (const std::string& w : ls.warnings)
    if (w.find("coating over a non-diffuse") != std::string::npos) coating.push_back(w);
  EXPECT_EQ(coating.size(), 1u);
  for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("not supported: its nested"), std::string::npos) << w;
}

// How often surface points of `s`'s triangle 0 at barycentrics (b1, b2), reached by n random
// rays, draw a material whose type is t (SurfacePoint::material, a mixture's component).
double drawnShare(const Scene& s, float b1, float b2, BsdfType t, int n) {
  Pcg32 rng;
  rng.seed(7, 11);
  Vec3f p = s.pointAt(0, b1, b2);
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    Vec3f o{p.x + rng.next() - 0.5f, p.y + rng.next() - 0.5f, 1.f + rng.next()};
    Ray ray{o, normalize(p - o)};
    Hit hit{length(p - o), 0, b1, b2};
    SurfacePoint a = surfacePoint(s, ray, hit), again = surfacePoint(s, ray, hit);
    EXPECT_EQ(a.material, again.material);  // the same ray draws the same component
    BsdfType at = a.material->type;
    if (a.material->metallicRoughness) {  // metal or not is drawn where the BSDF is made
      RGB kd;
      at = metallicRoughnessAt(s, a, hit, kd).type;
    }
    hits += at == t;
  }
  return double(hits) / n;
}

// A mixture's points draw its components by the weight at the point: a textured blend weight
// (a bitmap of 0 and 1, scaled by 0.4) gives the second component at 40% of the draws on the
// texture's bright half and never on its dark half.
TEST(Mitsuba, MixturesDrawTheirComponentsByTheWeightAtThePoint) {
  test::TempDir dir;
  unsigned char px[2] = {0, 255};
  ASSERT_NE(stbi_write_png(dir.file("w.png").c_str(), 2, 1, 1, px, 2), 0);
  LoadedScene ls = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="blendbsdf">
        <texture type="scale" name="weight"><float name="scale" value="0.4"/>
          <texture type="bitmap"><string name="filename" value="w.png"/></texture></texture>
        <bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="blendbsdf">
        <float name="weight" value="0.7"/><bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_TRUE(s.material(0).mixed());
  ASSERT_GE(s.material(0).mixWeightTexture, 0);
  const int n = 20000;  // a share's standard error at most 0.0035
  EXPECT_NEAR(drawnShare(s, 0.75f, 0.2f, BsdfType::Conductor, n), 0.4, 0.015);  // u = 0.75: texel 1
  EXPECT_EQ(drawnShare(s, 0.25f, 0.5f, BsdfType::Conductor, n), 0.0);           // u = 0.25: texel 0
  Scene flat = s;
  flat.triMaterial[0] = flat.triMaterial[1];  // the constant weight 0.7
  EXPECT_NEAR(drawnShare(flat, 0.3f, 0.3f, BsdfType::Conductor, n), 0.7, 0.015);
  // A weight's scale is not clamped: 2 x 0.3 is 0.6. A mixturebsdf of 100 bsdfs (one conductor
  // of weight 0.3, the rest diffuse) is a balanced tree: every draw ends on a bsdf.
  std::string many;
  for (int i = 0; i < 99; ++i) many += R"(<bsdf type="diffuse"/>)";
  std::string weights = "0.3";
  for (int i = 0; i < 99; ++i) weights += ", " + std::to_string(0.7 / 99);
  LoadedScene more = load(dir, sceneXml(R"(
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="blendbsdf">
        <texture type="scale" name="weight"><float name="scale" value="2"/>
          <texture type="checkerboard"><float name="color0" value="0.3"/><float name="color1" value="0.3"/></texture></texture>
        <bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="mixturebsdf">
        <string name="weights" value=")" + weights + R"("/><bsdf type="conductor"/>)" + many + "</bsdf></shape>"));
  EXPECT_NEAR(drawnShare(more.scene, 0.3f, 0.3f, BsdfType::Conductor, n), 0.6, 0.015);
  Scene hundred = more.scene;
  hundred.triMaterial[0] = hundred.triMaterial[1];
  EXPECT_LE(hundred.material(0).mixDepth, 7);
  EXPECT_NEAR(drawnShare(hundred, 0.3f, 0.3f, BsdfType::Conductor, n), 0.3, 0.015);
  EXPECT_NEAR(drawnShare(hundred, 0.3f, 0.3f, BsdfType::Phong, n), 0.7, 0.015);  // none stays on a mixture
  // Blends nested deeper than 64 are an error (Mitsuba's nesting limit says so first).
  std::string deep = R"(<bsdf type="diffuse"/>)";
  for (int i = 0; i < 70; ++i) deep = R"(<bsdf type="blendbsdf"><bsdf type="diffuse"/>)" + deep + "</bsdf>";
  std::string e = loadError(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/>)" + deep + "</shape>"));
  EXPECT_NE(e.find("deep"), std::string::npos) << e;
}

// Mitsuba 3's principled BSDF is read as glTF's metallic-roughness material: rough plastic
// (GGX, alpha roughness^2) of index eta, or specular's, over base_color; a point is a
// conductor of F0 base_color with probability metallic, and glass transmitting
// sqrt(base_color) with probability (1 - metallic) spec_trans.
TEST(Mitsuba, PrincipledIsTheMetallicRoughnessModel) {
  test::TempDir dir;
  auto shape = [](const std::string& params) {
    return R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="principled">)" + params + "</bsdf></shape>";
  };
  {
    LoadedScene ls = load(dir, sceneXml(shape("")));  // Mitsuba's defaults
    const Material& m = ls.scene.material(0);
    EXPECT_EQ(m.type, BsdfType::Plastic);
    EXPECT_EQ(m.distribution, Microfacet::GGX);
    EXPECT_FLOAT_EQ(m.eta, 1.5f);  // specular 0.5: F0 0.04
    EXPECT_FLOAT_EQ(m.kd.g, 0.5f);
    EXPECT_FLOAT_EQ(m.alpha, 0.25f);
    EXPECT_FLOAT_EQ(m.disneyRoughness, 0.5f);  // Disney's diffuse base, of the roughness
    EXPECT_FALSE(m.metallicRoughness);
    EXPECT_FALSE(m.twoSided);
    EXPECT_TRUE(ls.warnings.empty());
  }
  {
    LoadedScene ls = load(dir, sceneXml(shape(R"(<float name="specular" value="0.8"/><float name="roughness" value="0.3"/>
        <float name="anisotropic" value="0.5"/>)")));
    const Material& m = ls.scene.material(0);
    EXPECT_NEAR(m.eta, 2.0 / (1.0 - std::sqrt(0.064)) - 1.0, 1e-5);
    const float aspect = std::sqrt(1.f - 0.45f);  // Mitsuba's alphas along dp/du and dp/dv
    EXPECT_NEAR(m.alpha, 0.09f / aspect, 1e-6f);
    EXPECT_NEAR(m.alphaV, 0.09f * aspect, 1e-6f);
  }
  {
    LoadedScene ls = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="twosided">
        <bsdf type="principled"><rgb name="base_color" value="0.9, 0.6, 0.3"/><float name="metallic" value="1"/></bsdf></bsdf></shape>)"));
    const Material& m = ls.scene.material(0);
    EXPECT_EQ(m.type, BsdfType::Conductor);
    EXPECT_TRUE(m.twoSided);
    EXPECT_NEAR(m.etaC.r, etaForReflectance(0.9f), 1e-6f);
    EXPECT_NEAR(m.etaC.b, etaForReflectance(0.3f), 1e-6f);
  }
  {
    LoadedScene ls = load(dir, sceneXml(shape(R"(<rgb name="base_color" value="0.81, 0.64, 0.25"/><float name="spec_trans" value="1"/>
        <float name="eta" value="1.33"/><float name="roughness" value="0"/>)")));
    const Material& m = ls.scene.material(0);
    EXPECT_EQ(m.type, BsdfType::Dielectric);
    EXPECT_FLOAT_EQ(m.eta, 1.33f);
    EXPECT_NEAR(m.kt.r, 0.9f, 1e-6f);
    EXPECT_NEAR(m.kt.b, 0.5f, 1e-6f);
  }
  // Per point: metallic 0.2 and spec_trans 0.5 are metal at 20% of the points, glass at 40%
  // and plastic at 40%.
  LoadedScene ls = load(dir, sceneXml(shape(R"(<float name="metallic" value="0.2"/><float name="spec_trans" value="0.5"/>)")));
  ASSERT_TRUE(ls.scene.material(0).mixed());
  const int n = 20000;  // a share's standard error at most 0.0035
  EXPECT_NEAR(drawnShare(ls.scene, 0.3f, 0.3f, BsdfType::Conductor, n), 0.2, 0.015);
  EXPECT_NEAR(drawnShare(ls.scene, 0.3f, 0.3f, BsdfType::RoughDielectric, n), 0.4, 0.015);
  EXPECT_NEAR(drawnShare(ls.scene, 0.3f, 0.3f, BsdfType::Plastic, n), 0.4, 0.015);
  // A textured metallic (a bitmap of 0 and 1, scaled by 0.5) is read per point.
  unsigned char px[2] = {0, 255};
  ASSERT_NE(stbi_write_png(dir.file("m.png").c_str(), 2, 1, 1, px, 2), 0);
  LoadedScene tex = load(dir, sceneXml(shape(R"(<texture type="scale" name="metallic"><float name="scale" value="0.5"/>
      <texture type="bitmap"><string name="filename" value="m.png"/></texture></texture>)")));
  ASSERT_TRUE(tex.scene.material(0).metallicRoughness);
  EXPECT_NEAR(drawnShare(tex.scene, 0.75f, 0.2f, BsdfType::Conductor, n), 0.5, 0.015);
  EXPECT_EQ(drawnShare(tex.scene, 0.25f, 0.5f, BsdfType::Conductor, n), 0.0);
  // What plc does not model is a warning (--strict: an error); eta and specular together, as
  // in Mitsuba, an error.
  LoadedScene sheen = load(dir, sceneXml(shape(R"(<float name="sheen" value="0.3"/><float name="clearcoat" value="0"/>)")));
  ASSERT_EQ(sheen.warnings.size(), 1u);
  EXPECT_NE(sheen.warnings[0].find("sheen"), std::string::npos) << sheen.warnings[0];
  EXPECT_THROW(load(dir, sceneXml(shape(R"(<float name="sheen" value="0.3"/>)")), true), Error);
  std::string e = loadError(dir, sceneXml(shape(R"(<float name="eta" value="1.4"/><float name="specular" value="0.5"/>)")));
  EXPECT_NE(e.find("not both"), std::string::npos) << e;
  // A transmitting principled of specular 0 is of Mitsuba's specular 1e-3.
  LoadedScene clear = load(dir, sceneXml(shape(R"(<float name="specular" value="0"/><float name="spec_trans" value="1"/>)")));
  EXPECT_NEAR(clear.scene.material(0).eta, 2.0 / (1.0 - std::sqrt(0.08e-3)) - 1.0, 1e-5);
}

// A principled's float textures give their luminance, as Mitsuba's eval_1 does (a pure green
// image's metallic is 0.7152, a pure blue one's roughness 0.0722), and the colour texture that
// they refer to is left as it is. A constant metallic between 0 and 1 keeps Mitsuba's
// anisotropic alphas (a mixture of the plastic and the metal).
TEST(Mitsuba, PrincipledTexturesAreReadAsTheirLuminance) {
  test::TempDir dir;
  unsigned char green[3] = {0, 255, 0}, blue[3] = {0, 0, 255};
  ASSERT_NE(stbi_write_png(dir.file("g.png").c_str(), 1, 1, 3, green, 3), 0);
  ASSERT_NE(stbi_write_png(dir.file("b.png").c_str(), 1, 1, 3, blue, 3), 0);
  LoadedScene ls = load(dir, sceneXml(R"(<texture type="bitmap" id="g"><string name="filename" value="g.png"/><boolean name="raw" value="true"/></texture>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="principled"><ref name="metallic" id="g"/>
        <texture type="bitmap" name="roughness"><string name="filename" value="b.png"/><boolean name="raw" value="true"/></texture></bsdf></shape>
      <shape type="obj"><string name="filename" value="t.obj"/><bsdf type="diffuse"><ref name="reflectance" id="g"/></bsdf></shape>)"));
  const Scene& s = ls.scene;
  ASSERT_TRUE(s.material(0).metallicRoughness);
  EXPECT_NEAR(drawnShare(s, 0.3f, 0.3f, BsdfType::Conductor, 20000), 0.7152, 0.015);
  Vec3f p = s.pointAt(0, 0.3f, 0.3f);
  int plastics = 0;
  for (int i = 0; i < 64; ++i) {  // rays that draw the metal and rays that draw the plastic
    Ray ray{Vec3f{p.x + 0.01f * float(i), p.y, 1.f}, normalize(p - Vec3f{p.x + 0.01f * float(i), p.y, 1.f})};
    Hit hit{length(p - ray.o), 0, 0.3f, 0.3f};
    RGB kd;
    BsdfParams at = metallicRoughnessAt(s, surfacePoint(s, ray, hit), hit, kd);
    EXPECT_NEAR(at.alpha, alphaFromRoughness(0.0722f), 1e-4f);
    if (at.type == BsdfType::Plastic) {
      ++plastics;
      EXPECT_NEAR(at.disneyRoughness, 0.0722f, 1e-4f);  // the base's roughness per point
    }
  }
  EXPECT_GT(plastics, 0);
  const Material& diffuse = s.material(1);  // the shared texture is still green
  ASSERT_GE(diffuse.kdTexture, 0);
  EXPECT_FLOAT_EQ(s.textures[size_t(diffuse.kdTexture)].texels[0].g, 1.f);
  EXPECT_FLOAT_EQ(s.textures[size_t(diffuse.kdTexture)].texels[0].r, 0.f);
  // Anisotropy with a constant metallic: both components keep Mitsuba's alphas.
  LoadedScene an = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="principled">
      <float name="metallic" value="0.5"/><float name="anisotropic" value="0.8"/><float name="roughness" value="0.5"/></bsdf></shape>)"));
  const Material& mix = an.scene.material(0);
  ASSERT_TRUE(mix.mixed());
  const float aspect = std::sqrt(1.f - 0.72f);
  for (int c : {mix.mixA, mix.mixB}) {
    EXPECT_NEAR(an.scene.materials[size_t(c)].alpha, 0.25f / aspect, 1e-6f);
    EXPECT_NEAR(an.scene.materials[size_t(c)].alphaV, 0.25f * aspect, 1e-6f);
  }
  EXPECT_TRUE(an.warnings.empty());
  EXPECT_NEAR(drawnShare(an.scene, 0.3f, 0.3f, BsdfType::Conductor, 20000), 0.5, 0.015);
  // Where metal or not is read per point (a metal's textured base colour), anisotropy is warned.
  LoadedScene per = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/><bsdf type="principled">
      <float name="metallic" value="1"/><float name="anisotropic" value="0.8"/>
      <texture type="bitmap" name="base_color"><string name="filename" value="g.png"/></texture></bsdf></shape>)"));
  ASSERT_EQ(per.warnings.size(), 1u);
  EXPECT_NE(per.warnings[0].find("anisotropic"), std::string::npos) << per.warnings[0];
}

// Mitsuba's thinlens: depth of field, its two parameters required.
TEST(Mitsuba, ThinLensSensor) {
  test::TempDir dir;
  std::string sensor = R"(<sensor type="thinlens"><float name="fov" value="40"/><float name="apertureRadius" value="0.05"/>
      <float name="focusDistance" value="4.5"/><transform name="toWorld"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/>
      </transform></sensor>)";
  LoadedScene ls = load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>)", sensor));
  EXPECT_FLOAT_EQ(ls.scene.camera.lensRadius, 0.05f);
  EXPECT_FLOAT_EQ(ls.scene.camera.focusDistance, 4.5f);
  for (const std::string& w : ls.warnings) EXPECT_EQ(w.find("sensor"), std::string::npos) << w;
  std::string noFocus = R"(<sensor type="thinlens"><float name="apertureRadius" value="0.05"/></sensor>)";
  EXPECT_THROW(load(dir, sceneXml(R"(<shape type="obj"><string name="filename" value="t.obj"/></shape>)", noFocus)), Error);
}

}  // namespace
}  // namespace plc
