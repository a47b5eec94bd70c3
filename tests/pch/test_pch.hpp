// Precompiled for every test executable (tests/CMakeLists.txt): the third-party and standard
// headers nearly every test parses. GoogleTest, nlohmann-json and OpenCV's core make up most of
// a test file's compile time (a 50-line test parses ~165k lines); parsing them once per build
// instead of once per file is the largest single cut in CI's build time. Only headers outside the
// repository belong here, so editing Fovea never invalidates the precompiled header.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
