#pragma once
// Loads a plc scene: a JSON file that references Wavefront OBJ/MTL files.
#include <nlohmann/json.hpp>
#include <string>

#include "scene/scene.h"

namespace plc {

struct LoadedScene {
  Scene scene;
  nlohmann::json renderDefaults = nlohmann::json::object();  // the scene's "render" block
  std::vector<std::string> files;  // every file read (scene, OBJ, MTL, textures), for hashing
  std::vector<std::string> warnings;  // "<file>: <doubt>" about a valid scene
};

// Throws plc::Error with one line "<file>: <problem>" on any bad input.
// A file ending in .xml is a Mitsuba scene (loadMitsubaScene), .gltf or .glb a glTF one;
// strict applies to them.
LoadedScene loadScene(const std::string& path, bool strict = false);

// Throws plc::Error naming path unless 1 <= width, height <= kMaxResolution.
void checkResolution(const std::string& path, int width, int height);

// Loads an image as linear RGB texels: EXR, PFM and Radiance HDR as they are, 8-bit formats
// (stb_image's: PNG, JPEG, ...) as sRGB. Errors name `referrer` or the image file.
// srgb false: 8-bit values are linear (Mitsuba's gamma 1).
void loadTexture(const std::string& referrer, const std::string& texPath, Texture& tex, bool srgb = true);

// loadTexture into a new texture of the scene, the file recorded in files (if given): its
// index in scene.textures. The caller has checked that the file exists (its error names
// where the file was asked for).
int addTexture(Scene& scene, const std::string& referrer, const std::string& file, std::vector<std::string>* files,
               bool srgb = true);

// A glTF 2.0 file (.gltf, .glb; scene/gltf_loader.cpp) as a whole scene, or its meshes and
// materials appended to a scene (a JSON scene's mesh); what is not supported is a warning
// (an error with strict).
LoadedScene loadGltfScene(const std::string& path, bool strict = false);
void appendGltf(Scene& scene, const std::string& path, std::vector<std::string>* warnings);

// A Mitsuba scene file (scene/mitsuba_loader.cpp); strict turns its warnings into errors.
LoadedScene loadMitsubaScene(const std::string& path, bool strict = false);

// Loads an environment map (any loadTexture format) into env's texels.
void loadEnvironmentMap(const std::string& referrer, const std::string& file, EnvironmentLight& env);

// Loads one OBJ (and its MTL files and textures) and appends it to the scene.
void appendObj(Scene& scene, const std::string& objPath, std::vector<std::string>* filesRead = nullptr);

// Appends mesh `shapeIndex` of a Mitsuba `serialized` file (scene/serialized_mesh.cpp): its
// normals (if it has them) and texture coordinates (turned to plc's v up).
void appendSerialized(Scene& scene, const std::string& file, int shapeIndex);

}  // namespace plc
