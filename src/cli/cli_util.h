#pragma once
// Pieces the plc subcommands share.
#include <cstddef>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "render/lightcuts_renderer.h"
#include "render/pass_renderer.h"
#include "scene/scene_loader.h"

namespace plc::cli {

// Checks an output image path and creates its directory.
void prepareOutput(const std::string& path);

// loadScene, printing its warnings ("plc: warning: ...") on stderr.
LoadedScene loadSceneWithWarnings(const std::string& path, bool strict = false);

// "1.5G", "512M", "64k", "1000000": bytes. Throws plc::Error on anything else.
size_t parseByteSize(const std::string& text);

// Peak resident memory of this process so far (VmHWM), 0 if unknown.
size_t peakRssBytes();

// Applies --width/--height to the scene's camera.
void applyResolution(const RenderOptions& opt, Scene& scene);

struct RendererSetup {
  std::unique_ptr<PassRenderer> renderer;
  LightcutsRenderer* lightcuts = nullptr;  // set for the lightcuts and vpl integrators
};

// The integrator that the options name; --memory-budget chooses the VPL count.
RendererSetup makeRenderer(const RenderOptions& opt, const Scene& scene, const Tracer& tracer, int threads);

}  // namespace plc::cli
