// Comparison helpers shared by the OpenCL tests: the CPU path (pose::parse and
// its steps) is the reference, the OpenCL path must give the same people,
// keypoints within 1e-3 and scores within 1e-5.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "pose/parse/opencl_postprocess.h"
#include "pose/parse/parse.h"
#include "pose/parse/parse_steps.h"

namespace pose::testing {

constexpr float kPositionTolerance = 1e-3f;
constexpr float kScoreTolerance = 1e-5f;

// main() of every OpenCL test program: exit 77 (meson's "skipped") with the
// reason when there is no OpenCL device, or this build has no OpenCL.
inline int run_opencl_tests(int argc, char **argv) {
  std::string why;
  if (!opencl_available(&why)) {
    std::fprintf(stderr, "SKIP: no OpenCL device: %s\n", why.c_str());
    return 77;
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

inline ::testing::AssertionResult same_peaks(const std::vector<std::vector<Peak>> &cpu,
                                             const std::vector<std::vector<Peak>> &cl) {
  if (cpu.size() != cl.size())
    return ::testing::AssertionFailure() << "parts: cpu " << cpu.size() << ", opencl " << cl.size();
  for (size_t p = 0; p < cpu.size(); ++p) {
    if (cpu[p].size() != cl[p].size()) {
      return ::testing::AssertionFailure()
             << "part " << p << ": cpu " << cpu[p].size() << " peaks, opencl " << cl[p].size();
    }
    for (size_t i = 0; i < cpu[p].size(); ++i) {
      const Peak &a = cpu[p][i], &b = cl[p][i];
      if (a.id != b.id || std::fabs(a.x - b.x) > kPositionTolerance ||
          std::fabs(a.y - b.y) > kPositionTolerance ||
          std::fabs(a.score - b.score) > kScoreTolerance) {
        return ::testing::AssertionFailure()
               << "part " << p << " peak " << i << ": cpu (" << a.x << ", " << a.y << ", "
               << a.score << ", id " << a.id << ") opencl (" << b.x << ", " << b.y << ", "
               << b.score << ", id " << b.id << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

inline ::testing::AssertionResult same_candidates(const std::vector<Connection> &cpu,
                                                  const std::vector<Connection> &cl) {
  if (cpu.size() != cl.size())
    return ::testing::AssertionFailure()
           << "candidates: cpu " << cpu.size() << ", opencl " << cl.size();
  float worst = 0;
  for (size_t i = 0; i < cpu.size(); ++i) {
    const Connection &a = cpu[i], &b = cl[i];
    worst = std::max(worst, std::fabs(a.score - b.score));
    if (a.limb != b.limb || a.peak_a != b.peak_a || a.peak_b != b.peak_b ||
        std::fabs(a.score - b.score) > kScoreTolerance) {
      return ::testing::AssertionFailure()
             << "candidate " << i << ": cpu (limb " << a.limb << ", " << a.peak_a << "-" << a.peak_b
             << ", " << a.score << ") opencl (limb " << b.limb << ", " << b.peak_a << "-"
             << b.peak_b << ", " << b.score << ")";
    }
  }
  return ::testing::AssertionSuccess()
         << cpu.size() << " candidates, worst score difference " << worst;
}

// People in the same order (both backends run the same association on the
// same candidates), every field compared.
inline ::testing::AssertionResult same_result(const ParseResult &cpu, const ParseResult &cl) {
  if (cpu.status != cl.status || cpu.error != cl.error) {
    return ::testing::AssertionFailure()
           << "status: cpu " << parse_status_name(cpu.status) << " '" << cpu.error << "', opencl "
           << parse_status_name(cl.status) << " '" << cl.error << "'";
  }
  if (cpu.people.size() != cl.people.size())
    return ::testing::AssertionFailure()
           << "people: cpu " << cpu.people.size() << ", opencl " << cl.people.size();
  float worst = 0;
  for (size_t i = 0; i < cpu.people.size(); ++i) {
    const Person &a = cpu.people[i], &b = cl.people[i];
    std::ostringstream where;
    where << "person " << i << ": ";
    if (a.keypoints.size() != b.keypoints.size() || a.num_parts != b.num_parts)
      return ::testing::AssertionFailure()
             << where.str() << "parts " << a.num_parts << " vs " << b.num_parts;
    if (std::fabs(a.score - b.score) > kScoreTolerance)
      return ::testing::AssertionFailure()
             << where.str() << "score " << a.score << " vs " << b.score;
    const float box[4][2] = {
        {a.bbox_x, b.bbox_x}, {a.bbox_y, b.bbox_y}, {a.bbox_w, b.bbox_w}, {a.bbox_h, b.bbox_h}};
    for (const auto &v : box) {
      if (std::fabs(v[0] - v[1]) > kPositionTolerance)
        return ::testing::AssertionFailure() << where.str() << "box " << v[0] << " vs " << v[1];
    }
    for (size_t k = 0; k < a.keypoints.size(); ++k) {
      const Keypoint &p = a.keypoints[k], &q = b.keypoints[k];
      if (p.valid != q.valid)
        return ::testing::AssertionFailure()
               << where.str() << "part " << k << " valid " << p.valid << " vs " << q.valid;
      if (!p.valid) continue;
      const float d = std::max(std::fabs(p.x - q.x), std::fabs(p.y - q.y));
      worst = std::max(worst, d);
      if (d > kPositionTolerance || std::fabs(p.confidence - q.confidence) > kScoreTolerance) {
        return ::testing::AssertionFailure()
               << where.str() << "part " << k << " cpu (" << p.x << ", " << p.y << ", "
               << p.confidence << ") opencl (" << q.x << ", " << q.y << ", " << q.confidence << ")";
      }
    }
  }
  return ::testing::AssertionSuccess()
         << cpu.people.size() << " people, worst keypoint difference " << worst;
}

}  // namespace pose::testing
