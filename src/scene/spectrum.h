#pragma once
// Spectra to plc's linear RGB as Mitsuba 0.6 turns them into RGB when it loads a scene (its
// RGB mode's Spectrum::fromContinuousSpectrum): the CIE 1931 XYZ of the spectrum over 360-830
// nm, each divided by the integral of y-bar (a flat spectrum of 1 has Y = 1), then linear
// sRGB (Rec. 709 primaries, Mitsuba's matrix), negative components clamped to 0. So a flat
// spectrum is not white but (1.20, 0.95, 0.91) (equal energy against D65), as in Mitsuba.
// The color-matching functions are Wyman, Sloan and Shirley's multi-lobe fit (JCGT 2013), within
// a few percent of the tables where they matter and with the same chromaticities of a black
// body to about 0.002. Host code for the scene loaders.
#include <vector>

#include "core/rgb.h"

namespace plc {

struct SpectrumSample {
  double lambda;  // nm
  double value;
};

// CIE 1931 2-degree color-matching functions at lambda (nm).
double cieX(double lambda);
double cieY(double lambda);
double cieZ(double lambda);

// A black body's spectral radiance at lambda (nm) and temperature kelvin, in W m^-2 sr^-1
// nm^-1 (Mitsuba's BlackBodySpectrum).
double blackbodyRadiance(double lambda, double kelvin);

// CIE XYZ of a spectrum given as a function of wavelength, normalized as Mitsuba does.
template <typename F>
void spectrumXyz(F spectrum, double xyz[3]) {
  const int n = 4700;  // 0.1 nm steps, midpoint rule
  double x = 0, y = 0, z = 0, yy = 0;
  for (int i = 0; i < n; ++i) {
    double l = 360.0 + (i + 0.5) * (470.0 / n), s = spectrum(l);
    x += s * cieX(l);
    y += s * cieY(l);
    z += s * cieZ(l);
    yy += cieY(l);
  }
  xyz[0] = x / yy;
  xyz[1] = y / yy;
  xyz[2] = z / yy;
}

// Linear sRGB of XYZ, negative components clamped to 0.
RGB xyzToRgb(const double xyz[3]);

// A piecewise-linear spectrum through the samples (by increasing wavelength), 0 outside them.
RGB sampledSpectrumToRgb(const std::vector<SpectrumSample>& samples);
// A black body at `kelvin`, in W m^-2 sr^-1 nm^-1 (Mitsuba's blackbody before its scale).
RGB blackbodyToRgb(double kelvin);

}  // namespace plc
