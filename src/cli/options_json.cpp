// Render options to and from JSON, for checkpoints.
#include "cli/commands.h"

namespace plc::cli {

nlohmann::json imageOptions(const RenderOptions& o) {
  nlohmann::json j{{"integrator", o.integrator}, {"spp", o.spp},       {"seed", o.seed},
                   {"width", o.width},           {"height", o.height}, {"max-depth", o.maxDepth}};
  if (o.sampling != "mis") j["sampling"] = o.sampling;
  if (o.integrator != "path") {
    j["vpls"] = o.vpls;
    j["error"] = o.error;
    j["max-cut"] = o.maxCut;
    j["clamp"] = o.clamp;
    j["alpha"] = o.alpha;
    j["compensate"] = o.compensate;
    j["direct"] = o.direct;
    j["direct-samples"] = o.directSamples;
    j["cut-samples"] = o.cutSamples;
    j["cut-share"] = o.cutShare;
    j["emission-samples"] = o.emissionSamples;
    j["adaptive"] = o.adaptive;
    j["auto-spp"] = o.autoSpp;
    j["auto-compensation-samples"] = o.autoCompensationSamples;
    j["sampled-reps"] = o.sampledReps;
    j["compensation-cut"] = o.compensationCut;
    j["compensation-samples"] = o.compensationSamples;
    j["aov"] = o.aov;
  }
  return j;
}

nlohmann::json runOptions(const RenderOptions& o) {
  return nlohmann::json{{"output", o.outputs},         {"iterations", o.iterations}, {"time", o.time},
                        {"exposure", o.exposure},      {"write-every", o.writeEvery}, {"log", o.log},
                        {"reference", o.reference},    {"checkpoint", o.checkpoint},
                        {"checkpoint-every", o.checkpointEvery}};
}

void addOptionsAddedSince(nlohmann::json& image) {
  // A VPL render's checkpoint from before --adaptive or --sampled-reps rendered without them.
  if (!image.contains("vpls")) return;
  if (!image.contains("adaptive")) image["adaptive"] = false;
  if (!image.contains("sampled-reps")) image["sampled-reps"] = false;
  if (!image.contains("auto-spp")) image["auto-spp"] = false;
  if (!image.contains("auto-compensation-samples")) image["auto-compensation-samples"] = false;
}

void setOptions(const nlohmann::json& j, RenderOptions& o) {
  auto set = [&j](const char* key, auto& field) {
    if (j.contains(key)) field = j.at(key).get<std::remove_reference_t<decltype(field)>>();
  };
  set("integrator", o.integrator);
  set("spp", o.spp);
  set("seed", o.seed);
  set("width", o.width);
  set("height", o.height);
  set("max-depth", o.maxDepth);
  set("sampling", o.sampling);
  set("vpls", o.vpls);
  set("error", o.error);
  set("max-cut", o.maxCut);
  set("clamp", o.clamp);
  set("alpha", o.alpha);
  set("compensate", o.compensate);
  set("direct", o.direct);
  set("direct-samples", o.directSamples);
  set("cut-samples", o.cutSamples);
  set("cut-share", o.cutShare);
  set("emission-samples", o.emissionSamples);
  set("adaptive", o.adaptive);
  set("auto-spp", o.autoSpp);
  set("auto-compensation-samples", o.autoCompensationSamples);
  set("sampled-reps", o.sampledReps);
  set("compensation-cut", o.compensationCut);
  set("compensation-samples", o.compensationSamples);
  set("aov", o.aov);
  set("output", o.outputs);
  set("iterations", o.iterations);
  set("time", o.time);
  set("exposure", o.exposure);
  set("write-every", o.writeEvery);
  set("log", o.log);
  set("reference", o.reference);
  set("checkpoint", o.checkpoint);
  set("checkpoint-every", o.checkpointEvery);
  if (j.contains("vpls")) o.vplsGiven = true;
}

}  // namespace plc::cli
