// The headers that most test files include, precompiled once (tests/CMakeLists.txt).
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "accel/tracer.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "image/image_io.h"
#include "image/metrics.h"
#include "render/lightcuts_renderer.h"
#include "scene/scene_loader.h"
#include "test_util.h"
