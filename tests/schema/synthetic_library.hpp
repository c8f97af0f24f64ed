#pragma once
// Test helpers: a synthetic Library exercising every field (trajectories integrated with the real model so
// that the numbers look like solver output), bitwise comparison of Libraries, scratch files.

#include <string>
#include <vector>

#include "g2t/schema/library.hpp"

namespace g2t::schema::test {

/// 16 headings x 3 alpha_e, `per_start` primitives from each of the 48 start states with `samples` samples
/// each, OCP records of every status (NaN objective on failures), all provenance fields, and a small
/// heuristic table (R = 3, two slabs, some +inf) when `with_heuristic`.
Library syntheticLibrary(int per_start = 2, int samples = 12, bool with_heuristic = true);

/// Bit-exact comparison of every field; returns "" if equal, else the first difference.
std::string firstDifference(const Library& a, const Library& b);

/// A fresh, empty scratch directory for one test, inside a folder unique to this process (mkdtemp).
std::string scratchDir(const std::string& test_name);

std::vector<char> fileBytes(const std::string& path);
void writeBytes(const std::string& path, const std::vector<char>& bytes);
bool fileExists(const std::string& path);
/// Names of the entries of `dir` (no "." / "..").
std::vector<std::string> listDir(const std::string& dir);

}  // namespace g2t::schema::test
