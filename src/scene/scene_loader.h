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
LoadedScene loadScene(const std::string& path);

// Throws plc::Error naming path unless 1 <= width, height <= 16384.
void checkResolution(const std::string& path, int width, int height);

// Loads an sRGB 8-bit image (stb_image formats) as linear RGB; errors name `referrer`.
void loadTexture(const std::string& referrer, const std::string& texPath, Texture& tex);

// Loads an environment map (EXR, PFM or Radiance HDR linear; 8-bit formats as sRGB) into
// env's texels; errors name the image file.
void loadEnvironmentMap(const std::string& referrer, const std::string& file, EnvironmentLight& env);

// Loads one OBJ (and its MTL files and textures) and appends it to the scene.
void appendObj(Scene& scene, const std::string& objPath, std::vector<std::string>* filesRead = nullptr);

}  // namespace plc
