#pragma once
// Named optical constants, as Mitsuba's scene files name them (host code): the complex index
// of refraction of common metals (RGB fits of measured spectra, the values Tungsten and
// Mitsuba renderers use) and the index of refraction of common dielectrics (Mitsuba's table).
#include <optional>
#include <string>

#include "core/rgb.h"

namespace plc {

struct ComplexIor {
  RGB eta, k;
};

inline std::optional<ComplexIor> namedConductor(const std::string& name) {
  if (name == "none") return ComplexIor{RGB{0, 0, 0}, RGB{1, 1, 1}};  // a perfect mirror
  if (name == "Au") return ComplexIor{RGB{0.1431189557f, 0.3749570432f, 1.4424785571f}, RGB{3.9831604247f, 2.3857207478f, 1.6032152899f}};
  if (name == "Ag") return ComplexIor{RGB{0.1552646489f, 0.1167232965f, 0.1383806959f}, RGB{4.8283433224f, 3.1222459278f, 2.1469504455f}};
  if (name == "Cu") return ComplexIor{RGB{0.2004376970f, 0.9240334304f, 1.1022119527f}, RGB{3.9129485033f, 2.4528477015f, 2.1421879552f}};
  if (name == "Al") return ComplexIor{RGB{1.6574599595f, 0.8803689579f, 0.5212287346f}, RGB{9.2238691996f, 6.2695232477f, 4.8370012281f}};
  if (name == "Cr") return ComplexIor{RGB{4.3696828663f, 2.9167024892f, 1.6547005413f}, RGB{5.2064337956f, 4.2313645277f, 3.7549467933f}};
  return std::nullopt;
}

inline const char* namedConductorList() { return "Au, Ag, Cu, Al, Cr, none"; }

inline std::optional<float> namedIor(const std::string& name) {
  struct Entry {
    const char* name;
    float ior;
  };
  static const Entry table[] = {
      {"vacuum", 1.0f},          {"helium", 1.00004f},     {"hydrogen", 1.00013f},     {"air", 1.00028f},
      {"carbon dioxide", 1.00045f}, {"water", 1.3330f},   {"acetone", 1.36f},         {"ethanol", 1.361f},
      {"carbon tetrachloride", 1.461f}, {"glycerol", 1.4729f}, {"benzene", 1.501f},   {"silicone oil", 1.52045f},
      {"bromine", 1.661f},       {"water ice", 1.31f},     {"fused quartz", 1.458f},   {"pyrex", 1.470f},
      {"acrylic glass", 1.49f},  {"polypropylene", 1.49f}, {"bk7", 1.5046f},           {"sodium chloride", 1.544f},
      {"amber", 1.55f},          {"pet", 1.5750f},         {"diamond", 2.419f},
  };
  for (const Entry& e : table)
    if (name == e.name) return e.ior;
  return std::nullopt;
}

}  // namespace plc
