#pragma once
// The headers every test program parses: compiled once per build tree
// (tests/CMakeLists.txt, proofline_test_pch) and reused by each test program.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
